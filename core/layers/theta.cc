#include "core/layers/theta.h"

#include <cmath>

#include "core/common/param_list.h"

namespace tracer {

std::vector<std::string> ThetaColumnNames() {
  std::vector<std::string> names;
  for (const ThetaComponent& c : kThetaComponents) names.emplace_back(c.name);
  return names;
}

std::string ThetaList(std::string_view prefix) {
  std::string out;
  for (const ThetaComponent& c : kThetaComponents) out += (out.empty() ? "" : ", ") + std::string(prefix) + std::string(c.name);
  return out;
}

const ThetaComponent* FindThetaComponent(std::string_view name) {
  for (const ThetaComponent& c : kThetaComponents)
    if (c.name == name) return &c;
  return nullptr;
}

std::size_t ThetaIndex(std::string_view name) {
  for (std::size_t i = 0; i < kThetaComponents.size(); ++i)
    if (kThetaComponents[i].name == name) return i;
  return std::string::npos;
}

std::string ThetaRangeViolation(const StrategyAction& a) {
  for (const ThetaComponent& c : kThetaComponents) {
    const std::optional<double> v = c.get(a);
    if (v && !(*v >= c.min && *v <= c.max))
      return std::string(c.name) + " " + FormatReal(*v) + " outside [" + FormatReal(c.min) + ", " + FormatReal(c.max) + "]";
  }
  return {};
}

}  // namespace tracer

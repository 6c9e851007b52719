#include "core/common/param_list.h"

#include <charconv>
#include <cmath>

namespace tracer {

std::string FormatReal(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

ParamEntry& ParamLister::Add(const ParamSpec& spec, const std::string& type, std::string value) {
  ParamEntry e;
  for (const auto& p : prefix_) e.path += p + "/";
  e.path += spec.name;
  e.type = type;
  e.unit = spec.unit;
  e.description = spec.description;
  e.value = std::move(value);
  e.has_range = std::isfinite(spec.min) || std::isfinite(spec.max);
  e.min = spec.min;
  e.max = spec.max;
  entries_.push_back(std::move(e));
  return entries_.back();
}

void ParamLister::Visit(const ParamSpec& spec, double& value) { Add(spec, "real", FormatReal(value)); }
void ParamLister::Visit(const ParamSpec& spec, std::int64_t& value) {
  Add(spec, "integer", std::to_string(value));
}
void ParamLister::Visit(const ParamSpec& spec, bool& value) { Add(spec, "boolean", value ? "true" : "false"); }
void ParamLister::Visit(const ParamSpec& spec, std::string& value, const std::vector<std::string>& choices) {
  Add(spec, "string", "\"" + value + "\"").choices = choices;
}
void ParamLister::Visit(const ParamSpec& spec, std::vector<double>& value, std::size_t length) {
  std::string text("[");
  for (std::size_t i = 0; i < value.size(); ++i) text.append(i ? ", " : "").append(FormatReal(value[i]));
  Add(spec, "real[" + std::to_string(length) + "]", text.append("]"));
}
void ParamLister::VisitSimplex3(const ParamSpec& spec, std::array<double, 3>& value) {
  // Built by append: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
  std::string text("[");
  for (std::size_t i = 0; i < 3; ++i) text.append(i ? ", " : "").append(FormatReal(value[i]));
  Add(spec, "simplex3", text.append("]"));
}
void ParamLister::BeginGroup(const std::string& name, const std::string&) { prefix_.push_back(name); }
void ParamLister::EndGroup() {
  if (!prefix_.empty()) prefix_.pop_back();
}

}  // namespace tracer

#include "core/layers/messages.h"

#include <cmath>
#include <sstream>

#include "core/common/error.h"
#include "core/layers/theta.h"

namespace tracer {

double ResponseError(const ResponsePrediction& p, const Response& r) {
  double sum = 0.0;
  for (int i = 0; i < Response::kSize; ++i) {
    const double e = (p.r_hat[i] - r.values[i]) / p.sigma[i];
    sum += e * e;
  }
  return std::sqrt(sum / Response::kSize);
}

std::string SimplexWeights::Violation(const std::array<double, 3>& w) { return SimplexViolation(w); }

SimplexWeights::SimplexWeights(const std::array<double, 3>& w, const char* what) : w_(w) {
  const std::string why = Violation(w);
  if (!why.empty()) {
    throw InputError(std::string(what) + ": expected three non-negative weights summing to 1, found " + why);
  }
}

bool StrategyAction::IsFinite() const {
  for (const ThetaComponent& c : kThetaComponents)
    if (const std::optional<double> v = c.get(*this); v && !std::isfinite(*v)) return false;
  return true;
}

const char* ToString(EpisodeOutcome o) {
  switch (o) {
    case EpisodeOutcome::kGoal: return "goal";
    case EpisodeOutcome::kFall: return "fall";
    case EpisodeOutcome::kTimeout: return "timeout";
    case EpisodeOutcome::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace tracer

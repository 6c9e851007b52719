#include "core/calibration/outcome.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/common/param.h"

namespace tracer::calibration {

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool Usable(const PhysicalOutcome& j) {
  return j.reached_goal && j.completion_time_s > 0.0 && j.attitude_rms_rad > 0.0 && j.energy_J > 0.0;
}

}  // namespace

NormalisedOutcome Normalise(const PhysicalOutcome& j, const PhysicalOutcome& reference) {
  TRACER_CHECK_MSG(Usable(reference), "the reference outcome must have reached the goal with positive components");
  if (!j.reached_goal) return {kFailedComponent, kFailedComponent, kFailedComponent};
  NormalisedOutcome out = {j.completion_time_s / reference.completion_time_s,
                           j.attitude_rms_rad / reference.attitude_rms_rad, j.energy_J / reference.energy_J};
  for (double& x : out) {
    TRACER_CHECK_MSG(std::isfinite(x), "a goal-reaching outcome has a non-finite component");
    x = std::min(x, kFailedComponent);  // reaching the goal never scores worse than failing
  }
  return out;
}

double Omega(const std::array<double, 3>& eta, const NormalisedOutcome& j) {
  const std::string off_simplex = SimplexViolation(eta);
  TRACER_CHECK_MSG(off_simplex.empty(), "eta must lie on the simplex, found " << off_simplex);
  return eta[0] * j[0] + eta[1] * j[1] + eta[2] * j[2];
}

std::optional<PhysicalOutcome> ContextReference(const std::optional<PhysicalOutcome>& balanced,
                                                const std::vector<PhysicalOutcome>& all) {
  if (balanced && Usable(*balanced)) return balanced;
  std::vector<double> t, a, e;
  for (const PhysicalOutcome& j : all)
    if (Usable(j)) {
      t.push_back(j.completion_time_s);
      a.push_back(j.attitude_rms_rad);
      e.push_back(j.energy_J);
    }
  if (t.empty()) return std::nullopt;
  PhysicalOutcome ref;
  ref.reached_goal = true;
  ref.completion_time_s = Median(t);
  ref.attitude_rms_rad = Median(a);
  ref.energy_J = Median(e);
  return ref;
}

}  // namespace tracer::calibration

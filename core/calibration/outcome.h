#pragma once
// Ω_η: how well an episode's physical outcome serves a physical preference
// η (the paper's Eq. (2)). J = [completion time, attitude RMS, episode
// energy], each divided by the same context's reference outcome so that
// the three are commensurable; an episode that did not reach the goal
// scores kFailedComponent in every component. Definition and reasons:
// docs/metrics.md, "Ω_η".

#include <array>
#include <limits>
#include <optional>
#include <vector>

namespace tracer::calibration {

/// The physical side of one episode.
struct PhysicalOutcome {
  bool reached_goal = false;
  double completion_time_s = std::numeric_limits<double>::quiet_NaN();
  double attitude_rms_rad = std::numeric_limits<double>::quiet_NaN();
  double energy_J = std::numeric_limits<double>::quiet_NaN();
};

/// Ĵ = J / J_ref, component by component: [time, attitude, energy].
using NormalisedOutcome = std::array<double, 3>;

/// What each component of a failed episode counts as: three times the
/// reference. A goal-reaching episode's components are capped there, so
/// reaching the goal never scores worse than failing (docs/metrics.md).
inline constexpr double kFailedComponent = 3.0;

/// Ĵ of `j` against `reference` (which must have reached the goal, with
/// positive components; InvariantError otherwise): J_k / J_ref,k capped at
/// kFailedComponent, or kFailedComponent in every component when `j` did
/// not reach the goal.
NormalisedOutcome Normalise(const PhysicalOutcome& j, const PhysicalOutcome& reference);

/// Ω_η(Ĵ) = Σ_k η_k Ĵ_k. η must lie on the simplex (SimplexViolation's rule;
/// InvariantError otherwise).
double Omega(const std::array<double, 3>& eta, const NormalisedOutcome& j);

/// The reference outcome of a context: `balanced` (the β_bal episode) when it
/// reached the goal, else the componentwise median of the goal-reaching
/// outcomes in `all`; nothing when none reached the goal (Ω is then the same
/// for every β and the context carries no information).
std::optional<PhysicalOutcome> ContextReference(const std::optional<PhysicalOutcome>& balanced,
                                                const std::vector<PhysicalOutcome>& all);

}  // namespace tracer::calibration

#pragma once
// Swing-foot trajectory from the lift-off point to the (re-planned) foothold.
// Horizontal: minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, zero velocity and
// acceleration at both ends. Vertical: the same blend of the end heights plus
// an apex bump h · 16 τ²(1 − τ)², which peaks at h above the lift-off /
// touchdown line at mid-swing and leaves and lands with zero vertical speed.
// The controller re-evaluates it every tick with the latest foothold, so a
// moving target bends the remaining path smoothly (the blend's weight on the
// target grows from 0).
//
// Over an obstacle (terrain_plan.h, PlanSwingShape) the horizontal blend is
// delayed: with lift fraction a it runs over τ ∈ [a, 1 − a] only,
// s_h(τ) = s((τ − a) / (1 − 2a)), so the foot rises before it moves forward
// over a riser and comes down onto the tread last. a = 0 is the plain path.

#include <Eigen/Core>

namespace tracer::nmpc {

struct SwingSample {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_mps2 = Eigen::Vector3d::Zero();
};

/// Position, velocity and acceleration at swing progress τ ∈ [0, 1] (clamped)
/// of a swing lasting `duration_s` (> 0), all in the frame of the points.
SwingSample SwingTrajectory(const Eigen::Vector3d& p_liftoff_m, const Eigen::Vector3d& p_touchdown_m,
                            double apex_height_m, double duration_s, double progress, double lift_fraction = 0.0);

}  // namespace tracer::nmpc

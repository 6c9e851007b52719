#pragma once
// Shared fixtures for the simulation tests.

#include <filesystem>
#include <string>

#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/sim/world.h"

namespace tracer::test {

inline const RobotModel& Go2() {
  static const RobotModel m =
      RobotModel::FromUrdfFile(std::filesystem::path(TRACER_SOURCE_DIR) / "experiments/robots/go2.urdf");
  return m;
}

inline const RobotModel& Aliengo() {
  static const RobotModel m =
      RobotModel::FromUrdfFile(std::string(TRACER_SOURCE_DIR) + "/experiments/robots/aliengo.urdf");
  return m;
}

inline TerrainContext FlatContext(double friction = 1.0) {
  TerrainContext c;
  c.name = "flat";
  c.terrain.type = "flat";
  c.friction = friction;
  return c;
}

inline TerrainContext PerlinContext(std::int64_t seed) {
  TerrainContext c;
  c.name = "perlin_" + std::to_string(seed);
  c.terrain.seed = seed;
  return c;
}

/// Joint PD towards q_ref plus the static torques that make each foot carry
/// a quarter of the weight (τ = -Jᵀ f with f = (0, 0, m g / 4) in the trunk
/// frame, exact for a level trunk): the robot then stands where the
/// kinematics say instead of sagging by the PD error.
inline JointTorques StandTorques(const World& w, const RobotState& x, const Eigen::VectorXd& q_ref,
                                 double kp = 150.0, double kd = 3.0) {
  const RobotModel& m = w.model();
  JointTorques u;
  u.tau_Nm = kp * (q_ref - x.q_rad) - kd * x.qd_radps;
  const Eigen::Vector3d f(0, 0, m.total_mass_kg() * 9.81 / 4.0);
  for (int leg = 0; leg < 4; ++leg) {
    const LegData& l = m.leg(leg);
    const Eigen::Vector3d q(x.q_rad[l.joints[0]], x.q_rad[l.joints[1]], x.q_rad[l.joints[2]]);
    const Eigen::Vector3d tau = -m.FootJacobian_B(leg, q).transpose() * f;
    for (int k = 0; k < 3; ++k) u.tau_Nm[l.joints[k]] += tau[k];
  }
  return u;
}

}  // namespace tracer::test

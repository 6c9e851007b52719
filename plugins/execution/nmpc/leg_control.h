#pragma once
// Joint torques of one leg. Frames: W world, B trunk; J_B = ∂p_B_foot/∂q_leg.
//   stance: τ = −J_Bᵀ R_WBᵀ f_W   (the leg pushes with −f so that the ground
//           pushes the robot with the planned reaction force f)
//   swing:  τ = J_Bᵀ [ Kp (p_des − p) + Kd (v_des − v) + m_ff a_des ]   in B
// then torque limits and a joint-position-limit guard (JointGuard).

#include <Eigen/Core>

namespace tracer::nmpc {

struct SwingGains {
  double kp_Npm = 500.0;            ///< task-space stiffness
  double kd_Nspm = 10.0;            ///< task-space damping
  double feedforward_mass_kg = 0.3; ///< effective foot mass for the acceleration feed-forward
};

/// Stance torques producing the ground reaction force f_W at the foot.
Eigen::Vector3d StanceTorque(const Eigen::Matrix3d& J_B, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& f_W_N);

/// Swing torques tracking (p_des, v_des, a_des), all relative to the trunk
/// and expressed in B; p_B and v_B are the measured foot position and
/// velocity relative to the trunk (v_B = J_B q̇).
Eigen::Vector3d SwingTorque(const Eigen::Matrix3d& J_B, const Eigen::Vector3d& p_B, const Eigen::Vector3d& v_B,
                            const Eigen::Vector3d& p_des_B, const Eigen::Vector3d& v_des_B,
                            const Eigen::Vector3d& a_des_B, const SwingGains& gains);

/// Keeps joints inside their limits: within `margin_rad` of a position
/// limit a spring-damper pushes back, and every torque is clipped to its
/// effort limit.
struct JointGuard {
  Eigen::VectorXd lower_rad, upper_rad, effort_Nm;
  double margin_rad = 0.05;
  double stiffness_Nmprad = 60.0;
  double damping_Nmsprad = 1.0;

  /// τ adjusted for joint positions q and rates q̇ (all actuated-joint order).
  Eigen::VectorXd Apply(const Eigen::VectorXd& tau_Nm, const Eigen::VectorXd& q_rad,
                        const Eigen::VectorXd& qd_radps) const;
};

}  // namespace tracer::nmpc

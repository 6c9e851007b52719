#include "plugins/execution/nmpc/leg_control.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace tracer::nmpc {

Eigen::Vector3d StanceTorque(const Eigen::Matrix3d& J_B, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& f_W_N) {
  return -J_B.transpose() * (R_WB.transpose() * f_W_N);
}

Eigen::Vector3d SwingTorque(const Eigen::Matrix3d& J_B, const Eigen::Vector3d& p_B, const Eigen::Vector3d& v_B,
                            const Eigen::Vector3d& p_des_B, const Eigen::Vector3d& v_des_B,
                            const Eigen::Vector3d& a_des_B, const SwingGains& g) {
  const Eigen::Vector3d force_B =
      g.kp_Npm * (p_des_B - p_B) + g.kd_Nspm * (v_des_B - v_B) + g.feedforward_mass_kg * a_des_B;
  return J_B.transpose() * force_B;
}

Eigen::VectorXd JointGuard::Apply(const Eigen::VectorXd& tau_Nm, const Eigen::VectorXd& q_rad,
                                  const Eigen::VectorXd& qd_radps) const {
  const Eigen::Index n = tau_Nm.size();
  TRACER_CHECK(q_rad.size() == n && qd_radps.size() == n && effort_Nm.size() == n && lower_rad.size() == n &&
               upper_rad.size() == n);
  Eigen::VectorXd tau = tau_Nm;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (std::isfinite(lower_rad(j))) {
      const double depth = lower_rad(j) + margin_rad - q_rad(j);
      if (depth > 0.0) tau(j) = std::max(tau(j), stiffness_Nmprad * depth - damping_Nmsprad * std::min(qd_radps(j), 0.0));
    }
    if (std::isfinite(upper_rad(j))) {
      const double depth = q_rad(j) - (upper_rad(j) - margin_rad);
      if (depth > 0.0)
        tau(j) = std::min(tau(j), -stiffness_Nmprad * depth - damping_Nmsprad * std::max(qd_radps(j), 0.0));
    }
    tau(j) = std::clamp(tau(j), -effort_Nm(j), effort_Nm(j));
  }
  return tau;
}

}  // namespace tracer::nmpc

#include "plugins/execution/nmpc/srb_dynamics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace tracer::nmpc {

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d EulerRateMatrix(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), tp = std::tan(rpy.y());
  Eigen::Matrix3d T;
  T << 1.0, sr * tp, cr * tp,  //
      0.0, cr, -sr,            //
      0.0, sr / cp, cr / cp;
  return T;
}

SrbDynamics::SrbDynamics(const SrbParams& params)
    : params_(params), inertia_inv_B_(params.inertia_B_kgm2.inverse()) {}

State SrbDynamics::Derivative(const State& x, const std::array<Eigen::Vector3d, kNumLegs>& f_W,
                              const std::array<Eigen::Vector3d, kNumLegs>& p_W_foot) const {
  const Eigen::Vector3d p = x.segment<3>(StateIndex::kPos);
  const Eigen::Vector3d rpy = x.segment<3>(StateIndex::kRpy);
  const Eigen::Vector3d w = x.segment<3>(StateIndex::kOmega);
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumLegs; ++i) {
    force_W += f_W[i];
    torque_W += (p_W_foot[i] - p).cross(f_W[i]);
  }
  const Eigen::Matrix3d& I = params_.inertia_B_kgm2;
  State xdot;
  xdot.segment<3>(StateIndex::kPos) = x.segment<3>(StateIndex::kVel);
  xdot.segment<3>(StateIndex::kVel) = force_W / params_.mass_kg + params_.gravity_W_mps2;
  xdot.segment<3>(StateIndex::kRpy) = EulerRateMatrix(rpy) * w;
  xdot.segment<3>(StateIndex::kOmega) =
      inertia_inv_B_ * (RotationFromRpy(rpy).transpose() * torque_W - w.cross(I * w));
  return xdot;
}

void SrbDynamics::Linearize(const State& x, const std::array<Eigen::Vector3d, kNumLegs>& f_W,
                            const std::array<Eigen::Vector3d, kNumLegs>& p_W_foot, State* xdot,
                            StateJacobian* df_dx,
                            std::array<Eigen::Matrix<double, kStateSize, 3>, kNumLegs>* df_dforce) const {
  using SI = StateIndex;
  const Eigen::Vector3d p = x.segment<3>(SI::kPos);
  const Eigen::Vector3d rpy = x.segment<3>(SI::kRpy);
  const Eigen::Vector3d w = x.segment<3>(SI::kOmega);
  const double roll = rpy.x(), pitch = rpy.y(), yaw = rpy.z();

  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumLegs; ++i) {
    force_W += f_W[i];
    torque_W += (p_W_foot[i] - p).cross(f_W[i]);
  }

  // Factor R_WBᵀ = Rx(roll)ᵀ Ry(pitch)ᵀ Rz(yaw)ᵀ: each Euler angle's
  // derivative is a cross product with its axis at the matching stage,
  // since d/dα Rα(α)ᵀ = −[e]× Rα(α)ᵀ.
  const Eigen::Matrix3d Rx_T = RotationFromRpy({roll, 0.0, 0.0}).transpose();
  const Eigen::Matrix3d Ry_T = RotationFromRpy({0.0, pitch, 0.0}).transpose();
  const Eigen::Matrix3d Rz_T = RotationFromRpy({0.0, 0.0, yaw}).transpose();
  const Eigen::Matrix3d R_BW = Rx_T * Ry_T * Rz_T;
  const Eigen::Vector3d tau_z = Rz_T * torque_W;
  const Eigen::Vector3d tau_yz = Ry_T * tau_z;
  const Eigen::Vector3d torque_B = Rx_T * tau_yz;
  Eigen::Matrix3d dtorqueB_drpy;
  dtorqueB_drpy.col(0) = -Eigen::Vector3d::UnitX().cross(torque_B);
  dtorqueB_drpy.col(1) = -(Rx_T * Eigen::Vector3d::UnitY().cross(tau_yz));
  dtorqueB_drpy.col(2) = -(Rx_T * Ry_T * Eigen::Vector3d::UnitZ().cross(tau_z));

  const Eigen::Matrix3d& I = params_.inertia_B_kgm2;
  const Eigen::Vector3d Iw = I * w;
  const Eigen::Matrix3d T = EulerRateMatrix(rpy);

  xdot->segment<3>(SI::kPos) = x.segment<3>(SI::kVel);
  xdot->segment<3>(SI::kVel) = force_W / params_.mass_kg + params_.gravity_W_mps2;
  xdot->segment<3>(SI::kRpy) = T * w;
  xdot->segment<3>(SI::kOmega) = inertia_inv_B_ * (torque_B - w.cross(Iw));

  // Euler-rate matrix derivatives (yaw does not enter T).
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch), tp = sp / cp;
  Eigen::Matrix3d dT_droll, dT_dpitch;
  dT_droll << 0.0, cr * tp, -sr * tp,  //
      0.0, -sr, -cr,                   //
      0.0, cr / cp, -sr / cp;
  const double inv_cp2 = 1.0 / (cp * cp);
  dT_dpitch << 0.0, sr * inv_cp2, cr * inv_cp2,  //
      0.0, 0.0, 0.0,                             //
      0.0, sr * sp * inv_cp2, cr * sp * inv_cp2;

  df_dx->setZero();
  df_dx->block<3, 3>(SI::kPos, SI::kVel).setIdentity();
  df_dx->block<3, 1>(SI::kRpy, SI::kRpy + 0) = dT_droll * w;
  df_dx->block<3, 1>(SI::kRpy, SI::kRpy + 1) = dT_dpitch * w;
  df_dx->block<3, 3>(SI::kRpy, SI::kOmega) = T;
  // d/dp Σ (p_foot − p) × f = Σ f × dp = [F]× dp.
  df_dx->block<3, 3>(SI::kOmega, SI::kPos) = inertia_inv_B_ * R_BW * Skew(force_W);
  df_dx->block<3, 3>(SI::kOmega, SI::kRpy) = inertia_inv_B_ * dtorqueB_drpy;
  // d(w × I w) = −[I w]× dw + [w]× I dw.
  df_dx->block<3, 3>(SI::kOmega, SI::kOmega) = inertia_inv_B_ * (Skew(Iw) - Skew(w) * I);

  const Eigen::Matrix3d dv_df = Eigen::Matrix3d::Identity() / params_.mass_kg;
  for (int i = 0; i < kNumLegs; ++i) {
    auto& J = (*df_dforce)[i];
    J.setZero();
    J.block<3, 3>(SI::kVel, 0) = dv_df;
    J.block<3, 3>(SI::kOmega, 0) = inertia_inv_B_ * R_BW * Skew(p_W_foot[i] - p);
  }
}

}  // namespace tracer::nmpc

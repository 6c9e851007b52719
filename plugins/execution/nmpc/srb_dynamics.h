#pragma once
// Single-rigid-body (centroidal) model of a quadruped trunk, the prediction
// model of the NMPC. The legs are massless: the only inputs are the four
// ground reaction forces, applied at known foot positions.
//
// State x (12), world frame W (z up), body frame B (x forward, z up):
//   p_W   [0..2]   CoM position                       m
//   v_W   [3..5]   CoM velocity                       m/s
//   rpy   [6..8]   roll, pitch, yaw (R_WB = Rz(yaw) Ry(pitch) Rx(roll))  rad
//   w_B   [9..11]  trunk angular velocity, body frame rad/s
//
// Continuous dynamics:
//   d/dt p_W = v_W
//   d/dt v_W = (1/m) Σ f_W,i + g_W
//   d/dt rpy = T(roll, pitch) w_B
//   d/dt w_B = I_B⁻¹ ( R_WBᵀ Σ (p_W,foot,i − p_W) × f_W,i − w_B × I_B w_B )
//
// The rotational part is the nonlinearity the NMPC keeps: r × f is bilinear
// in (p, f), R_WBᵀ and T depend on the Euler angles, and w × I w is
// quadratic. Discretised by explicit Euler, which is accurate enough at the
// 0.02 s node spacing (trunk attitude time constants are ~0.1-0.2 s).

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/constants.h"

namespace tracer::nmpc {

inline constexpr int kNumLegs = 4;
inline constexpr int kStateSize = 12;

/// Offsets of the state blocks in x.
struct StateIndex {
  static constexpr int kPos = 0;
  static constexpr int kVel = 3;
  static constexpr int kRpy = 6;
  static constexpr int kOmega = 9;
};

using State = Eigen::Matrix<double, kStateSize, 1>;
using StateJacobian = Eigen::Matrix<double, kStateSize, kStateSize>;

/// Inertial parameters of the single rigid body.
struct SrbParams {
  double mass_kg = 15.0;
  Eigen::Matrix3d inertia_B_kgm2 = Eigen::Matrix3d::Identity() * 0.1;  ///< about the CoM, body axes
  Eigen::Vector3d gravity_W_mps2{0.0, 0.0, -kGravity_mps2};
};

/// Rotation matrix R_WB of ZYX Euler angles (roll, pitch, yaw).
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);

/// Roll, pitch, yaw of R_WB (pitch in (−π/2, π/2)).
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R_WB);

/// T(roll, pitch): maps body angular velocity to Euler-angle rates.
Eigen::Matrix3d EulerRateMatrix(const Eigen::Vector3d& rpy);

/// Skew-symmetric matrix [a]× with [a]× b = a × b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& a);

/// Continuous-time dynamics and their exact first derivatives at one point.
/// Forces are given per leg in the world frame; each leg's derivative with
/// respect to its own force is returned (the caller chains through its own
/// force parametrisation).
class SrbDynamics {
 public:
  explicit SrbDynamics(const SrbParams& params);

  const SrbParams& params() const { return params_; }

  /// ẋ = f(x, forces). `p_W_foot` are the contact points of the legs.
  State Derivative(const State& x, const std::array<Eigen::Vector3d, kNumLegs>& f_W,
                   const std::array<Eigen::Vector3d, kNumLegs>& p_W_foot) const;

  /// ẋ and its Jacobians: df_dx (12×12) and, per leg, d ẋ / d f_W,i (12×3).
  void Linearize(const State& x, const std::array<Eigen::Vector3d, kNumLegs>& f_W,
                 const std::array<Eigen::Vector3d, kNumLegs>& p_W_foot, State* xdot, StateJacobian* df_dx,
                 std::array<Eigen::Matrix<double, kStateSize, 3>, kNumLegs>* df_dforce) const;

 private:
  SrbParams params_;
  Eigen::Matrix3d inertia_inv_B_;
};

}  // namespace tracer::nmpc

#pragma once
// Synthetic centroidal problems for solver tests: a Go2-sized rigid body
// trotting on flat ground, independent of the robot model and simulator.

#include <cmath>
#include <random>

#include "plugins/execution/nmpc/centroidal_nlp.h"
#include "plugins/execution/nmpc/gait.h"

namespace tracer::nmpc::testing {

inline SrbParams Go2LikeParams() {
  SrbParams p;
  p.mass_kg = 15.2;
  p.inertia_B_kgm2 = Eigen::Vector3d(0.11, 0.28, 0.32).asDiagonal();
  return p;
}

/// Nominal foot positions in the body frame (hips ± thigh offset).
inline Eigen::Vector3d NominalFoot_B(int leg, double height_m) {
  const double x = (leg < 2) ? 0.1934 : -0.1934;
  const double y = (leg % 2 == 0) ? 0.142 : -0.142;
  return {x, y, -height_m};
}

/// A trot problem at gait phase `phase` with command (v_x, ω_z, h) and a
/// random perturbation of the measured state of size `perturbation`.
inline NlpData MakeTrotProblem(const NlpShape& shape, double phase, double v_x, double omega_z, double height,
                               double perturbation, std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  GaitScheduler gait(GaitKind::kTrot);
  gait.Reset(phase);
  const ContactSchedule schedule = gait.Predict(shape.num_stages, shape.dt_s);
  NlpData d;
  d.x0.setZero();
  d.x0(StateIndex::kPos + 2) = height;
  d.x0(StateIndex::kVel) = v_x;
  d.x0(StateIndex::kOmega + 2) = omega_z;
  for (int i = 0; i < kStateSize; ++i) d.x0(i) += perturbation * n01(*rng) * (i < 3 ? 0.2 : 1.0);
  d.x_ref.resize(shape.num_stages);
  d.contacts.resize(shape.num_stages);
  for (int k = 0; k < shape.num_stages; ++k) {
    const double t = (k + 1) * shape.dt_s;
    const double yaw = d.x0(StateIndex::kRpy + 2) + omega_z * t;
    State r = State::Zero();
    r(StateIndex::kPos) = d.x0(StateIndex::kPos) + v_x * t;
    r(StateIndex::kPos + 1) = d.x0(StateIndex::kPos + 1);
    r(StateIndex::kPos + 2) = height;
    r(StateIndex::kVel) = v_x * std::cos(yaw);
    r(StateIndex::kVel + 1) = v_x * std::sin(yaw);
    r(StateIndex::kRpy + 2) = yaw;
    r(StateIndex::kOmega + 2) = omega_z;
    d.x_ref[k] = r;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      ContactNode& c = d.contacts[k][leg];
      c.in_stance = schedule[k][leg];
      c.p_W_foot = d.x0.segment<3>(StateIndex::kPos) + NominalFoot_B(leg, d.x0(StateIndex::kPos + 2));
      c.p_W_foot.z() = 0.0;
      c.n_W = Eigen::Vector3d::UnitZ();
      c.t1_W = Eigen::Vector3d::UnitX();
    }
  }
  d.friction_coefficient = 0.5;
  d.max_normal_force_N = Go2LikeParams().mass_kg * 9.81;
  return d;
}

}  // namespace tracer::nmpc::testing

#include "plugins/execution/nmpc/nmpc_solver.h"

namespace tracer::nmpc::testing {

/// Receding-horizon loop whose plant is the rigid body itself: feet land at
/// a Raibert-style foothold and stay; each MPC period the first planned
/// forces are applied for `mpc_period_s` with 2 ms Euler substeps.
class SrbTrotLoop {
 public:
  SrbTrotLoop(const NlpShape& shape, double v_x, double omega_z, double height, double mpc_period_s = 0.02)
      : shape_(shape), v_x_(v_x), omega_z_(omega_z), height_(height), period_(mpc_period_s), dyn_(Go2LikeParams()) {
    x_.setZero();
    x_(StateIndex::kPos + 2) = height;
    for (int leg = 0; leg < kNumLegs; ++leg) feet_[leg] = NominalFoot_B(leg, 0.0);
  }

  NlpData Data() const {
    NlpData d;
    d.x0 = x_;
    d.x_ref.resize(shape_.num_stages);
    d.contacts.resize(shape_.num_stages);
    const ContactSchedule schedule = gait_.Predict(shape_.num_stages, shape_.dt_s);
    const double yaw0 = x_(StateIndex::kRpy + 2);
    for (int k = 0; k < shape_.num_stages; ++k) {
      const double t = (k + 1) * shape_.dt_s;
      const double yaw = yaw0 + omega_z_ * t;
      State r = State::Zero();
      r.segment<2>(StateIndex::kPos) = x_.segment<2>(StateIndex::kPos) + t * v_x_ * Eigen::Vector2d(std::cos(yaw0), std::sin(yaw0));
      r(StateIndex::kPos + 2) = height_;
      r(StateIndex::kVel) = v_x_ * std::cos(yaw);
      r(StateIndex::kVel + 1) = v_x_ * std::sin(yaw);
      r(StateIndex::kRpy + 2) = yaw;
      r(StateIndex::kOmega + 2) = omega_z_;
      d.x_ref[k] = r;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        ContactNode& c = d.contacts[k][leg];
        c.in_stance = schedule[k][leg];
        c.p_W_foot = gait_.InStance(leg) && gait_.TimeToLiftoff(leg) > k * shape_.dt_s ? feet_[leg] : Foothold(leg);
        c.n_W = Eigen::Vector3d::UnitZ();
        c.t1_W = Eigen::Vector3d(std::cos(yaw0), std::sin(yaw0), 0.0);
      }
    }
    d.friction_coefficient = 0.5;
    d.max_normal_force_N = Go2LikeParams().mass_kg * 9.81;
    return d;
  }

  /// Applies the solver's current plan for one MPC period.
  void Step(const NmpcSolver& solver) {
    const double h = 0.002;
    std::array<Eigen::Vector3d, kNumLegs> f;
    for (int leg = 0; leg < kNumLegs; ++leg) f[leg] = solver.PlannedForceW(0, leg);
    for (double t = 0.0; t < period_ - 1e-9; t += h) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const bool was_stance = gait_.InStance(leg);
        if (!was_stance) f[leg].setZero();
      }
      x_ += h * dyn_.Derivative(x_, f, feet_);
      std::array<bool, kNumLegs> before;
      for (int leg = 0; leg < kNumLegs; ++leg) before[leg] = gait_.InStance(leg);
      gait_.Advance(h, gait_.timing());
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (!before[leg] && gait_.InStance(leg)) feet_[leg] = Foothold(leg);
    }
  }

  const State& state() const { return x_; }

 private:
  Eigen::Vector3d Foothold(int leg) const {
    const double yaw = x_(StateIndex::kRpy + 2);
    const Eigen::Matrix3d Rz = RotationFromRpy({0.0, 0.0, yaw});
    Eigen::Vector3d p = x_.segment<3>(StateIndex::kPos) + Rz * NominalFoot_B(leg, 0.0);
    p.segment<2>(0) += 0.5 * gait_.stance_duration_s() * x_.segment<2>(StateIndex::kVel);
    p.z() = 0.0;
    return p;
  }

  NlpShape shape_;
  double v_x_, omega_z_, height_, period_;
  SrbDynamics dyn_;
  GaitScheduler gait_{GaitKind::kTrot};
  State x_;
  std::array<Eigen::Vector3d, kNumLegs> feet_;
};

}  // namespace tracer::nmpc::testing

#include "core/model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/common/check.h"
#include "core/common/error.h"

namespace tracer {

namespace {

Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
}

/// Principal decomposition I = R diag(d) Rᵀ with R a proper rotation chosen as
/// close to the identity as possible (eigenvector k matched to the body axis it
/// is most aligned with), so that an already-diagonal tensor keeps its axes.
void PrincipalAxes(const Eigen::Matrix3d& I, Eigen::Matrix3d* R, Eigen::Vector3d* d) {
  if (I(0, 1) == 0.0 && I(0, 2) == 0.0 && I(1, 2) == 0.0) {
    *R = Eigen::Matrix3d::Identity();
    *d = I.diagonal();
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  const Eigen::Matrix3d V = es.eigenvectors();
  const Eigen::Vector3d ev = es.eigenvalues();
  // Greedy assignment: largest |V(axis, k)| first.
  std::array<int, 3> axis_of{-1, -1, -1};
  std::array<bool, 3> axis_used{false, false, false};
  std::array<bool, 3> vec_used{false, false, false};
  for (int n = 0; n < 3; ++n) {
    double best = -1.0;
    int ba = -1, bk = -1;
    for (int k = 0; k < 3; ++k) {
      if (vec_used[k]) continue;
      for (int a = 0; a < 3; ++a) {
        if (axis_used[a]) continue;
        if (std::abs(V(a, k)) > best) {
          best = std::abs(V(a, k));
          ba = a;
          bk = k;
        }
      }
    }
    axis_of[bk] = ba;
    axis_used[ba] = vec_used[bk] = true;
  }
  for (int k = 0; k < 3; ++k) {
    const int a = axis_of[k];
    Eigen::Vector3d v = V.col(k);
    if (v[a] < 0.0) v = -v;
    R->col(a) = v;
    (*d)[a] = ev[k];
  }
  if (R->determinant() < 0.0) R->col(2) = -R->col(2);  // cannot happen after matching; kept safe
}

}  // namespace

void RobotModel::Finalize(const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  TRACER_CHECK(static_cast<int>(bodies_.size()) == 1 + static_cast<int>(joints_.size()));
  for (auto& b : bodies_) {
    InertialData& in = b.inertial;
    PrincipalAxes(in.I_com_L_kgm2, &in.R_L_P, &in.principal_moments_kgm2);
    const Eigen::Vector3d& d = in.principal_moments_kgm2;
    const double scale = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
    std::ostringstream os;
    os.precision(6);
    // Each link was checked on its own by the reader (positive semi-definite,
    // triangle inequality); a body, the links fixed to it included, must have
    // a positive-definite inertia for the dynamics.
    os << "link '" << b.name << "' <inertial>: the body rooted at this link (links fixed to it "
       << "included) has inertia principal moments (" << d[0] << " " << d[1] << " " << d[2]
       << ") kg m^2, ";
    if (!(d.minCoeff() > 1e-9 * scale) || !d.allFinite()) {
      fail(os.str() + "not all positive (a rigid body's inertia tensor must be positive definite)");
    }
    const double tol = 1e-6 * scale;
    if (d[0] > d[1] + d[2] + tol || d[1] > d[0] + d[2] + tol || d[2] > d[0] + d[1] + tol) {
      fail(os.str() + "which violate the triangle inequality (no real mass distribution has them)");
    }
  }
  home_inertia_ = CompositeInertia_B(home_q_);
  nominal_height_m_ = -std::numeric_limits<double>::infinity();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d p = FootPosition_B(leg, home_q_leg_rad(leg));
    nominal_height_m_ = std::max(nominal_height_m_, legs_[leg].foot_radius_m - p.z());
  }
  if (!(nominal_height_m_ > 0.0)) {
    std::ostringstream os;
    os << "at the home pose the feet are not below the trunk origin (standing height "
       << nominal_height_m_ << " m); check joint axes and the home pose";
    fail(os.str());
  }
}

RobotModel RobotModel::WithTrunkPayload(double payload_kg) const {
  if (!(payload_kg >= 0.0) || !std::isfinite(payload_kg)) {
    std::ostringstream os;
    os << "payload_kg: expected a finite mass >= 0, found " << payload_kg;
    throw InputError(os.str());
  }
  RobotModel m = *this;
  InertialData& in = m.bodies_[0].inertial;
  const double ratio = (in.mass_kg + payload_kg) / in.mass_kg;
  in.mass_kg += payload_kg;
  in.I_com_L_kgm2 *= ratio;
  m.payload_kg_ += payload_kg;
  m.Finalize(name_);
  return m;
}

const JointData& RobotModel::joint(int j) const {
  TRACER_CHECK_MSG(j >= 0 && j < num_joints(), "joint index " << j);
  return joints_[j];
}

const LegData& RobotModel::leg(int leg) const {
  TRACER_CHECK_MSG(leg >= 0 && leg < kNumLegs, "leg index " << leg);
  return legs_[leg];
}

int RobotModel::JointIndex(int leg, int index_in_leg) const {
  TRACER_CHECK_MSG(index_in_leg >= 0 && index_in_leg < kJointsPerLeg, "joint-in-leg " << index_in_leg);
  return this->leg(leg).joints[index_in_leg];
}

Eigen::VectorXd RobotModel::effort_limits_Nm() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].limits.effort_Nm;
  return v;
}

Eigen::VectorXd RobotModel::velocity_limits_radps() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].limits.velocity_radps;
  return v;
}

Eigen::VectorXd RobotModel::lower_limits_rad() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].limits.lower_rad;
  return v;
}

Eigen::VectorXd RobotModel::upper_limits_rad() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].limits.upper_rad;
  return v;
}

Eigen::Vector3d RobotModel::home_q_leg_rad(int leg) const {
  const LegData& l = this->leg(leg);
  return {home_q_[l.joints[0]], home_q_[l.joints[1]], home_q_[l.joints[2]]};
}

double RobotModel::total_mass_kg() const {
  double m = 0.0;
  for (const auto& b : bodies_) m += b.inertial.mass_kg;
  return m;
}

int RobotModel::BodyOfLink(const std::string& link_name) const {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    for (const LinkFrame& f : bodies_[b].links) {
      if (f.name == link_name) return static_cast<int>(b);
    }
  }
  return -1;
}

std::vector<Eigen::Isometry3d> RobotModel::BodyPoses_B(const Eigen::VectorXd& q_rad) const {
  TRACER_CHECK_MSG(q_rad.size() == num_joints(),
                   "expected " << num_joints() << " joint positions, got " << q_rad.size());
  std::vector<Eigen::Isometry3d> T(bodies_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    const BodyData& b = bodies_[i];
    T[i] = T[b.parent] * b.T_P_J;
    T[i].linear() = T[i].linear() * AxisRotation(b.axis_L, q_rad[b.joint]);
  }
  return T;
}

void RobotModel::LegChain_B(int leg, const Eigen::Vector3d& q_leg_rad, Eigen::Vector3d* p_foot,
                            std::array<Eigen::Vector3d, 3>* origins,
                            std::array<Eigen::Vector3d, 3>* axes) const {
  const LegData& l = this->leg(leg);
  // Bodies of a leg form a chain hanging from the trunk (checked when built).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k < kJointsPerLeg; ++k) {
    const BodyData& b = bodies_[joints_[l.joints[k]].body];
    T = T * b.T_P_J;
    if (origins) (*origins)[k] = T.translation();
    if (axes) (*axes)[k] = T.linear() * b.axis_L;
    T.linear() = T.linear() * AxisRotation(b.axis_L, q_leg_rad[k]);
  }
  *p_foot = T * l.p_L_foot_m;
}

Eigen::Vector3d RobotModel::HipPosition_B(int leg) const {
  const LegData& l = this->leg(leg);
  return bodies_[joints_[l.joints[0]].body].T_P_J.translation();
}

Eigen::Vector3d RobotModel::FootPosition_B(int leg, const Eigen::Vector3d& q_leg_rad) const {
  Eigen::Vector3d p;
  LegChain_B(leg, q_leg_rad, &p, nullptr, nullptr);
  return p;
}

Eigen::Matrix3d RobotModel::FootJacobian_B(int leg, const Eigen::Vector3d& q_leg_rad) const {
  Eigen::Vector3d p;
  std::array<Eigen::Vector3d, 3> o, a;
  LegChain_B(leg, q_leg_rad, &p, &o, &a);
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) J.col(k) = a[k].cross(p - o[k]);
  return J;
}

Eigen::Vector3d RobotModel::NominalFootPosition_B(int leg) const {
  return FootPosition_B(leg, home_q_leg_rad(leg));
}

LegIkResult RobotModel::LegInverseKinematics(int leg, const Eigen::Vector3d& p_B_foot_m,
                                             const Eigen::Vector3d& q_seed_rad, double tolerance_m,
                                             int max_iterations) const {
  const LegData& l = this->leg(leg);
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[k] = joints_[l.joints[k]].limits.lower_rad;
    hi[k] = joints_[l.joints[k]].limits.upper_rad;
  }
  auto solve = [&](Eigen::Vector3d q) {
    LegIkResult r;
    q = q.cwiseMax(lo).cwiseMin(hi);
    Eigen::Vector3d e = p_B_foot_m - FootPosition_B(leg, q);
    double err = e.norm();
    // Levenberg-Marquardt: the damping keeps steps bounded near the straight-
    // leg singularity, where plain Newton jumps.
    double lambda = 1e-3;
    int it = 0;
    for (; it < max_iterations && err > tolerance_m; ++it) {
      const Eigen::Matrix3d J = FootJacobian_B(leg, q);
      const Eigen::Matrix3d A = J.transpose() * J + lambda * Eigen::Matrix3d::Identity();
      const Eigen::Vector3d dq = A.partialPivLu().solve(J.transpose() * e);
      const Eigen::Vector3d q_new = (q + dq).cwiseMax(lo).cwiseMin(hi);
      const Eigen::Vector3d e_new = p_B_foot_m - FootPosition_B(leg, q_new);
      if (e_new.norm() < err) {
        q = q_new;
        e = e_new;
        err = e_new.norm();
        lambda = std::max(lambda * 0.3, 1e-9);
      } else {
        lambda *= 10.0;
        if (lambda > 1e6) break;
      }
    }
    r.q_leg_rad = q;
    r.residual_m = err;
    r.iterations = it;
    r.converged = err <= tolerance_m;
    return r;
  };
  LegIkResult r = solve(q_seed_rad);
  if (!r.converged) {
    LegIkResult r2 = solve(home_q_leg_rad(leg));
    r2.iterations += r.iterations;
    if (r2.residual_m < r.residual_m) r = r2;
  }
  return r;
}

RigidBodyInertia RobotModel::CompositeInertia_B(const Eigen::VectorXd& q_rad) const {
  const std::vector<Eigen::Isometry3d> T = BodyPoses_B(q_rad);
  RigidBodyInertia out;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const InertialData& in = bodies_[i].inertial;
    out.mass_kg += in.mass_kg;
    mc += in.mass_kg * (T[i] * in.p_L_com_m);
  }
  out.p_B_com_m = mc / out.mass_kg;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const InertialData& in = bodies_[i].inertial;
    const Eigen::Matrix3d R = T[i].linear();
    const Eigen::Vector3d d = T[i] * in.p_L_com_m - out.p_B_com_m;
    I += R * in.I_com_L_kgm2 * R.transpose() +
         in.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  out.I_com_B_kgm2 = 0.5 * (I + I.transpose());
  return out;
}

}  // namespace tracer

#include "plugins/execution/nmpc/centroidal_nlp.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/common/check.h"
#include "core/common/error.h"

namespace tracer::nmpc {
namespace {

constexpr double kInfinity = 1e19;  // Ipopt's default nlp_{lower,upper}_bound_inf
constexpr double kEdgeSigns[kEdgesPerLeg][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};

int StanceCount(const std::array<ContactNode, kNumLegs>& contacts) {
  int n = 0;
  for (const ContactNode& c : contacts) n += c.in_stance ? 1 : 0;
  return n;
}

}  // namespace

const char* ToString(SwingLegForces s) {
  return s == SwingLegForces::kZeroForceMap ? "zero_force_map" : "bounded_at_zero";
}

SwingLegForces ParseSwingLegForces(const std::string& name) {
  if (name == "zero_force_map") return SwingLegForces::kZeroForceMap;
  if (name == "bounded_at_zero") return SwingLegForces::kBoundedAtZero;
  throw InputError("nmpc swing_leg_forces: expected \"zero_force_map\" or \"bounded_at_zero\", found \"" + name +
                   "\"");
}

const std::vector<std::string>& CentroidalNlp::cost_term_names() {
  static const std::vector<std::string> names = {"drift",         "body_height",  "body_velocity",
                                                 "level_posture", "heading",      "angular_rate",
                                                 "yaw_rate",      "force_regularisation"};
  return names;
}

CentroidalNlp::CentroidalNlp(const SrbParams& params, const NlpShape& shape, const CostWeights& weights,
                             SwingLegForces swing)
    : dynamics_(params), shape_(shape), weights_(weights), swing_(swing) {
  TRACER_CHECK_MSG(shape.num_stages >= 1 && shape.dt_s > 0.0, "bad NMPC shape");
  TRACER_CHECK(params.mass_kg > 0.0);
  const int N = shape.num_stages;

  for (int k = 0; k < N; ++k) {
    variable_sets_.push_back({"force_coeffs[" + std::to_string(k) + "]", ForceIndex(k, 0), kForceCoeffsPerStage});
    variable_sets_.push_back({"state[" + std::to_string(k + 1) + "]", StateAfterStage(k), kStateSize});
    constraint_sets_.push_back({"dynamics[" + std::to_string(k) + "]", DynamicsRow(k), kStateSize});
    constraint_sets_.push_back({"normal_force_limit[" + std::to_string(k) + "]", NormalForceRow(k, 0), kNumLegs});
  }

  // Jacobian pattern, one stage at a time. Sub-blocks follow the structural
  // zeros of the SRB linearisation so that no fill is declared that the
  // dynamics can never produce (it would cost factorisation time).
  using SI = StateIndex;
  stage_blocks_.resize(N);
  for (int k = 0; k < N; ++k) {
    StageBlocks& b = stage_blocks_[k];
    const int r = DynamicsRow(k);
    if (k > 0) {
      const int c = StateAfterStage(k - 1);
      b.pos_pos = jacobian_.AddDiagonal(r + SI::kPos, c + SI::kPos, 3);
      b.pos_vel = jacobian_.AddDiagonal(r + SI::kPos, c + SI::kVel, 3);
      b.vel_vel = jacobian_.AddDiagonal(r + SI::kVel, c + SI::kVel, 3);
      b.rpy_rpy = jacobian_.AddDense(r + SI::kRpy, c + SI::kRpy, 3, 3);
      b.rpy_omega = jacobian_.AddDense(r + SI::kRpy, c + SI::kOmega, 3, 3);
      b.omega_pos = jacobian_.AddDense(r + SI::kOmega, c + SI::kPos, 3, 3);
      b.omega_rpy = jacobian_.AddDense(r + SI::kOmega, c + SI::kRpy, 3, 3);
      b.omega_omega = jacobian_.AddDense(r + SI::kOmega, c + SI::kOmega, 3, 3);
    }
    b.vel_force = jacobian_.AddDense(r + SI::kVel, ForceIndex(k, 0), 3, kForceCoeffsPerStage);
    b.omega_force = jacobian_.AddDense(r + SI::kOmega, ForceIndex(k, 0), 3, kForceCoeffsPerStage);
    b.next_state = jacobian_.AddDiagonal(r, StateAfterStage(k), kStateSize);
    for (int leg = 0; leg < kNumLegs; ++leg)
      b.normal_force[leg] = jacobian_.AddDense(NormalForceRow(k, leg), ForceIndex(k, leg), 1, kEdgesPerLeg);
  }

  hessian_diagonal_ = hessian_.AddDiagonal(0, 0, num_variables());
  hessian_diag_.resize(num_variables());
  for (int k = 0; k < N; ++k) {
    State q;
    StateWeights(k, &q);
    hessian_diag_.segment<kForceCoeffsPerStage>(ForceIndex(k, 0)).setConstant(weights_.force);
    hessian_diag_.segment<kStateSize>(StateAfterStage(k)) = q;
  }
  TRACER_CHECK_MSG((hessian_diag_.array() > 0.0).all(),
                   "every cost weight must be positive: a zero weight leaves the Hessian singular");

  // Valid default data: standing still, no contacts.
  NlpData initial;
  initial.x_ref.assign(N, State::Zero());
  initial.contacts.assign(N, {});
  SetData(initial);
}

void CentroidalNlp::StateWeights(int k, State* q) const {
  using SI = StateIndex;
  const CostWeights& w = weights_;
  q->segment<3>(SI::kPos) << w.position_xy, w.position_xy, w.height;
  q->segment<3>(SI::kVel) << w.velocity_xy, w.velocity_xy, w.velocity_z;
  q->segment<3>(SI::kRpy) << w.roll_pitch, w.roll_pitch, w.yaw;
  q->segment<3>(SI::kOmega) << w.angular_rate_xy, w.angular_rate_xy, w.yaw_rate;
  if (k == shape_.num_stages - 1) *q *= w.terminal_factor;
}

void CentroidalNlp::SetData(const NlpData& data) {
  const std::size_t N = static_cast<std::size_t>(shape_.num_stages);
  TRACER_CHECK_MSG(data.x_ref.size() == N && data.contacts.size() == N,
                   "NMPC data sized for " << data.x_ref.size() << "/" << data.contacts.size()
                                          << " stages, problem has " << N);
  TRACER_CHECK(data.friction_coefficient > 0.0 && data.max_normal_force_N > 0.0);
  for (const auto& stage : data.contacts)
    for (const ContactNode& c : stage)
      TRACER_CHECK_MSG(std::abs(c.n_W.norm() - 1.0) < 1e-6 && std::abs(c.t1_W.norm() - 1.0) < 1e-6 &&
                           std::abs(c.n_W.dot(c.t1_W)) < 1e-6,
                       "contact frame must be orthonormal");
  data_ = data;
  // Pyramid edges, scaled so that λ is in body weights: f_n = m g Σλ.
  const double mu = data_.friction_coefficient;
  const double weight_N = params().mass_kg * params().gravity_W_mps2.norm();
  edges_.resize(N);
  for (std::size_t k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const ContactNode& c = data_.contacts[k][leg];
      auto& E = edges_[k][leg];
      if (!c.in_stance) {
        E.setZero();
        continue;
      }
      const Eigen::Vector3d t2 = c.n_W.cross(c.t1_W);
      for (int e = 0; e < kEdgesPerLeg; ++e)
        E.col(e) = weight_N * (c.n_W + mu * (kEdgeSigns[e][0] * c.t1_W + kEdgeSigns[e][1] * t2));
    }
}

const double* CentroidalNlp::StatePtr(const double* z, int k) const {
  return k == 0 ? data_.x0.data() : z + StateAfterStage(k - 1);
}

Eigen::Vector3d CentroidalNlp::ForceW(const double* z, int k, int leg) const {
  return EdgeMatrix(k, leg) * Eigen::Map<const Eigen::Vector4d>(z + ForceIndex(k, leg));
}

void CentroidalNlp::ForcesOfStage(const double* z, int k, std::array<Eigen::Vector3d, kNumLegs>* f_W) const {
  for (int leg = 0; leg < kNumLegs; ++leg) (*f_W)[leg] = ForceW(z, k, leg);
}

double CentroidalNlp::NominalCoefficient(int k) const {
  const int n = StanceCount(data_.contacts[k]);
  return n == 0 ? 0.0 : 1.0 / (kEdgesPerLeg * n);
}

Eigen::Vector4d CentroidalNlp::CoefficientsForForce(int k, int leg, const Eigen::Vector3d& f_W) const {
  const ContactNode& c = data_.contacts[k][leg];
  if (!c.in_stance) return Eigen::Vector4d::Zero();
  // With edges n + μ(s1 t1 + s2 t2) and f = f_n n + μ(a t1 + b t2) (in body
  // weights), the product form λ_{s1 s2} = f_n (1 + s1 a/f_n)(1 + s2 b/f_n)/4
  // reproduces f exactly and is non-negative iff |a|, |b| ≤ f_n, i.e. iff f
  // lies inside the pyramid. Forces outside are clipped onto it.
  const double weight_N = params().mass_kg * params().gravity_W_mps2.norm();
  const double mu = data_.friction_coefficient;
  const double fn = f_W.dot(c.n_W) / weight_N;
  if (fn <= 0.0) return Eigen::Vector4d::Zero();
  const double a = std::clamp(f_W.dot(c.t1_W) / (weight_N * mu), -fn, fn);
  const double b = std::clamp(f_W.dot(c.n_W.cross(c.t1_W)) / (weight_N * mu), -fn, fn);
  Eigen::Vector4d lambda;
  for (int e = 0; e < kEdgesPerLeg; ++e)
    lambda(e) = 0.25 * fn * (1.0 + kEdgeSigns[e][0] * a / fn) * (1.0 + kEdgeSigns[e][1] * b / fn);
  return lambda;
}

void CentroidalNlp::Bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  const double weight_N = params().mass_kg * params().gravity_W_mps2.norm();
  for (int k = 0; k < shape_.num_stages; ++k) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool stance = data_.contacts[k][leg].in_stance;
      for (int e = 0; e < kEdgesPerLeg; ++e) {
        x_l[ForceIndex(k, leg) + e] = 0.0;
        // Swing legs carry no force: bounded at zero, or mapped to zero force.
        x_u[ForceIndex(k, leg) + e] = (stance || swing_ == SwingLegForces::kZeroForceMap) ? kInfinity : 0.0;
      }
      g_l[NormalForceRow(k, leg)] = -kInfinity;
      g_u[NormalForceRow(k, leg)] = data_.max_normal_force_N / weight_N;
    }
    for (int i = 0; i < kStateSize; ++i) {
      x_l[StateAfterStage(k) + i] = -kInfinity;
      x_u[StateAfterStage(k) + i] = kInfinity;
      g_l[DynamicsRow(k) + i] = 0.0;
      g_u[DynamicsRow(k) + i] = 0.0;
    }
  }
}

std::vector<double> CentroidalNlp::CostTerms(const double* z) const {
  using SI = StateIndex;
  std::vector<double> terms(cost_term_names().size(), 0.0);
  for (int k = 0; k < shape_.num_stages; ++k) {
    State q;
    StateWeights(k, &q);
    const State e = Eigen::Map<const State>(z + StateAfterStage(k)) - data_.x_ref[k];
    const State c = 0.5 * q.cwiseProduct(e.cwiseAbs2());
    terms[0] += c(SI::kPos) + c(SI::kPos + 1);
    terms[1] += c(SI::kPos + 2);
    terms[2] += c.segment<3>(SI::kVel).sum();
    terms[3] += c(SI::kRpy) + c(SI::kRpy + 1);
    terms[4] += c(SI::kRpy + 2);
    terms[5] += c(SI::kOmega) + c(SI::kOmega + 1);
    terms[6] += c(SI::kOmega + 2);
    const double nominal = NominalCoefficient(k);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double ref = data_.contacts[k][leg].in_stance ? nominal : 0.0;
      for (int e2 = 0; e2 < kEdgesPerLeg; ++e2) {
        const double d = z[ForceIndex(k, leg) + e2] - ref;
        terms[7] += 0.5 * weights_.force * d * d;
      }
    }
  }
  return terms;
}

double CentroidalNlp::Cost(const double* z) const {
  double total = 0.0;
  for (double t : CostTerms(z)) total += t;
  return total;
}

void CentroidalNlp::CostGradient(const double* z, double* grad) const {
  for (int k = 0; k < shape_.num_stages; ++k) {
    const int s = StateAfterStage(k);
    Eigen::Map<State> g(grad + s);
    g = hessian_diag_.segment<kStateSize>(s).cwiseProduct(Eigen::Map<const State>(z + s) - data_.x_ref[k]);
    const double nominal = NominalCoefficient(k);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double ref = data_.contacts[k][leg].in_stance ? nominal : 0.0;
      for (int e = 0; e < kEdgesPerLeg; ++e) {
        const int i = ForceIndex(k, leg) + e;
        grad[i] = weights_.force * (z[i] - ref);
      }
    }
  }
}

void CentroidalNlp::Constraints(const double* z, double* g) const {
  std::array<Eigen::Vector3d, kNumLegs> f_W, p_foot;
  for (int k = 0; k < shape_.num_stages; ++k) {
    ForcesOfStage(z, k, &f_W);
    for (int leg = 0; leg < kNumLegs; ++leg) p_foot[leg] = data_.contacts[k][leg].p_W_foot;
    const Eigen::Map<const State> x(StatePtr(z, k));
    const Eigen::Map<const State> x_next(z + StateAfterStage(k));
    Eigen::Map<State>(g + DynamicsRow(k)) = x_next - x - shape_.dt_s * dynamics_.Derivative(x, f_W, p_foot);
    for (int leg = 0; leg < kNumLegs; ++leg)
      g[NormalForceRow(k, leg)] = Eigen::Map<const Eigen::Vector4d>(z + ForceIndex(k, leg)).sum();
  }
}

double CentroidalNlp::ConstraintViolation(const double* z) const {
  std::vector<double> g(num_constraints());
  Constraints(z, g.data());
  const double f_max = data_.max_normal_force_N / (params().mass_kg * params().gravity_W_mps2.norm());
  double violation = 0.0;
  for (int k = 0; k < shape_.num_stages; ++k) {
    for (int i = 0; i < kStateSize; ++i) violation = std::max(violation, std::abs(g[DynamicsRow(k) + i]));
    for (int leg = 0; leg < kNumLegs; ++leg) violation = std::max(violation, g[NormalForceRow(k, leg)] - f_max);
  }
  return violation;
}

void CentroidalNlp::Jacobian(const double* z, double* values) const {
  using SI = StateIndex;
  const double dt = shape_.dt_s;
  std::array<Eigen::Vector3d, kNumLegs> f_W, p_foot;
  std::array<Eigen::Matrix<double, kStateSize, 3>, kNumLegs> df_dforce;
  State xdot;
  StateJacobian A;
  for (int k = 0; k < shape_.num_stages; ++k) {
    const StageBlocks& b = stage_blocks_[k];
    ForcesOfStage(z, k, &f_W);
    for (int leg = 0; leg < kNumLegs; ++leg) p_foot[leg] = data_.contacts[k][leg].p_W_foot;
    dynamics_.Linearize(Eigen::Map<const State>(StatePtr(z, k)), f_W, p_foot, &xdot, &A, &df_dforce);

    if (k > 0) {
      // ∂/∂x_k of x_{k+1} − x_k − dt f(x_k, ·) = −I − dt A.
      const StateJacobian D = -StateJacobian::Identity() - dt * A;
      jacobian_.WriteDiagonalConstant(b.pos_pos, -1.0, values);
      jacobian_.WriteDiagonalConstant(b.pos_vel, -dt, values);
      jacobian_.WriteDiagonalConstant(b.vel_vel, -1.0, values);
      jacobian_.Write(b.rpy_rpy, D.block<3, 3>(SI::kRpy, SI::kRpy), values);
      jacobian_.Write(b.rpy_omega, D.block<3, 3>(SI::kRpy, SI::kOmega), values);
      jacobian_.Write(b.omega_pos, D.block<3, 3>(SI::kOmega, SI::kPos), values);
      jacobian_.Write(b.omega_rpy, D.block<3, 3>(SI::kOmega, SI::kRpy), values);
      jacobian_.Write(b.omega_omega, D.block<3, 3>(SI::kOmega, SI::kOmega), values);
    }
    Eigen::Matrix<double, 3, kForceCoeffsPerStage> d_vel, d_omega;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Matrix<double, 3, kEdgesPerLeg>& E = EdgeMatrix(k, leg);
      d_vel.middleCols<kEdgesPerLeg>(leg * kEdgesPerLeg) = -dt * df_dforce[leg].middleRows<3>(SI::kVel) * E;
      d_omega.middleCols<kEdgesPerLeg>(leg * kEdgesPerLeg) = -dt * df_dforce[leg].middleRows<3>(SI::kOmega) * E;
      jacobian_.Write(b.normal_force[leg], Eigen::Matrix<double, 1, kEdgesPerLeg>::Ones(), values);
    }
    jacobian_.Write(b.vel_force, d_vel, values);
    jacobian_.Write(b.omega_force, d_omega, values);
    jacobian_.WriteDiagonalConstant(b.next_state, 1.0, values);
  }
}

void CentroidalNlp::Hessian(double obj_factor, double* values) const {
  hessian_.WriteDiagonal(hessian_diagonal_, obj_factor * hessian_diag_, values);
}

void CentroidalNlp::InitialGuess(double* z) const {
  for (int k = 0; k < shape_.num_stages; ++k) {
    const double nominal = NominalCoefficient(k);
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int e = 0; e < kEdgesPerLeg; ++e)
        z[ForceIndex(k, leg) + e] = data_.contacts[k][leg].in_stance ? nominal : SwingCoefficientStart(0.1);
    Eigen::Map<State>(z + StateAfterStage(k)) = data_.x_ref[k];
  }
}

}  // namespace tracer::nmpc

#pragma once
// The centroidal NMPC as a nonlinear program, free of any solver types.
//
// Decision variables, stage k = 0 … N−1 (stage-major, so the KKT matrix is
// block-banded):
//   force_coeffs[k]  16  per leg, 4 friction-pyramid edge coefficients
//   state[k+1]       12  SRB state at node k+1 (x_0 is the measured state,
//                        a parameter, not a variable)
// A leg's contact force at stage k is f_W = m g · E λ with the pyramid edges
// E = [n + μ(±t1 ± t2)] about the terrain normal n, so that
//   f_n = m g Σλ, |f·t1| ≤ μ f_n, |f·t2| ≤ μ f_n  ⇔  λ ≥ 0.
// The friction pyramid becomes simple bounds (cheap for an interior-point
// method: no slack, no constraint row), the force is exactly linear in the
// variables, and λ is dimensionless (fractions of the robot's weight), which
// keeps the KKT matrix well scaled.
//
// Swing legs carry no force. Two equivalent treatments (SwingLegForces):
//   kZeroForceMap   (default) E = 0 for a swing leg, so its force is exactly
//                   zero whatever λ; its λ stay in the problem as decoupled
//                   variables pulled to ~0 by the regularisation. The NLP's
//                   structure is then identical at every solve, which lets
//                   Ipopt reuse its spaces, KKT pattern and linear-solver
//                   analysis between solves (see nmpc_solver.cc).
//   kBoundedAtZero  λ bounded at [0, 0]; Ipopt removes them (make_parameter),
//                   so the structure changes with the contact schedule.
//
// Constraints, stage k:
//   dynamics[k]           12  x_{k+1} − x_k − dt f(x_k, f_k) = 0
//   normal_force_limit[k]  4  Σ_e λ_{k,leg,e} ≤ f_max / (m g)   (f_n ≤ f_max)
//
// Cost: ½ Σ_k ‖x_{k+1} − x_ref,k‖²_Q (×terminal factor at k = N−1)
//     + ½ Σ_k ‖λ_k − λ_nominal,k‖²_R, each diagonal weight a named term.
// The cost is quadratic, so its Hessian is constant and diagonal; the
// Lagrangian Hessian offered to the solver is the Gauss-Newton one (cost
// Hessian only, constraint curvature dropped), constant and positive definite.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plugins/execution/nmpc/block_sparsity.h"
#include "plugins/execution/nmpc/srb_dynamics.h"

namespace tracer::nmpc {

inline constexpr int kEdgesPerLeg = 4;
inline constexpr int kForceCoeffsPerStage = kNumLegs * kEdgesPerLeg;  // 16
inline constexpr int kVarsPerStage = kForceCoeffsPerStage + kStateSize;  // 28
inline constexpr int kConstraintsPerStage = kStateSize + kNumLegs;       // 16

/// How swing legs are kept at zero force (see the file comment).
enum class SwingLegForces { kZeroForceMap, kBoundedAtZero };
const char* ToString(SwingLegForces s);
/// Parses "zero_force_map" / "bounded_at_zero"; throws InputError otherwise.
SwingLegForces ParseSwingLegForces(const std::string& name);

/// Shape of the problem: fixed at construction (sparsity depends on it).
struct NlpShape {
  int num_stages = 12;  ///< N: force intervals; the horizon is N·dt
  double dt_s = 0.02;   ///< node spacing
};

/// Diagonal cost weights, each in 1/(unit²) of its quantity.
struct CostWeights {
  double position_xy = 1.0;      ///< drift from the integrated reference path, 1/m²
  double height = 2500.0;        ///< trunk height, 1/m²
  double velocity_xy = 100.0;    ///< 1/(m/s)²
  double velocity_z = 25.0;      ///< 1/(m/s)²
  double roll_pitch = 400.0;     ///< level posture, 1/rad²
  double yaw = 25.0;             ///< heading along the integrated yaw-rate command, 1/rad²
  double angular_rate_xy = 4.0;  ///< 1/(rad/s)²
  double yaw_rate = 25.0;        ///< 1/(rad/s)²
  double force = 10.0;           ///< force coefficients about the static split, 1/(m g)²
  double terminal_factor = 2.0;  ///< multiplies the state weights at the last node
};

/// One leg at one stage.
struct ContactNode {
  bool in_stance = false;
  Eigen::Vector3d p_W_foot = Eigen::Vector3d::Zero();  ///< contact point, m
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();      ///< terrain normal (unit)
  Eigen::Vector3d t1_W = Eigen::Vector3d::UnitX();     ///< first pyramid tangent (unit, ⟂ n)
};

/// Everything that changes between solves.
struct NlpData {
  State x0 = State::Zero();                                  ///< measured state (node 0)
  std::vector<State> x_ref;                                  ///< N entries; x_ref[k] targets x_{k+1}
  std::vector<std::array<ContactNode, kNumLegs>> contacts;   ///< N entries; contacts[k] acts over stage k
  double friction_coefficient = 0.5;                         ///< μ of the pyramid
  double max_normal_force_N = 150.0;                         ///< f_max
};

/// A named contiguous index range (variable set, constraint set).
struct NamedRange {
  std::string name;
  int begin = 0;
  int size = 0;
};

class CentroidalNlp {
 public:
  CentroidalNlp(const SrbParams& params, const NlpShape& shape, const CostWeights& weights,
                SwingLegForces swing = SwingLegForces::kZeroForceMap);

  /// Replaces the per-solve data. Throws InvariantError on wrong sizes.
  void SetData(const NlpData& data);
  const NlpData& data() const { return data_; }
  const NlpShape& shape() const { return shape_; }
  const SrbParams& params() const { return dynamics_.params(); }
  const CostWeights& weights() const { return weights_; }
  SwingLegForces swing_leg_forces() const { return swing_; }
  /// Value given to the coefficients of a swing leg at a start point for
  /// barrier parameter mu: 0 when bounded at zero, else the minimiser of
  /// ½ w λ² − mu log λ, √(mu / w), so that these decoupled variables start
  /// on the central path instead of costing Newton iterations.
  double SwingCoefficientStart(double mu) const {
    return swing_ == SwingLegForces::kBoundedAtZero ? 0.0 : std::sqrt(mu / weights_.force);
  }

  int num_variables() const { return shape_.num_stages * kVarsPerStage; }
  int num_constraints() const { return shape_.num_stages * kConstraintsPerStage; }
  const std::vector<NamedRange>& variable_sets() const { return variable_sets_; }
  const std::vector<NamedRange>& constraint_sets() const { return constraint_sets_; }
  /// Names of the cost terms, in the order CostTerms() returns them.
  static const std::vector<std::string>& cost_term_names();

  /// Index of the first edge coefficient of `leg` at stage k.
  static int ForceIndex(int k, int leg) { return k * kVarsPerStage + leg * kEdgesPerLeg; }
  /// Index of the first entry of state x_{k+1} (state after stage k).
  static int StateAfterStage(int k) { return k * kVarsPerStage + kForceCoeffsPerStage; }
  static int DynamicsRow(int k) { return k * kConstraintsPerStage; }
  static int NormalForceRow(int k, int leg) { return k * kConstraintsPerStage + kStateSize + leg; }

  /// Variable and constraint bounds (±1e19 for none, Ipopt's convention).
  void Bounds(double* x_l, double* x_u, double* g_l, double* g_u) const;

  double Cost(const double* z) const;
  /// Per-term costs, summing to Cost(z).
  std::vector<double> CostTerms(const double* z) const;
  void CostGradient(const double* z, double* grad) const;
  void Constraints(const double* z, double* g) const;
  /// Max-norm violation of the constraint bounds at z.
  double ConstraintViolation(const double* z) const;

  int jacobian_nonzeros() const { return jacobian_.num_nonzeros(); }
  void JacobianStructure(int* rows, int* cols) const { jacobian_.Structure(rows, cols); }
  void Jacobian(const double* z, double* values) const;

  /// Lower triangle of the Gauss-Newton Lagrangian Hessian: obj_factor × cost Hessian.
  int hessian_nonzeros() const { return hessian_.num_nonzeros(); }
  void HessianStructure(int* rows, int* cols) const { hessian_.Structure(rows, cols); }
  void Hessian(double obj_factor, double* values) const;

  /// World-frame contact force of `leg` over stage k, N.
  Eigen::Vector3d ForceW(const double* z, int k, int leg) const;
  /// Edge coefficients whose force is closest to f_W in the least-squares
  /// sense among non-negative ones (used to seed warm starts); zero when swing.
  Eigen::Vector4d CoefficientsForForce(int k, int leg, const Eigen::Vector3d& f_W) const;
  /// Nominal (static weight split) coefficient of every edge of a stance leg at stage k.
  double NominalCoefficient(int k) const;

  /// A feasible-ish cold start: static weight split, states on the reference.
  void InitialGuess(double* z) const;

 private:
  /// m g · E of a leg at stage k (zero for a swing leg).
  const Eigen::Matrix<double, 3, kEdgesPerLeg>& EdgeMatrix(int k, int leg) const { return edges_[k][leg]; }
  const double* StatePtr(const double* z, int k) const;  ///< x_k (k = 0 is x0)
  void StateWeights(int k, State* q) const;
  void ForcesOfStage(const double* z, int k, std::array<Eigen::Vector3d, kNumLegs>* f_W) const;

  SrbDynamics dynamics_;
  NlpShape shape_;
  CostWeights weights_;
  SwingLegForces swing_;
  NlpData data_;
  std::vector<std::array<Eigen::Matrix<double, 3, kEdgesPerLeg>, kNumLegs>> edges_;  ///< per SetData
  std::vector<NamedRange> variable_sets_;
  std::vector<NamedRange> constraint_sets_;

  // Jacobian blocks of one stage, declared once.
  struct StageBlocks {
    // w.r.t. x_k (absent for k = 0)
    BlockSparsity::Handle pos_pos, pos_vel, vel_vel, rpy_rpy, rpy_omega, omega_pos, omega_rpy, omega_omega;
    BlockSparsity::Handle vel_force, omega_force;  // w.r.t. λ_k
    BlockSparsity::Handle next_state;              // w.r.t. x_{k+1}
    std::array<BlockSparsity::Handle, kNumLegs> normal_force;
  };
  BlockSparsity jacobian_;
  std::vector<StageBlocks> stage_blocks_;
  BlockSparsity hessian_;
  BlockSparsity::Handle hessian_diagonal_;
  Eigen::VectorXd hessian_diag_;  ///< cost Hessian diagonal (constant)
};

}  // namespace tracer::nmpc

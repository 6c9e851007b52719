#pragma once
// Typed messages exchanged between the four TRACER layers (paper Fig. 1).
// Units and frames are in the field names: _m, _mps, _rad, _radps, _Nm, _J, _s;
// _W = world frame (z up), _B = body (trunk) frame (x forward, z up).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/param.h"

namespace tracer {

/// Index of an objective in every 3-vector of weights or costs.
enum class ObjectiveIndex : int { kMotion = 0, kStability = 1, kEnergy = 2 };

/// Three non-negative weights summing to one. Base of the two simplex types;
/// construct through the derived types so η and β never mix.
class SimplexWeights {
 public:
  static constexpr double kTolerance = kSimplexTolerance;
  /// Empty string when `w` lies on the simplex, else a description of why not.
  static std::string Violation(const std::array<double, 3>& w);

  const std::array<double, 3>& weights() const { return w_; }
  double motion() const { return w_[0]; }
  double stability() const { return w_[1]; }
  double energy() const { return w_[2]; }
  bool operator==(const SimplexWeights& o) const { return w_ == o.w_; }

 protected:
  /// Throws InputError naming `what` when `w` is off the simplex.
  SimplexWeights(const std::array<double, 3>& w, const char* what);

 private:
  std::array<double, 3> w_;
};

/// η: the external physical preference over Motion, Stability, Energy.
class Preference : public SimplexWeights {
 public:
  explicit Preference(const std::array<double, 3>& w) : SimplexWeights(w, "preference eta") {}
  static Preference Balanced() { return Preference({1.0 / 3, 1.0 / 3, 1.0 / 3}); }
};

/// β: the internal conditioning variable of the Strategy policy. Not η.
class Conditioning : public SimplexWeights {
 public:
  explicit Conditioning(const std::array<double, 3>& w) : SimplexWeights(w, "conditioning beta") {}
  static Conditioning Balanced() { return Conditioning({1.0 / 3, 1.0 / 3, 1.0 / 3}); }
};

/// The paper's four conditioning anchors (IV-A): β_bal, β_M, β_S, β_E.
/// Internal conditioning settings, not physical preferences.
inline constexpr std::array<std::array<double, 3>, 4> kConditioningAnchors = {{{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                                                              {0.70, 0.15, 0.15},
                                                                              {0.15, 0.70, 0.15},
                                                                              {0.15, 0.15, 0.70}}};

/// Θ: the Strategy action, a high-level meta-action (paper Eq. 1). The three
/// required fields are the current study's 3-D action; the optional ones are
/// read by an Execution layer when present, otherwise held at nominal values.
/// Each field is declared once more, with its unit and accepted range, in
/// kThetaComponents (core/layers/theta.h), from which everything that lists
/// Θ derives.
struct StrategyAction {
  double v_x_mps = 0.0;         ///< forward velocity command, body frame
  double omega_z_radps = 0.0;   ///< yaw-rate command
  double body_height_m = 0.28;  ///< trunk height above the terrain under it
  std::optional<double> swing_height_m;  ///< swing apex above the lift-off/touch-down line
  std::optional<double> gait_period_s;   ///< full gait cycle
  std::optional<double> duty_factor;     ///< stance fraction of the cycle, (0, 1)

  /// True when every present field is finite.
  bool IsFinite() const;
};

/// g: the task specification. The current study uses a point goal.
struct Task {
  Eigen::Vector2d p_W_goal_m = Eigen::Vector2d::Zero();  ///< goal position (x, y)
  double success_radius_m = 0.25;                          ///< reached when closer than this
  double timeout_s = 30.0;                                 ///< episode time limit
};

/// c: context features the Objective layer may use (paper III-A). These are
/// the designer-known descriptors of a terrain context, not hidden state.
struct ContextFeatures {
  std::string name;
  double terrain_amplitude_m = 0.0;
  double friction = 1.0;
  double payload_kg = 0.0;
  bool compliant_ground = false;
  /// Lowest μ of the ground anywhere: the base ground and every patch.
  double min_friction = 1.0;
  /// Largest contact compliance 1/k of the ground anywhere (base and
  /// patches), in m/N; 0 when the ground is rigid everywhere.
  double max_compliance_m_per_N = 0.0;
};

/// o_t: what the Strategy and Interaction layers observe at a decision step.
struct Observation {
  double t_s = 0.0;
  Eigen::Vector2d goal_B_m = Eigen::Vector2d::Zero();  ///< goal in the yaw-aligned body frame
  double goal_distance_m = 0.0;
  Eigen::Vector3d v_B_mps = Eigen::Vector3d::Zero();     ///< base linear velocity, body frame
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();   ///< base angular velocity, body frame
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double base_height_m = 0.0;                 ///< trunk height above the terrain under it
  std::vector<double> height_scan_m;          ///< terrain heights relative to the base: docs/writing_a_plugin.md
  StrategyAction previous_action;             ///< Θ_{t-1}
};

/// z_int: the Interaction representation (empty for the `none` plugin).
struct InteractionLatent {
  std::vector<double> z;
  /// SHA-256 of the model that produced z ("" when none): a Strategy trained
  /// with one Interaction model refuses the z of another.
  std::string model_sha256;
};

/// r_t: the robot's realised response over one decision interval, from the
/// simulator's sensing (docs/interaction.md). Means over the interval's
/// physics steps; "stance" = established foot contacts.
struct Response {
  static constexpr int kSize = 6;
  /// Component names, in order: forward velocity along the trunk's heading
  /// [m/s], yaw rate [rad/s], trunk height above the terrain under it [m],
  /// slip speed of stance feet [m/s], mechanical power |τ·q̇| [W], sinkage
  /// of stance feet below the terrain surface [m].
  static constexpr std::array<const char*, kSize> kNames = {"v_forward_mps", "yaw_rate_radps", "height_m",
                                                            "slip_mps",      "power_W",        "sinkage_m"};
  std::array<double, kSize> values{};
};

/// r̂ for the interval about to run, and the scale σ of each component
/// (from the model's training data) the prediction error is normalised by.
struct ResponsePrediction {
  std::array<double, Response::kSize> r_hat{};
  std::array<double, Response::kSize> sigma{};
};

/// RMS over the components of (r̂ − r)/σ: the normalised prediction error
/// of one interval, stored per decision as `response_error`.
double ResponseError(const ResponsePrediction& p, const Response& r);

/// H_t = {o_{t-K:t}, Θ_{t-K:t-1}, r_{t-K:t-1}}: kept by the runner, oldest
/// first; responses[i] is what followed actions[i].
struct InteractionHistory {
  std::vector<Observation> observations;   ///< o_{t-K} ... o_t
  std::vector<StrategyAction> actions;     ///< Θ_{t-K} ... Θ_{t-1}
  std::vector<Response> responses;         ///< r_{t-K} ... r_{t-1}
};

/// x_t: the low-level robot state estimate given to the Execution layer.
/// Joint vectors follow the robot model's actuated-joint order.
struct RobotState {
  double t_s = 0.0;
  Eigen::Vector3d p_W_base_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W_base_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W_base_radps = Eigen::Vector3d::Zero();
  Eigen::VectorXd q_rad;
  Eigen::VectorXd qd_radps;
  std::array<bool, 4> foot_contact{};  ///< contact estimate per leg (model leg order)
};

/// u_t: joint torques, actuated-joint order. The simulator clips to limits.
struct JointTorques {
  Eigen::VectorXd tau_Nm;
};

/// One optimiser solve, recorded by the runner (Execution layers that solve
/// an optimisation report one per solve).
struct SolveRecord {
  double t_s = 0.0;
  int status = 0;                 ///< solver's own return code
  bool converged = false;         ///< solver reported success
  bool used_fallback = false;     ///< controller applied the shifted previous solution
  int iterations = 0;
  double solve_time_ms = 0.0;     ///< wall clock
  double cost = 0.0;
  double constraint_violation = 0.0;
};

/// Per-decision costs (paper IV-B) and reward r_t = -β·C - C_aux.
struct DecisionCosts {
  double c_motion = 0.0;
  double c_stability = 0.0;
  double c_energy = 0.0;
  double c_aux = 0.0;
  double reward = 0.0;
  double c_posture = 0.0;    ///< component of c_stability
  double c_traction = 0.0;   ///< component of c_stability
};

/// How an episode ended.
enum class EpisodeOutcome { kGoal, kFall, kTimeout, kFailed };
const char* ToString(EpisodeOutcome o);

/// J: the physical outcome of one episode (paper III-C, Table I).
struct EpisodeResult {
  EpisodeOutcome outcome = EpisodeOutcome::kTimeout;
  bool success = false;
  double completion_time_s = 0.0;
  double roll_rms_rad = 0.0;
  double pitch_rms_rad = 0.0;
  double energy_J = 0.0;
  /// RMS over every physics step of the trunk's tilt from level (the angle
  /// between its z axis and world z): roll and pitch in one number.
  double attitude_rms_rad = 0.0;
  /// Total slip distance of established stance contacts: Σ over physics
  /// steps and feet of |v_slip| Δt.
  double slip_m = 0.0;
  int n_decisions = 0;
  int n_solves = 0;
  int n_solve_failures = 0;
  double solve_time_median_ms = 0.0;
  std::string failure_reason;  ///< set when outcome == kFailed
};

}  // namespace tracer

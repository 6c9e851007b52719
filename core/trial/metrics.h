#pragma once
// The paper's per-decision costs (IV-B) and episode outcome J, computed from
// the simulator's metering. docs/metrics.md gives every formula and the
// constants the paper leaves open; those are parameters of the spec's
// "metrics" object, stored with each experiment.

#include <array>
#include <vector>

#include "core/common/param.h"
#include "core/layers/messages.h"

namespace tracer {

/// Constants of the cost definitions. Defaults are the project's fixed
/// choices (docs/metrics.md); change them only on purpose.
struct MetricConstants {
  // Motion (paper): C_M = ½[1 − clip(v_prog / v_max, −1, 1)].
  double v_max_mps = 0.40;
  // Stability (paper values for v_db, v_unsafe; ours for the angles).
  double phi_unsafe_rad = 0.35;    ///< roll at which C_posture reaches 1 (20°)
  double theta_unsafe_rad = 0.35;  ///< pitch at which C_posture reaches 1 (20°)
  double v_db_mps = 0.002;         ///< slip dead band
  double v_unsafe_mps = 0.150;     ///< slip at which c_tr reaches 1
  // Energy: C_E = ΔE_abs / (P_ref Δt_HL^nom s_E).
  double p_ref_W = 100.0;
  double s_E = 1.0;
  // C_aux: β-independent task feasibility and hard safety.
  double fall_penalty = 10.0;      ///< added on the decision in which the robot falls
  double timeout_penalty = 2.0;    ///< added on the last decision of a timed-out episode
  double goal_bonus = 2.0;         ///< subtracted on the decision that reaches the goal
  double clip_penalty = 0.5;       ///< × fraction of physics steps with a torque-limited joint
  // Fall detection (hard safety).
  double fall_height_fraction = 0.5;  ///< trunk height below this × nominal standing height
  double fall_tilt_rad = 1.0;         ///< |roll| or |pitch| beyond this

  void VisitParams(ParamVisitor& v);
};

/// c_tr(v_slip) = [max(0, v_slip − v_db) / (v_unsafe − v_db)]² (paper).
double TractionCost(double v_slip_mps, const MetricConstants& k);

/// C_M for a progress speed (paper).
double MotionCost(double v_prog_mps, const MetricConstants& k);

/// C_posture for roll and pitch (paper).
double PostureCost(double roll_rad, double pitch_rad, const MetricConstants& k);

/// Accumulates one decision interval's physics steps.
class DecisionMeter {
 public:
  explicit DecisionMeter(const MetricConstants& k) : k_(k) {}

  /// One physics step: absolute work, per-foot slip at established contacts,
  /// whether any joint was torque-limited.
  void AddStep(double abs_work_J, const std::array<double, 4>& slip_mps, const std::array<bool, 4>& established,
               bool torque_clipped);

  /// Costs of the interval. `d_prev_m`, `d_now_m`: goal distance at the start
  /// and end; `elapsed_s`: interval length; `dt_nominal_s`: Δt_HL^nom;
  /// roll/pitch at the end of the interval; `aux_event`: extra β-independent
  /// terms (fall, timeout, goal); `beta`: for the reward.
  DecisionCosts Finish(double d_prev_m, double d_now_m, double elapsed_s, double dt_nominal_s, double roll_rad,
                       double pitch_rad, double aux_event, const Conditioning& beta) const;

  double abs_work_J() const { return abs_work_J_; }

 private:
  const MetricConstants& k_;
  double abs_work_J_ = 0.0;
  double traction_sum_ = 0.0;  ///< Σ c_tr over (step, foot) established-contact samples
  int traction_samples_ = 0;
  int steps_ = 0;
  int clipped_steps_ = 0;
};

/// One physics step as the response r_t sees it (docs/interaction.md).
struct ResponseSample {
  double v_forward_mps = 0.0;   ///< base velocity along the trunk's heading (world x-y)
  double yaw_rate_radps = 0.0;  ///< world z angular velocity of the trunk
  double height_m = 0.0;        ///< trunk origin above the terrain under it
  double abs_work_J = 0.0;      ///< Σ_j |τ_j q̇_j| Δt of the step
  std::array<bool, 4> stance{};         ///< established contacts
  std::array<double, 4> slip_mps{};     ///< slip speed per foot (0 when not in stance)
  std::array<double, 4> sinkage_m{};    ///< foot depth below the terrain surface, ≥ 0
};

/// Accumulates r_t over one decision interval: means over its steps; slip
/// and sinkage over the (step, stance foot) samples (0 without any);
/// power = Σ |work| / elapsed time.
class ResponseMeter {
 public:
  void AddStep(const ResponseSample& s);
  Response Finish(double elapsed_s) const;

 private:
  double v_sum_ = 0.0, yaw_sum_ = 0.0, height_sum_ = 0.0, work_J_ = 0.0;
  double slip_sum_ = 0.0, sinkage_sum_ = 0.0;
  int steps_ = 0, stance_samples_ = 0;
};

/// Root mean square of a series (0 for an empty series).
double Rms(const std::vector<double>& x);

}  // namespace tracer

#include "core/trial/metrics.h"

#include <algorithm>
#include <cmath>

namespace tracer {

void MetricConstants::VisitParams(ParamVisitor& v) {
  v.Visit({"v_max_mps", "m/s", "progress speed at which C_M reaches 0 (paper: 0.40)", 0.01, 10.0}, v_max_mps);
  v.Visit({"phi_unsafe_rad", "rad", "roll at which C_posture reaches 1", 0.01, 1.6}, phi_unsafe_rad);
  v.Visit({"theta_unsafe_rad", "rad", "pitch at which C_posture reaches 1", 0.01, 1.6}, theta_unsafe_rad);
  v.Visit({"v_db_mps", "m/s", "slip dead band (paper: 0.002)", 0.0, 1.0}, v_db_mps);
  v.Visit({"v_unsafe_mps", "m/s", "slip at which c_tr reaches 1 (paper: 0.150)", 0.001, 10.0}, v_unsafe_mps);
  v.Visit({"p_ref_W", "W", "reference power of the energy normalisation", 0.1, 1e5}, p_ref_W);
  v.Visit({"s_E", "1", "energy scale of the energy normalisation", 1e-3, 1e3}, s_E);
  v.Visit({"fall_penalty", "1", "C_aux added on the decision with a fall", 0.0, 1e3}, fall_penalty);
  v.Visit({"timeout_penalty", "1", "C_aux added on the last decision of a timed-out episode", 0.0, 1e3},
          timeout_penalty);
  v.Visit({"goal_bonus", "1", "subtracted from C_aux on the decision that reaches the goal", 0.0, 1e3}, goal_bonus);
  v.Visit({"clip_penalty", "1", "C_aux per unit fraction of torque-limited physics steps", 0.0, 1e3}, clip_penalty);
  v.Visit({"fall_height_fraction", "1", "fall when trunk height < this x nominal standing height", 0.05, 0.95},
          fall_height_fraction);
  v.Visit({"fall_tilt_rad", "rad", "fall when |roll| or |pitch| exceeds this", 0.1, 3.2}, fall_tilt_rad);
}

double TractionCost(double v_slip_mps, const MetricConstants& k) {
  const double x = std::max(0.0, v_slip_mps - k.v_db_mps) / (k.v_unsafe_mps - k.v_db_mps);
  return x * x;
}

double MotionCost(double v_prog_mps, const MetricConstants& k) {
  return 0.5 * (1.0 - std::clamp(v_prog_mps / k.v_max_mps, -1.0, 1.0));
}

double PostureCost(double roll_rad, double pitch_rad, const MetricConstants& k) {
  const double r = std::abs(roll_rad) / k.phi_unsafe_rad;
  const double p = std::abs(pitch_rad) / k.theta_unsafe_rad;
  return std::max(r * r, p * p);
}

void DecisionMeter::AddStep(double abs_work_J, const std::array<double, 4>& slip_mps,
                            const std::array<bool, 4>& established, bool torque_clipped) {
  abs_work_J_ += abs_work_J;
  for (int f = 0; f < 4; ++f) {
    if (!established[f]) continue;
    traction_sum_ += TractionCost(slip_mps[f], k_);
    ++traction_samples_;
  }
  ++steps_;
  if (torque_clipped) ++clipped_steps_;
}

DecisionCosts DecisionMeter::Finish(double d_prev_m, double d_now_m, double elapsed_s, double dt_nominal_s,
                                    double roll_rad, double pitch_rad, double aux_event,
                                    const Conditioning& beta) const {
  DecisionCosts c;
  const double v_prog = elapsed_s > 0.0 ? (d_prev_m - d_now_m) / elapsed_s : 0.0;
  c.c_motion = MotionCost(v_prog, k_);
  c.c_posture = PostureCost(roll_rad, pitch_rad, k_);
  // Contact-time average over established stance contacts; no contact -> 0.
  c.c_traction = traction_samples_ > 0 ? traction_sum_ / traction_samples_ : 0.0;
  c.c_stability = std::max(c.c_posture, c.c_traction);
  c.c_energy = abs_work_J_ / (k_.p_ref_W * dt_nominal_s * k_.s_E);
  const double clip_fraction = steps_ > 0 ? static_cast<double>(clipped_steps_) / steps_ : 0.0;
  c.c_aux = aux_event + k_.clip_penalty * clip_fraction;
  c.reward = -(beta.motion() * c.c_motion + beta.stability() * c.c_stability + beta.energy() * c.c_energy) - c.c_aux;
  return c;
}

void ResponseMeter::AddStep(const ResponseSample& s) {
  v_sum_ += s.v_forward_mps;
  yaw_sum_ += s.yaw_rate_radps;
  height_sum_ += s.height_m;
  work_J_ += s.abs_work_J;
  ++steps_;
  for (int f = 0; f < 4; ++f) {
    if (!s.stance[f]) continue;
    slip_sum_ += s.slip_mps[f];
    sinkage_sum_ += s.sinkage_m[f];
    ++stance_samples_;
  }
}

Response ResponseMeter::Finish(double elapsed_s) const {
  Response r;
  if (steps_ == 0) return r;
  const double n = steps_;
  const double stance = std::max(1, stance_samples_);
  r.values = {v_sum_ / n,        yaw_sum_ / n,
              height_sum_ / n,   slip_sum_ / stance,
              elapsed_s > 0.0 ? work_J_ / elapsed_s : 0.0,
              sinkage_sum_ / stance};
  return r;
}

double Rms(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

}  // namespace tracer

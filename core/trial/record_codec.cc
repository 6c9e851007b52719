#include "core/trial/record_codec.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/common/check.h"

namespace tracer {

using nlohmann::json;

namespace {

// JSON has no NaN/inf; the store writes them as NULL, so null round-trips.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double Get(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }
json Opt(const std::optional<double>& v) { return v ? Num(*v) : json(nullptr); }
json SignalsJson(const std::vector<DecisionSignal>& signals) {
  json out = json::array();
  for (const DecisionSignal& s : signals) out.push_back({s.layer, s.name, s.value});
  return out;
}

std::optional<double> GetOpt(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}
template <class Values>
json NumArray(const Values& v) {
  json out = json::array();
  for (double x : v) out.push_back(Num(x));
  return out;
}
template <std::size_t N>
std::array<double, N> GetArray(const json& j) {
  TRACER_CHECK_MSG(j.is_array() && j.size() == N, "worker sent a malformed response array");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = Get(j[i]);
  return out;
}

EpisodeOutcome OutcomeFrom(const std::string& s) {
  for (EpisodeOutcome o : {EpisodeOutcome::kGoal, EpisodeOutcome::kFall, EpisodeOutcome::kTimeout,
                           EpisodeOutcome::kFailed})
    if (s == ToString(o)) return o;
  TRACER_CHECK_MSG(false, "unknown outcome '" << s << "'");
  return EpisodeOutcome::kFailed;
}

}  // namespace

std::string EncodeEpisode(const EpisodeRecord& r) {
  const EpisodeResult& J = r.result;
  json j;
  j["seed"] = r.seed;
  j["repeat"] = r.repeat_index;
  j["status"] = ToString(r.status);
  j["wall_time_s"] = Num(r.wall_time_s);
  j["J"] = {{"outcome", ToString(J.outcome)},        {"success", J.success},
            {"completion_time_s", Num(J.completion_time_s)}, {"roll_rms_rad", Num(J.roll_rms_rad)},
            {"pitch_rms_rad", Num(J.pitch_rms_rad)}, {"energy_J", Num(J.energy_J)},
            {"attitude_rms_rad", Num(J.attitude_rms_rad)}, {"slip_m", Num(J.slip_m)},
            {"n_decisions", J.n_decisions},          {"n_solves", J.n_solves},
            {"n_solve_failures", J.n_solve_failures}, {"solve_time_median_ms", Num(J.solve_time_median_ms)},
            {"failure_reason", J.failure_reason}};
  json& d = j["decisions"] = json::array();
  for (const DecisionRecord& x : r.decisions) {
    const DecisionCosts& c = x.costs;
    d.push_back({x.step, Num(x.t_s), Num(x.beta[0]), Num(x.beta[1]), Num(x.beta[2]), Num(x.theta.v_x_mps),
                 Num(x.theta.omega_z_radps), Num(x.theta.body_height_m), Opt(x.theta.swing_height_m),
                 Opt(x.theta.gait_period_s), Opt(x.theta.duty_factor), Num(c.c_motion), Num(c.c_stability),
                 Num(c.c_energy), Num(c.c_aux), Num(c.c_posture), Num(c.c_traction), Num(c.reward),
                 Num(x.base_x_m), Num(x.base_y_m), Num(x.base_yaw_rad), Num(x.roll_rad), Num(x.pitch_rad),
                 Num(x.goal_distance_m), NumArray(x.response.values),
                 x.prediction ? json::array({NumArray(x.prediction->r_hat), NumArray(x.prediction->sigma)}) : json(),
                 Opt(x.response_error), NumArray(x.z), ObservationToJson(x.observation), SignalsJson(x.signals)});
  }
  json& s = j["solves"] = json::array();
  for (const SolveRecord& v : r.solves)
    s.push_back({Num(v.t_s), v.status, v.converged, v.used_fallback, v.iterations, Num(v.solve_time_ms), Num(v.cost),
                 Num(v.constraint_violation)});
  json& m = j["metrics"] = json::array();
  for (const MetricRecord& x : r.metrics) m.push_back({x.name, Num(x.value), x.unit});
  return j.dump();
}

EpisodeRecord DecodeEpisode(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  TRACER_CHECK_MSG(!j.is_discarded(), "worker sent a malformed episode record");
  EpisodeRecord r;
  r.seed = j.at("seed").get<std::int64_t>();
  r.repeat_index = j.at("repeat").get<int>();
  r.status = ParseEpisodeStatus(j.at("status").get<std::string>());
  r.wall_time_s = Get(j.at("wall_time_s"));
  const json& J = j.at("J");
  r.result.outcome = OutcomeFrom(J.at("outcome").get<std::string>());
  r.result.success = J.at("success").get<bool>();
  r.result.completion_time_s = Get(J.at("completion_time_s"));
  r.result.roll_rms_rad = Get(J.at("roll_rms_rad"));
  r.result.pitch_rms_rad = Get(J.at("pitch_rms_rad"));
  r.result.energy_J = Get(J.at("energy_J"));
  r.result.attitude_rms_rad = Get(J.at("attitude_rms_rad"));
  r.result.slip_m = Get(J.at("slip_m"));
  r.result.n_decisions = J.at("n_decisions").get<int>();
  r.result.n_solves = J.at("n_solves").get<int>();
  r.result.n_solve_failures = J.at("n_solve_failures").get<int>();
  r.result.solve_time_median_ms = Get(J.at("solve_time_median_ms"));
  r.result.failure_reason = J.at("failure_reason").get<std::string>();
  for (const json& x : j.at("decisions")) {
    DecisionRecord d;
    d.step = x[0].get<int>();
    d.t_s = Get(x[1]);
    d.beta = {Get(x[2]), Get(x[3]), Get(x[4])};
    d.theta.v_x_mps = Get(x[5]);
    d.theta.omega_z_radps = Get(x[6]);
    d.theta.body_height_m = Get(x[7]);
    d.theta.swing_height_m = GetOpt(x[8]);
    d.theta.gait_period_s = GetOpt(x[9]);
    d.theta.duty_factor = GetOpt(x[10]);
    d.costs = {Get(x[11]), Get(x[12]), Get(x[13]), Get(x[14]), Get(x[17]), Get(x[15]), Get(x[16])};
    d.base_x_m = Get(x[18]);
    d.base_y_m = Get(x[19]);
    d.base_yaw_rad = Get(x[20]);
    d.roll_rad = Get(x[21]);
    d.pitch_rad = Get(x[22]);
    d.goal_distance_m = Get(x[23]);
    d.response.values = GetArray<Response::kSize>(x[24]);
    if (!x[25].is_null()) d.prediction = ResponsePrediction{GetArray<Response::kSize>(x[25][0]), GetArray<Response::kSize>(x[25][1])};
    d.response_error = GetOpt(x[26]);
    for (const json& v : x[27]) d.z.push_back(Get(v));
    d.observation = ObservationFromJson(x[28].get<std::string>(), "worker record");
    for (const json& s : x[29]) d.signals.push_back({s[0].get<std::string>(), s[1].get<std::string>(), Get(s[2])});
    r.decisions.push_back(d);
  }
  for (const json& x : j.at("solves"))
    r.solves.push_back(SolveRecord{Get(x[0]), x[1].get<int>(), x[2].get<bool>(), x[3].get<bool>(), x[4].get<int>(),
                                   Get(x[5]), Get(x[6]), Get(x[7])});
  for (const json& x : j.at("metrics")) r.metrics.push_back({x[0].get<std::string>(), Get(x[1]), x[2].get<std::string>()});
  return r;
}

}  // namespace tracer

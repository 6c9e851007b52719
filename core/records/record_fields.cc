#include "core/records/record_fields.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/common/check.h"
#include "core/layers/theta.h"

namespace tracer {

namespace {

using DecisionField = RecordField<DecisionRecord>;
using EpisodeField = RecordField<EpisodeRecord>;

// A real member of the record (NOT NULL unless `nullable`).
template <class Record>
RecordField<Record> Real(std::string name, std::string unit, std::string meaning, double Record::*member,
                         bool nullable = false) {
  return {std::move(name), FieldType::kReal, std::move(unit), nullable, std::move(meaning),
          [member](const Record& r) { return RealValue(r.*member); },
          [member](Record& r, const FieldValue& v) { r.*member = AsReal(v); }};
}

EpisodeField ResultReal(std::string name, std::string unit, std::string meaning, double EpisodeResult::*member) {
  return {std::move(name), FieldType::kReal, std::move(unit), true, std::move(meaning),
          [member](const EpisodeRecord& r) { return RealValue(r.result.*member); },
          [member](EpisodeRecord& r, const FieldValue& v) { r.result.*member = AsReal(v); }};
}

EpisodeField ResultCount(std::string name, std::string meaning, int EpisodeResult::*member) {
  return {std::move(name), FieldType::kInteger, "1", false, std::move(meaning),
          [member](const EpisodeRecord& r) { return FieldValue(std::int64_t{r.result.*member}); },
          [member](EpisodeRecord& r, const FieldValue& v) { r.result.*member = static_cast<int>(AsInteger(v)); }};
}

DecisionField Cost(std::string name, std::string meaning, double DecisionCosts::*member) {
  return {std::move(name), FieldType::kReal, "1", false, std::move(meaning),
          [member](const DecisionRecord& d) { return RealValue(d.costs.*member); },
          [member](DecisionRecord& d, const FieldValue& v) { d.costs.*member = AsReal(v); }};
}

DecisionField Beta(std::string name, std::string meaning, std::size_t i) {
  return {std::move(name), FieldType::kReal, "1", false, std::move(meaning),
          [i](const DecisionRecord& d) { return RealValue(d.beta[i]); },
          [i](DecisionRecord& d, const FieldValue& v) { d.beta[i] = AsReal(v); }};
}

EpisodeOutcome OutcomeFrom(const std::string& s) {
  for (EpisodeOutcome o :
       {EpisodeOutcome::kGoal, EpisodeOutcome::kFall, EpisodeOutcome::kTimeout, EpisodeOutcome::kFailed})
    if (s == ToString(o)) return o;
  TRACER_CHECK_MSG(false, "unknown outcome '" << s << "'");
  return EpisodeOutcome::kFailed;
}

std::vector<DecisionField> MakeDecisionFields() {
  std::vector<DecisionField> f;
  f.push_back({"step", FieldType::kInteger, "1", false, "decision index in the episode, from 0",
               [](const DecisionRecord& d) { return FieldValue(std::int64_t{d.step}); },
               [](DecisionRecord& d, const FieldValue& v) { d.step = static_cast<int>(AsInteger(v)); }});
  f.push_back(Real<DecisionRecord>("t_s", "s", "episode time at the decision", &DecisionRecord::t_s));
  f.push_back(Beta("beta_m", "β_M the Objective chose", 0));
  f.push_back(Beta("beta_s", "β_S", 1));
  f.push_back(Beta("beta_e", "β_E", 2));
  for (const ThetaComponent& c : kThetaComponents)
    f.push_back({std::string(c.name), FieldType::kReal, std::string(c.unit), c.optional,
                 "Θ: " + std::string(c.meaning) + (c.optional ? " (NULL: the Execution's nominal)" : ""),
                 [&c](const DecisionRecord& d) { return OptionalRealValue(c.get(d.theta)); },
                 [&c](DecisionRecord& d, const FieldValue& v) { c.set(d.theta, AsOptionalReal(v)); }});
  f.push_back(Cost("c_m", "C_M,t, Motion cost", &DecisionCosts::c_motion));
  f.push_back(Cost("c_s", "C_S,t = max(C_posture, C_traction), Stability cost", &DecisionCosts::c_stability));
  f.push_back(Cost("c_e", "C_E,t, Energy cost", &DecisionCosts::c_energy));
  f.push_back(Cost("c_aux", "C_aux,t, independent of β", &DecisionCosts::c_aux));
  f.push_back(Cost("c_posture", "C_posture,t", &DecisionCosts::c_posture));
  f.push_back(Cost("c_traction", "C_traction,t", &DecisionCosts::c_traction));
  f.push_back(Cost("reward", "r_t = −β·C − C_aux", &DecisionCosts::reward));
  f.push_back(Real<DecisionRecord>("base_x_m", "m", "base x at the end of the interval, world", &DecisionRecord::base_x_m));
  f.push_back(Real<DecisionRecord>("base_y_m", "m", "base y at the end of the interval, world", &DecisionRecord::base_y_m));
  f.push_back(Real<DecisionRecord>("base_yaw_rad", "rad", "base yaw at the end of the interval", &DecisionRecord::base_yaw_rad));
  f.push_back(Real<DecisionRecord>("roll_rad", "rad", "roll at the end of the interval", &DecisionRecord::roll_rad));
  f.push_back(Real<DecisionRecord>("pitch_rad", "rad", "pitch at the end of the interval", &DecisionRecord::pitch_rad));
  f.push_back(Real<DecisionRecord>("goal_distance_m", "m", "distance to the goal at the end of the interval",
                                   &DecisionRecord::goal_distance_m));
  return f;
}

std::vector<DecisionField> MakeDecisionResponseFields() {
  std::vector<DecisionField> f;
  static const std::array<const char*, Response::kSize> kUnits = {"m/s", "rad/s", "m", "m/s", "W", "m"};
  for (std::size_t i = 0; i < Response::kSize; ++i)
    f.push_back({std::string("r_") + Response::kNames[i], FieldType::kReal, kUnits[i], false,
                 std::string("realised response r_t: ") + Response::kNames[i],
                 [i](const DecisionRecord& d) { return RealValue(d.response.values[i]); },
                 [i](DecisionRecord& d, const FieldValue& v) { d.response.values[i] = AsReal(v); }});
  for (std::size_t i = 0; i < Response::kSize; ++i)
    f.push_back({std::string("rhat_") + Response::kNames[i], FieldType::kReal, kUnits[i], true,
                 std::string("predicted response r̂_t (NULL: the layer does not predict): ") + Response::kNames[i],
                 [i](const DecisionRecord& d) {
                   return d.prediction ? RealValue(d.prediction->r_hat[i]) : FieldValue(std::monostate{});
                 },
                 // The prediction's σ travels in the codec's own field below.
                 [i](DecisionRecord& d, const FieldValue& v) {
                   if (std::holds_alternative<std::monostate>(v)) return;
                   if (!d.prediction) d.prediction = ResponsePrediction{};
                   d.prediction->r_hat[i] = AsReal(v);
                 }});
  f.push_back({"response_error", FieldType::kReal, "1", true, "RMS of (r̂ − r)/σ over the components",
               [](const DecisionRecord& d) { return OptionalRealValue(d.response_error); },
               [](DecisionRecord& d, const FieldValue& v) { d.response_error = AsOptionalReal(v); }});
  f.push_back({"z_json", FieldType::kText, "", false, "z_t as a JSON array",
               [](const DecisionRecord& d) {
                 nlohmann::json z = nlohmann::json::array();
                 for (double x : d.z) z.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json());
                 return FieldValue(z.dump());
               },
               [](DecisionRecord& d, const FieldValue& v) {
                 d.z.clear();
                 for (const auto& x : nlohmann::json::parse(AsText(v), nullptr, false))
                   d.z.push_back(x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN());
               }});
  f.push_back({"o_json", FieldType::kText, "", false, "o_t as the layers saw it (docs/schema.md)",
               [](const DecisionRecord& d) { return FieldValue(ObservationToJson(d.observation)); },
               [](DecisionRecord& d, const FieldValue& v) { d.observation = ObservationFromJson(AsText(v), "o_json"); }});
  return f;
}

std::vector<EpisodeField> MakeEpisodeFields() {
  auto id = [](std::string name, std::string meaning, std::int64_t EpisodeRecord::*member) {
    return EpisodeField{std::move(name), FieldType::kInteger, "", false, std::move(meaning),
                        [member](const EpisodeRecord& r) { return FieldValue(r.*member); },
                        [member](EpisodeRecord& r, const FieldValue& v) { r.*member = AsInteger(v); }};
  };
  std::vector<EpisodeField> f;
  f.push_back({"episode_id", FieldType::kInteger, "", false, "experiment_id · 10^7 + trial index + 1",
               [](const EpisodeRecord& r) { return r.episode_id > 0 ? FieldValue(r.episode_id) : FieldValue(); },
               [](EpisodeRecord& r, const FieldValue& v) { r.episode_id = AsInteger(v); }});
  f.push_back(id("experiment_id", "the experiment", &EpisodeRecord::experiment_id));
  f.push_back(id("condition_id", "the condition", &EpisodeRecord::condition_id));
  f.push_back(id("context_id", "the context", &EpisodeRecord::context_id));
  f.push_back({"repeat_index", FieldType::kInteger, "1", false, "repeat of the (condition, context) cell",
               [](const EpisodeRecord& r) { return FieldValue(std::int64_t{r.repeat_index}); },
               [](EpisodeRecord& r, const FieldValue& v) { r.repeat_index = static_cast<int>(AsInteger(v)); }});
  f.push_back(id("seed", "the episode's seed", &EpisodeRecord::seed));
  f.push_back({"status", FieldType::kText, "", false, "done | failed | timeout",
               [](const EpisodeRecord& r) { return FieldValue(std::string(ToString(r.status))); },
               [](EpisodeRecord& r, const FieldValue& v) { r.status = ParseEpisodeStatus(AsText(v)); }});
  f.push_back({"outcome", FieldType::kText, "", false, "goal | fall | timeout | failed",
               [](const EpisodeRecord& r) { return FieldValue(std::string(ToString(r.result.outcome))); },
               [](EpisodeRecord& r, const FieldValue& v) { r.result.outcome = OutcomeFrom(AsText(v)); }});
  f.push_back({"success", FieldType::kInteger, "", false, "1 when the goal was reached",
               [](const EpisodeRecord& r) { return FieldValue(std::int64_t{r.result.success ? 1 : 0}); },
               [](EpisodeRecord& r, const FieldValue& v) { r.result.success = AsInteger(v) != 0; }});
  f.push_back(ResultReal("completion_time_s", "s", "time to the goal (or to the end)", &EpisodeResult::completion_time_s));
  f.push_back(ResultReal("roll_rms_rad", "rad", "RMS roll", &EpisodeResult::roll_rms_rad));
  f.push_back(ResultReal("pitch_rms_rad", "rad", "RMS pitch", &EpisodeResult::pitch_rms_rad));
  f.push_back(ResultReal("energy_J", "J", "Σ |τ q̇| dt over the episode", &EpisodeResult::energy_J));
  f.push_back(ResultCount("n_decisions", "decisions", &EpisodeResult::n_decisions));
  f.push_back(ResultCount("n_solves", "optimiser solves", &EpisodeResult::n_solves));
  f.push_back(ResultCount("n_solve_failures", "solves that did not converge", &EpisodeResult::n_solve_failures));
  f.push_back(ResultReal("solve_time_median_ms", "ms", "median solve time", &EpisodeResult::solve_time_median_ms));
  f.push_back({"failure_reason", FieldType::kText, "", true, "why the episode failed (NULL when it did not)",
               [](const EpisodeRecord& r) {
                 return r.result.failure_reason.empty() ? FieldValue() : FieldValue(r.result.failure_reason);
               },
               [](EpisodeRecord& r, const FieldValue& v) { r.result.failure_reason = AsText(v); }});
  f.push_back({"wall_time_s", FieldType::kReal, "s", false, "wall-clock time of the episode",
               [](const EpisodeRecord& r) { return RealValue(r.wall_time_s); },
               [](EpisodeRecord& r, const FieldValue& v) { r.wall_time_s = AsReal(v); }});
  f.push_back(ResultReal("attitude_rms_rad", "rad", "RMS tilt of the trunk from level", &EpisodeResult::attitude_rms_rad));
  f.push_back(ResultReal("slip_m", "m", "slip distance of stance contacts", &EpisodeResult::slip_m));
  f.push_back({"perturbation_seed", FieldType::kInteger, "", true,
               "the seed of the repeat's perturbation: from (experiment seed, context, repeat), the same for every "
               "condition (NULL in databases written before it was stored)",
               [](const EpisodeRecord& r) { return FieldValue(r.perturbation_seed); },
               [](EpisodeRecord& r, const FieldValue& v) {
                 r.perturbation_seed = std::holds_alternative<std::int64_t>(v) ? AsInteger(v) : 0;
               }});
  return f;
}

}  // namespace

const char* SqlTypeName(FieldType t) {
  switch (t) {
    case FieldType::kInteger: return "INTEGER";
    case FieldType::kReal: return "REAL";
    case FieldType::kText: return "TEXT";
  }
  return "ANY";
}

const std::vector<RecordField<DecisionRecord>>& DecisionFields() {
  static const std::vector<DecisionField> kFields = MakeDecisionFields();
  return kFields;
}

const std::vector<RecordField<DecisionRecord>>& DecisionResponseFields() {
  static const std::vector<DecisionField> kFields = MakeDecisionResponseFields();
  return kFields;
}

const std::vector<RecordField<EpisodeRecord>>& EpisodeFields() {
  static const std::vector<EpisodeField> kFields = MakeEpisodeFields();
  return kFields;
}

FieldValue RealValue(double v) { return std::isfinite(v) ? FieldValue(v) : FieldValue(); }
FieldValue OptionalRealValue(const std::optional<double>& v) { return v ? RealValue(*v) : FieldValue(); }

double AsReal(const FieldValue& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::numeric_limits<double>::quiet_NaN();
}

std::optional<double> AsOptionalReal(const FieldValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  return AsReal(v);
}

std::int64_t AsInteger(const FieldValue& v) {
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return *i;
  return 0;
}

std::string AsText(const FieldValue& v) {
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  return {};
}

}  // namespace tracer

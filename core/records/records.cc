#include "core/records/records.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/common/check.h"
#include "core/common/error.h"

namespace tracer {

namespace {

using nlohmann::json;

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double NumberAt(const json& j, const char* key, std::size_t index, const std::string& where) {
  const json* v = j.is_object() && j.contains(key) ? &j.at(key) : nullptr;
  if (v != nullptr && index != std::string::npos) v = v->is_array() && v->size() > index ? &(*v)[index] : nullptr;
  if (v == nullptr || !(v->is_number() || v->is_null()))
    throw InputError(where + ": /" + key + (index != std::string::npos ? "/" + std::to_string(index) : "") +
                     ": expected a number");
  return v->is_null() ? std::numeric_limits<double>::quiet_NaN() : v->get<double>();
}

}  // namespace

std::string ObservationToJson(const Observation& o) {
  json scan = json::array();
  for (double h : o.height_scan_m) scan.push_back(Num(h));
  return json{{"t_s", Num(o.t_s)},
              {"goal_B_m", {Num(o.goal_B_m.x()), Num(o.goal_B_m.y())}},
              {"goal_distance_m", Num(o.goal_distance_m)},
              {"v_B_mps", {Num(o.v_B_mps.x()), Num(o.v_B_mps.y()), Num(o.v_B_mps.z())}},
              {"w_B_radps", {Num(o.w_B_radps.x()), Num(o.w_B_radps.y()), Num(o.w_B_radps.z())}},
              {"roll_rad", Num(o.roll_rad)},
              {"pitch_rad", Num(o.pitch_rad)},
              {"base_height_m", Num(o.base_height_m)},
              {"height_scan_m", scan}}
      .dump();
}

Observation ObservationFromJson(const std::string& text, const std::string& where) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(where + ": expected an observation object");
  constexpr std::size_t kNone = std::string::npos;
  Observation o;
  o.t_s = NumberAt(j, "t_s", kNone, where);
  o.goal_B_m = {NumberAt(j, "goal_B_m", 0, where), NumberAt(j, "goal_B_m", 1, where)};
  o.goal_distance_m = NumberAt(j, "goal_distance_m", kNone, where);
  for (int i = 0; i < 3; ++i) {
    o.v_B_mps[i] = NumberAt(j, "v_B_mps", i, where);
    o.w_B_radps[i] = NumberAt(j, "w_B_radps", i, where);
  }
  o.roll_rad = NumberAt(j, "roll_rad", kNone, where);
  o.pitch_rad = NumberAt(j, "pitch_rad", kNone, where);
  o.base_height_m = NumberAt(j, "base_height_m", kNone, where);
  const json& scan = j.value("height_scan_m", json::array());
  for (std::size_t i = 0; i < scan.size(); ++i) o.height_scan_m.push_back(NumberAt(j, "height_scan_m", i, where));
  return o;
}

const char* ToString(EpisodeStatus s) {
  switch (s) {
    case EpisodeStatus::kDone: return "done";
    case EpisodeStatus::kFailed: return "failed";
    case EpisodeStatus::kTimeout: return "timeout";
  }
  return "failed";
}

EpisodeStatus ParseEpisodeStatus(const std::string& text) {
  for (EpisodeStatus s : {EpisodeStatus::kDone, EpisodeStatus::kFailed, EpisodeStatus::kTimeout})
    if (text == ToString(s)) return s;
  TRACER_CHECK_MSG(false, "unknown episode status '" << text << "'");
  return EpisodeStatus::kFailed;
}

void EpisodeRecord::Fail(EpisodeStatus why_status, const std::string& reason) {
  status = why_status;
  result.outcome = EpisodeOutcome::kFailed;
  result.success = false;
  result.failure_reason = reason;
}

}  // namespace tracer

#include "analysis/common/cells.h"

#include <fmt/core.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/layers/theta.h"
#include "core/records/role.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

const std::vector<Quantity>& Quantities() {
  using S = Quantity::Side;
  static const std::vector<Quantity> kAll = {
      {"cbar_m", S::kReward, &CellMeans::cbar_m, "C̄", "M"},
      {"cbar_s", S::kReward, &CellMeans::cbar_s, "C̄", "S"},
      {"cbar_e", S::kReward, &CellMeans::cbar_e, "C̄", "E"},
      {"cbar_posture", S::kReward, &CellMeans::cbar_posture, "C̄", "posture"},
      {"cbar_traction", S::kReward, &CellMeans::cbar_traction, "C̄", "traction"},
      {"completion_time_s", S::kPhysical, &CellMeans::completion_time_s, "completion time", "", true, 2},
      {"roll_rms_rad", S::kPhysical, &CellMeans::roll_rms_rad, "roll RMS", ""},
      {"pitch_rms_rad", S::kPhysical, &CellMeans::pitch_rms_rad, "pitch RMS", ""},
      {"attitude_rms_rad", S::kPhysical, &CellMeans::attitude_rms_rad, "attitude RMS", ""},
      {"slip_m", S::kPhysical, &CellMeans::slip_m, "slip", "", false, 3},
      {"energy_J", S::kPhysical, &CellMeans::energy_J, "episode energy", "", false, 1},
  };
  return kAll;
}

namespace {
const Quantity* Lookup(std::string_view name) {
  const auto& all = Quantities();
  const auto it = std::find_if(all.begin(), all.end(), [&](const Quantity& q) { return q.name == name; });
  return it == all.end() ? nullptr : &*it;
}
}  // namespace

std::string OutcomeSummary(const CellMeans& cell) {
  std::string out;
  for (const auto& [n, what] : {std::pair{cell.n_goal, "goal"}, std::pair{cell.n_fall, "fall"},
                                std::pair{cell.n_timeout, "timeout"}, std::pair{cell.n_failed, "failed"}})
    if (n > 0) out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  return out.empty() ? "none" : out;
}

bool IsBalanced(const std::array<double, 3>& w) {
  return std::abs(w[0] - 1.0 / 3) < 1e-6 && std::abs(w[1] - 1.0 / 3) < 1e-6 && std::abs(w[2] - 1.0 / 3) < 1e-6;
}

const Quantity& FindQuantity(std::string_view name) {
  if (const Quantity* q = Lookup(name)) return *q;
  std::string known;
  for (const Quantity& q : Quantities()) known += (known.empty() ? "" : ", ") + std::string(q.name);
  throw InputError("unknown quantity '" + std::string(name) + "' (known: " + known + ")");
}

double QuantityValue(const CellMeans& cell, std::string_view quantity) {
  return cell.*(FindQuantity(quantity).member);
}

std::string QuantityLabel(const std::string& quantity, const std::string& subscript_open,
                          const std::string& subscript_close) {
  const Quantity* q = Lookup(quantity);
  if (!q) return quantity;
  std::string label(q->label);
  if (!q->subscript.empty()) label += subscript_open + std::string(q->subscript) + subscript_close;
  return label;
}

CellMap LoadCellMeans(ResultStore& store, std::int64_t experiment_id) {
  const QueryRows rows = RunQuery(store, sql::k_context_condition_means_sql, {{":experiment_id", experiment_id}});
  CellMap cells;
  for (const QueryRows::Row r : rows) {
    CellMeans c;
    c.n_episodes = static_cast<int>(r.Int("n_episodes"));
    c.n_goal = static_cast<int>(r.Int("n_goal"));
    c.n_fall = static_cast<int>(r.Int("n_fall"));
    c.n_timeout = static_cast<int>(r.Int("n_timeout"));
    c.n_failed = static_cast<int>(r.Int("n_failed"));
    for (const Quantity& q : Quantities()) c.*(q.member) = r.Double(q.name);
    c.mean_action = {r.Double("mean_v_x_mps"), r.Double("mean_omega_z_radps"), r.Double("mean_body_height_m")};
    cells[r.Text("context")][r.Text("condition")] = c;
  }
  return cells;
}

const CellMeans* FindStoredCell(const CellMap& cells, const std::string& context, const std::string& condition) {
  const auto it = cells.find(context);
  if (it == cells.end()) return nullptr;
  const auto jt = it->second.find(condition);
  return jt == it->second.end() ? nullptr : &jt->second;
}

const CellMeans* FindCell(const CellMap& cells, const std::string& context, const std::string& condition) {
  const CellMeans* c = FindStoredCell(cells, context, condition);
  return c && c->n_episodes > 0 ? c : nullptr;
}

const std::string* Study::ConditionWith(Role role) const {
  for (const std::string& c : conditions)
    if (RoleOf(c) == role) return &c;
  return nullptr;
}

const std::string& Study::RequireRole(Role role, const std::string& needed_for) const {
  if (const std::string* c = ConditionWith(role)) return *c;
  throw InputError(fmt::format("experiment '{}' has no condition with role '{}' (set \"role\" in the spec's "
                               "conditions): {}",
                               experiment.name, RoleName(role), needed_for));
}

std::array<double, 2> Study::BoundsOf(const std::string& condition, const std::string& component) const {
  if (const auto b = theta_bounds.find(condition); b != theta_bounds.end())
    if (const auto c = b->second.find(component); c != b->second.end() && c->second[1] > c->second[0]) return c->second;
  const ThetaComponent* t = FindThetaComponent(component);
  TRACER_CHECK_MSG(t != nullptr, "not a component of Θ: " << component);
  return {t->min, t->max};
}

Role Study::RoleOf(const std::string& condition) const {
  const auto it = role_of.find(condition);
  return it == role_of.end() ? Role::kNone : it->second;
}

Study LoadStudy(ResultStore& store, const ExperimentSummary& experiment) {
  if (experiment.episodes_done == 0)
    throw InputError(fmt::format("experiment '{}' (id {}) has no finished episode ({} stored, none with status "
                                 "'done'): there is nothing to report",
                                 experiment.name, experiment.id, experiment.episodes));
  Study s;
  s.experiment = experiment;
  const SqlValue id = experiment.id;
  s.cells = LoadCellMeans(store, experiment.id);
  for (const QueryRows::Row r : RunQuery(store, sql::k_contexts_sql, {{":experiment_id", id}})) {
    s.contexts.push_back(r.Text("name"));
    s.context_json[s.contexts.back()] = r.Text("spec_json");
  }
  for (const QueryRows::Row r : RunQuery(store, sql::k_conditions_sql, {{":experiment_id", id}})) {
    const std::string name = r.Text("name");
    s.conditions.push_back(name);
    s.role_of[name] = ParseRole(r.OptText("role").value_or("")).value_or(Role::kNone);
    s.eta[name] = {r.Double("eta_m"), r.Double("eta_s"), r.Double("eta_e")};
    const nlohmann::json bounds = nlohmann::json::parse(r.OptText("theta_bounds_json").value_or("null"), nullptr, false);
    if (bounds.is_object())
      for (const auto& [component, b] : bounds.items())
        if (b.is_array() && b.size() == 2 && b[0].is_number() && b[1].is_number())
          s.theta_bounds[name][component] = {b[0].get<double>(), b[1].get<double>()};
  }
  for (const QueryRows::Row r : RunQuery(store, sql::k_episode_goals_sql, {{":experiment_id", id}}))
    s.reached[r.Text("condition")][{r.Text("context"), static_cast<int>(r.Int("repeat_index"))}] = r.Int("reached") != 0;
  const QueryRows timing = RunQuery(store, sql::k_params_sql, {{":experiment_id", id}, {":scope", std::string("timing")}});
  for (const QueryRows::Row r : timing)
    if (r.Text("name") == "dt_decision_s") {
      s.dt_decision_s = std::stod(r.Text("value_json"));
      break;
    }
  return s;
}

}  // namespace tracer::analysis

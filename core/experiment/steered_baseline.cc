#include "core/experiment/steered_baseline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/layers/theta.h"
#include "core/store/result_store.h"

namespace tracer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double Real(const SqlValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::nan("");
}

std::string Text(const SqlValue& v) {
  const auto* s = std::get_if<std::string>(&v);
  return s ? *s : std::string();
}

// The constant components of a steered condition: its stored Θ bounds,
// where lower == upper (ω_z, the heading term, has a range).
json ConstantCommand(const std::string& bounds_json, const std::string& db, const std::string& condition) {
  // Stored as {"v_x_mps": [lower, upper], ...}.
  const json bounds = json::parse(bounds_json, nullptr, false);
  json command = json::object();
  if (bounds.is_object())
    for (const auto& [name, b] : bounds.items())
      if (name != "omega_z_radps" && b.is_array() && b.size() == 2 && b[0].is_number() && b[0] == b[1])
        command[name] = b[0].get<double>();
  for (const ThetaComponent& c : kThetaComponents)
    if (c.name != "omega_z_radps" && !c.optional && !command.contains(std::string(c.name)))
      throw InputError(db + ": condition '" + condition + "': its stored Θ bounds give no constant " +
                       std::string(c.name) + " (is its Strategy `steered`?)");
  return command;
}

}  // namespace

SteeredChoice RankSteeredConditions(const fs::path& db, const std::string& experiment) {
  if (const std::string p = InputFileProblem(db); !p.empty()) throw InputError(db.string() + ": " + p);
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  const QueryResult experiments = store->Query("SELECT experiment_id, name FROM experiment ORDER BY experiment_id");
  std::int64_t experiment_id = -1;
  SteeredChoice choice;
  for (const auto& row : experiments.rows)
    if (experiment.empty() ? experiments.rows.size() == 1 : Text(row[1]) == experiment) {
      experiment_id = std::get<std::int64_t>(row[0]);
      choice.experiment = Text(row[1]);
    }
  if (experiment_id < 0)
    throw InputError(db.string() + ": " +
                     (experiment.empty() ? "expected one experiment (name it), found " +
                                               std::to_string(experiments.rows.size())
                                         : "no experiment named '" + experiment + "'"));
  // Per condition and context: goals, episodes and the mean over episodes of
  // β_bal · C̄ (C̄ = the episode's mean per-decision cost).
  const QueryResult rows = store->Query(
      "WITH ep AS (SELECT e.episode_id, e.condition_id, e.context_id, e.outcome = 'goal' AS goal,"
      "                   (SELECT avg(d.c_m + d.c_s + d.c_e) / 3.0 FROM decision d"
      "                     WHERE d.episode_id = e.episode_id) AS cost"
      "              FROM episode e WHERE e.experiment_id = :x)"
      " SELECT k.name, k.theta_bounds_json, ep.context_id, sum(ep.goal), count(*), avg(ep.cost)"
      "   FROM ep JOIN condition k ON k.condition_id = ep.condition_id"
      "  WHERE k.strategy_plugin = 'steered'"
      "  GROUP BY k.condition_id, ep.context_id ORDER BY k.name, ep.context_id",
      {{":x", experiment_id}});
  std::map<std::string, SteeredCandidate> by_name;
  std::map<std::string, std::pair<double, int>> cost_sum;
  for (const auto& r : rows.rows) {
    const std::string name = Text(r[0]);
    SteeredCandidate& c = by_name[name];
    if (c.condition.empty()) {
      c.condition = name;
      c.command = ConstantCommand(Text(r[1]), db.string(), name);
    }
    c.goals += std::get<std::int64_t>(r[3]);
    c.episodes += std::get<std::int64_t>(r[4]);
    if (const double cost = Real(r[5]); std::isfinite(cost)) {
      cost_sum[name].first += cost;
      cost_sum[name].second += 1;
    }
  }
  if (by_name.empty())
    throw InputError(db.string() + ": experiment '" + choice.experiment + "' has no episode of a `steered` condition");
  for (auto& [name, c] : by_name) {
    const auto& [sum, n] = cost_sum[name];
    c.mean_balanced_cost = n > 0 ? sum / n : std::numeric_limits<double>::infinity();
    choice.ranked.push_back(c);
  }
  std::sort(choice.ranked.begin(), choice.ranked.end(), [](const SteeredCandidate& a, const SteeredCandidate& b) {
    const double ra = static_cast<double>(a.goals) / a.episodes, rb = static_cast<double>(b.goals) / b.episodes;
    return std::tie(rb, a.mean_balanced_cost, a.condition) < std::tie(ra, b.mean_balanced_cost, b.condition);
  });
  return choice;
}

void WriteSteeredCommand(const SteeredChoice& choice, const fs::path& db, const fs::path& out) {
  auto problem = [](const fs::path& p) -> std::string {
    if (const std::string q = InputFileProblem(p); !q.empty()) return q;
    const json j = json::parse(json_io::ReadText(p, "the steered command"), nullptr, false);
    if (!j.is_object() || !j.contains("v_x_mps")) return "not a constant command file: no \"v_x_mps\"";
    return {};
  };
  CheckOutputFile(out, {"the steered command", {db}, problem});
  // The command only: the file is the nominal of a residual policy, whose
  // training run is identified by the file's content.
  WriteFileAtomically(out, choice.ranked.front().command.dump(2) + "\n", "the steered command");
}

}  // namespace tracer

#include "core/experiment/steered_baseline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/layers/theta.h"
#include "core/store/result_store.h"
#include "core/store/sql_value.h"

namespace tracer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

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
    if (experiment.empty() ? experiments.rows.size() == 1 : SqlText(row[1]) == experiment) {
      experiment_id = SqlInt(row[0]);
      choice.experiment = SqlText(row[1]);
    }
  if (experiment_id < 0)
    throw InputError(db.string() + ": " +
                     (experiment.empty() ? "expected one experiment (name it), found " +
                                               std::to_string(experiments.rows.size())
                                         : "no experiment named '" + experiment + "'"));
  // Per condition: goals, episodes, and the mean over contexts of the mean
  // over a context's episodes of β_bal · C̄ (C̄ = the episode's mean
  // per-decision cost; an episode without decisions has none and is left
  // out of the means, as avg leaves out NULL).
  const QueryResult rows = store->Query(
      "WITH ep AS (SELECT e.condition_id, e.context_id, e.outcome = 'goal' AS goal,"
      "                   (SELECT avg(d.c_m + d.c_s + d.c_e) / 3.0 FROM decision d"
      "                     WHERE d.episode_id = e.episode_id) AS cost"
      "              FROM episode e WHERE e.experiment_id = :x),"
      "      per_context AS (SELECT condition_id, sum(goal) AS goals, count(*) AS episodes, avg(cost) AS cost"
      "                        FROM ep GROUP BY condition_id, context_id)"
      " SELECT k.name, k.theta_bounds_json, sum(p.goals), sum(p.episodes), avg(p.cost)"
      "   FROM per_context p JOIN condition k ON k.condition_id = p.condition_id"
      "  WHERE k.strategy_plugin = 'steered'"
      "  GROUP BY k.condition_id ORDER BY k.name",
      {{":x", experiment_id}});
  for (const auto& r : rows.rows) {
    const std::string name = SqlText(r[0]);
    const double cost = SqlReal(r[4]);
    choice.ranked.push_back({name, SqlInt(r[2]), SqlInt(r[3]),
                             std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity(),
                             ConstantCommand(SqlText(r[1]), db.string(), name)});
  }
  if (choice.ranked.empty())
    throw InputError(db.string() + ": experiment '" + choice.experiment + "' has no episode of a `steered` condition");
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

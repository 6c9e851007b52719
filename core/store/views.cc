// The views, each defined once: the current definition, built from the
// record tables (core/records/record_fields.h) where a view lists a table's
// columns, and re-created by the store after migrating when a database holds
// another definition (core/store/schema.h).
#include <string>

#include "core/records/record_fields.h"
#include "core/store/schema.h"

namespace tracer::store {

namespace {

// The joins every per-episode view shares: experiment, condition and
// context names beside the ids.
constexpr const char* kEpisodeJoins =
    "JOIN experiment x ON x.experiment_id = e.experiment_id\n"
    "JOIN condition k ON k.condition_id = e.condition_id\n"
    "JOIN context c ON c.context_id = e.context_id";

std::string EpisodeView() {
  std::string columns;
  for (const auto& f : EpisodeFields()) {
    if (f.name == "episode_id" || f.name == "experiment_id" || f.name == "condition_id" || f.name == "context_id")
      continue;
    columns += ",\n       e." + f.name;
  }
  return "CREATE VIEW v_episode AS\n"
         "SELECT e.episode_id,\n       e.experiment_id,\n       x.name AS experiment,\n       k.name AS condition,\n"
         "       c.name AS context,\n       c.terrain_seed AS context_seed" +
         columns + "\nFROM episode e\n" + kEpisodeJoins + ";";
}

std::string DecisionView() {
  std::string columns;
  for (const auto& f : DecisionFields()) columns += ",\n       d." + f.name;
  for (const auto& f : DecisionResponseFields()) columns += ",\n       r." + f.name;
  return "CREATE VIEW v_decision AS\n"
         "SELECT d.episode_id,\n       e.experiment_id,\n       x.name AS experiment,\n       k.name AS condition,\n"
         "       c.name AS context" +
         columns + "\nFROM decision d\nJOIN episode e ON e.episode_id = d.episode_id\n" + kEpisodeJoins +
         "\nLEFT JOIN decision_response r ON r.episode_id = d.episode_id AND r.step = d.step;";
}

std::string SolverView() {
  return std::string(
             "CREATE VIEW v_solver AS\n"
             "SELECT e.episode_id,\n       e.experiment_id,\n       x.name AS experiment,\n       k.name AS condition,\n"
             "       c.name AS context,\n"
             "       count(s.seq) AS n_solves,\n"
             "       coalesce(sum(s.converged = 0), 0) AS n_not_converged,\n"
             "       coalesce(sum(s.used_fallback), 0) AS n_fallbacks,\n"
             "       avg(s.iterations) AS mean_iterations,\n"
             "       max(s.iterations) AS max_iterations,\n"
             "       avg(s.solve_time_ms) AS mean_solve_time_ms,\n"
             "       max(s.solve_time_ms) AS max_solve_time_ms,\n"
             "       avg(s.constraint_violation) AS mean_constraint_violation\n"
             "FROM episode e\n") +
         kEpisodeJoins + "\nLEFT JOIN solver_stat s ON s.episode_id = e.episode_id\nGROUP BY e.episode_id;";
}

std::string SignalView() {
  return std::string(
             "CREATE VIEW v_decision_signal AS\n"
             "SELECT s.episode_id,\n       e.experiment_id,\n       x.name AS experiment,\n       k.name AS condition,\n"
             "       c.name AS context,\n       s.step,\n       d.t_s,\n       s.layer,\n       s.name,\n       s.value\n"
             "FROM decision_signal s\n"
             "JOIN decision d ON d.episode_id = s.episode_id AND d.step = s.step\n"
             "JOIN episode e ON e.episode_id = s.episode_id\n") +
         kEpisodeJoins + ";";
}

// The experiment-level tables as they are: what a report reads about the
// experiment, its conditions, contexts, parameters, input files and
// plugins (analysis reads views only). `*` is expanded when a query runs,
// so a column added to the table shows here too.
ViewDefinition TableView(const std::string& table) {
  return {"v_" + table, "CREATE VIEW v_" + table + " AS SELECT * FROM " + table + ";"};
}

}  // namespace

const std::vector<ViewDefinition>& CurrentViews() {
  static const std::vector<ViewDefinition> kViews = {
      {"v_episode", EpisodeView()}, {"v_decision", DecisionView()}, {"v_solver", SolverView()},
      {"v_decision_signal", SignalView()}, TableView("experiment"), TableView("condition"), TableView("context"),
      TableView("param"), TableView("input_file"), TableView("plugin"), TableView("training_run"),
      TableView("training_iteration"), TableView("training_rollout")};
  return kViews;
}

const std::vector<DeclaredColumn>& DeclaredColumns() {
  static const std::vector<DeclaredColumn> kColumns = [] {
    std::vector<DeclaredColumn> out;
    for (const auto& f : EpisodeFields()) out.push_back({"episode", f.name, SqlTypeName(f.type)});
    for (const auto& f : DecisionFields()) out.push_back({"decision", f.name, SqlTypeName(f.type)});
    for (const auto& f : DecisionResponseFields()) out.push_back({"decision_response", f.name, SqlTypeName(f.type)});
    return out;
  }();
  return kColumns;
}

}  // namespace tracer::store

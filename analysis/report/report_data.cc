// LoadReportData: everything the report shows, read once from the database
// through the SQL in analysis/*/sql/.

#include <cmath>

#include <nlohmann/json.hpp>

#include "analysis/common/context_spec.h"
#include "analysis/report/report.h"
#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "core/common/error.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

namespace {

// The stored JSON is the effective context (defaults merged): the same
// visitor that parsed the spec rebuilds the same TerrainContext.
void LoadTerrains(const Study& study, ReportData& d) {
  for (const auto& [name, json] : study.context_json) {
    TerrainContext ctx;
    if (std::string note = ParseStoredContext(name, json, ctx); !note.empty()) {
      d.terrain_notes[name] = std::move(note);
      continue;
    }
    try {
      d.terrains.emplace(name, TerrainMap::FromContext(ctx));
      d.context_specs.emplace(name, ctx);
    } catch (const InputError& e) {
      d.terrain_notes[name] = e.what();
    }
  }
}

void LoadTask(ResultStore& store, ReportData& d) {
  double distance = 3.0, bearing = 0.0;
  const QueryRows rows =
      RunQuery(store, sql::k_params_sql, {{":experiment_id", d.meta.id}, {":scope", std::string("task")}});
  for (const QueryRows::Row r : rows) {
    const std::string n = r.Text("name");
    double v = 0;
    try {
      v = nlohmann::json::parse(r.Text("value_json")).get<double>();
    } catch (const nlohmann::json::exception&) {
      continue;
    }
    if (n == "goal_distance_m") distance = v;
    if (n == "goal_bearing_rad") bearing = v;
    if (n == "success_radius_m") d.task.success_radius_m = v;
  }
  d.task.p_W_goal_m = d.task.p_W_start_m + distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
}

void LoadTrajectories(ResultStore& store, ReportData& d) {
  Trajectory* cur = nullptr;
  for (const QueryRows::Row r : RunQuery(store, sql::k_trajectories_sql, {{":experiment_id", d.meta.id}})) {
    const std::int64_t id = r.Int("episode_id");
    if (!cur || cur->episode_id != id) {
      auto& list = d.trajectories[r.Text("context")];
      list.push_back({});
      cur = &list.back();
      cur->context = r.Text("context");
      cur->condition = r.Text("condition");
      cur->episode_id = id;
      cur->repeat_index = static_cast<int>(r.Int("repeat_index"));
      cur->outcome = r.Text("outcome");
    }
    cur->t_s.push_back(r.Double("t_s"));
    cur->p_W_base_m.emplace_back(r.Double("base_x_m"), r.Double("base_y_m"));
  }
}

// Table I, every objective against Balanced, and the PCA: when the
// experiment has the Table I conditions; else the reason, on the page.
void LoadTable1(const Study& study, ReportData& d) {
  try {
    d.table1 = ComputeTable1(study);
  } catch (const InputError& e) {
    d.table1 = Table1Cells(study);
    d.table1_note = e.what();
    d.pca_note = e.what();
    return;
  }
  CompareRequest every_objective{{}, d.table1.balanced, {}};
  for (const ObjectiveRow& row : d.table1.rows) every_objective.candidates.push_back(row.condition);
  d.outcomes = ComputeComparisons(study, every_objective);
  try {
    d.pca = ComputePcaAnalysis(d.table1);
  } catch (const InputError& e) {
    d.pca_note = e.what();
  }
}

}  // namespace

ReportData LoadReportData(ResultStore& store, const ExperimentSelector& selector) {
  const Study study = LoadStudy(store, SelectExperiment(store, selector));
  ReportData d;
  d.meta = study.experiment;
  d.conditions = study.conditions;
  d.palette = ConditionPalette(study);
  LoadTable1(study, d);
  d.capability = ComputeCapability(study);
  try {
    d.interaction = ComputeInteraction(store, study);
  } catch (const InputError&) {
    // No Interaction layer predicted: the page has no Interaction section.
  }
  try {
    StrategyAuthority s = ComputeStrategyAuthority(store, study);
    // The 3-D paper action is the PCA section's; this one is for more.
    if (s.components.size() > 3) d.strategy = std::move(s);
  } catch (const InputError&) {
    // No anchor condition completed an episode: nothing to analyse.
  }
  try {
    d.diagnosis = ComputeDiagnosis(store, study);
  } catch (const InputError&) {
    // No Balanced reference or nothing but Balanced: nothing to attribute.
  }
  LoadTrajectories(store, d);
  LoadTerrains(study, d);
  LoadTask(store, d);
  return d;
}

}  // namespace tracer::analysis

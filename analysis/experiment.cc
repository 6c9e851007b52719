#include "analysis/experiment.h"

#include <algorithm>

#include "analysis/rows.h"
#include "analysis/sql_sources.h"
#include "core/common/error.h"

namespace tracer::analysis {

std::vector<ExperimentSummary> ListExperiments(ResultStore& store) {
  std::vector<ExperimentSummary> out;
  for (const QueryRows::Row r : RunQuery(store, sql::k_experiments_sql)) {
    ExperimentSummary e;
    e.id = r.Int("experiment_id");
    e.name = r.Text("name");
    e.spec_file = r.Text("spec_file");
    e.spec_hash = r.Text("spec_hash");
    e.git_commit = r.Text("git_commit");
    e.tracer_version = r.Text("tracer_version");
    e.created_utc = r.Text("created_utc");
    e.seed = r.Int("seed");
    e.episodes = r.Int("episodes");
    e.episodes_done = r.Int("episodes_done");
    out.push_back(std::move(e));
  }
  return out;
}

std::string ResolveExperiment(ResultStore& store, const std::string& experiment) {
  const std::vector<ExperimentSummary> all = ListExperiments(store);
  if (experiment.empty()) {
    if (all.empty()) throw InputError("the database holds no experiment");
    return all.back().name;
  }
  if (std::none_of(all.begin(), all.end(), [&](const ExperimentSummary& e) { return e.name == experiment; }))
    throw InputError("no experiment named '" + experiment + "'");
  return experiment;
}

}  // namespace tracer::analysis

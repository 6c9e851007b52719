#pragma once
// Which experiment of a result database a report is about.

#include <cstdint>
#include <string>
#include <vector>

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// One row of analysis/sql/experiments.sql.
struct ExperimentSummary {
  std::int64_t id = 0;
  std::string name, spec_file, spec_hash, git_commit, tracer_version, created_utc;
  std::int64_t seed = 0;
  std::int64_t episodes = 0, episodes_done = 0;
};

/// Every experiment in the database, by id.
std::vector<ExperimentSummary> ListExperiments(ResultStore& store);

/// The most recent experiment's name when `experiment` is empty. Throws
/// InputError if the database has no experiment of that name.
std::string ResolveExperiment(ResultStore& store, const std::string& experiment);

}  // namespace tracer::analysis

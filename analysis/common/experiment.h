#pragma once
// Which experiment of a result database a report is about. A database may
// hold several experiments, and two of them may share a name (the same
// study with another spec, or rerun after an edit); a report is selected by
// id or spec hash, and a name only when it is unique.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// One row of analysis/common/sql/experiments.sql.
struct ExperimentSummary {
  std::int64_t id = 0;
  std::string name, spec_file, spec_hash, git_commit, tracer_version, created_utc;
  std::int64_t seed = 0;
  std::int64_t episodes = 0, episodes_done = 0;
};

/// Every experiment in the database, by id.
std::vector<ExperimentSummary> ListExperiments(ResultStore& store);

/// What `--experiment-id`, `--spec-hash` and `--experiment` ask for. Every
/// criterion given must hold; none given selects the database's only
/// experiment.
struct ExperimentSelector {
  std::optional<std::int64_t> id;
  std::string spec_hash_prefix;  ///< hex, case-insensitive; empty: any
  std::string name;              ///< empty: any

  static ExperimentSelector Id(std::int64_t id) {
    ExperimentSelector s;
    s.id = id;
    return s;
  }
  static ExperimentSelector SpecHash(std::string prefix) {
    ExperimentSelector s;
    s.spec_hash_prefix = std::move(prefix);
    return s;
  }
  static ExperimentSelector Named(std::string name) {
    ExperimentSelector s;
    s.name = std::move(name);
    return s;
  }
};

/// The one experiment `selector` matches. Throws InputError when none or
/// more than one does (two experiments sharing the name asked for, a spec
/// hash prefix that is not unique, no selector on a database of several
/// experiments), the message listing the candidates with
/// RenderExperimentList.
ExperimentSummary SelectExperiment(ResultStore& store, const ExperimentSelector& selector);

/// A header line, then one line per experiment: id, the first 12 hex digits
/// of the spec hash, created_utc, episodes stored (of which done), name. No
/// final newline.
std::string RenderExperimentList(const std::vector<ExperimentSummary>& experiments);

/// `--experiment-id 3`: the options that select `e` and nothing else.
std::string SelectorArguments(const ExperimentSummary& e);

}  // namespace tracer::analysis

#pragma once
// A stored experiment's spec, loaded again to run more episodes of it (a
// replay, counterfactual episodes of the interventional diagnosis): the
// spec file the run read, with its overrides, checked to be the same text
// and to read the same input files as the run did.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/experiment/spec.h"

namespace tracer {
class ResultStore;
class PluginRegistry;
}  // namespace tracer

namespace tracer::analysis {

/// One row of analysis/common/sql/stored_run.sql.
struct StoredRun {
  std::int64_t experiment_id = 0;
  std::string name, spec_file, spec_hash;
  std::string spec_path;  ///< absolute, when the run recorded it (schema 8)
  std::vector<std::string> overrides;
};

/// Throws InputError naming `db_label` when there is no such experiment.
StoredRun LoadStoredRun(ResultStore& store, const std::string& db_label, std::int64_t experiment_id);

/// The run's spec: `given`, else where the run found it (its absolute path,
/// so that a command run from another folder finds it), else the path as
/// the run was given it.
std::filesystem::path SpecFileOf(const StoredRun& run, const std::optional<std::filesystem::path>& given);

/// The plugin files the run loaded, where they still are with the same
/// contents, loaded into `registry`: the run's builds rather than whatever
/// the search path finds today. Missing or changed ones, and ones whose
/// name this tracer's search path offers in another file (another build or
/// install), are left to the search path.
void LoadRunPlugins(ResultStore& store, std::int64_t experiment_id, PluginRegistry& registry);

/// InputError unless `spec` is the run's: the same spec hash, and every
/// input file the run read (robot, meshes, policy and model files) with the
/// contents it had. Plugin builds may differ (a rebuild changes their hashes).
void CheckSameInputs(ResultStore& store, const std::string& db_label, const StoredRun& run, const ExperimentSpec& spec);

/// LoadRunPlugins, LoadSpec of SpecFileOf with the run's overrides, CheckSameInputs.
ExperimentSpec LoadRunSpec(ResultStore& store, const std::string& db_label, const StoredRun& run,
                           const std::optional<std::filesystem::path>& given, PluginRegistry& registry);

}  // namespace tracer::analysis

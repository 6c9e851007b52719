#include "analysis/common/stored_run.h"

#include <fmt/core.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "core/common/error.h"
#include "core/common/sha256.h"
#include "core/plugin/registry.h"

namespace tracer::analysis {

StoredRun LoadStoredRun(ResultStore& store, const std::string& db_label, std::int64_t experiment_id) {
  const QueryRows q = RunQuery(store, sql::k_stored_run_sql, {{":experiment_id", experiment_id}});
  if (q.size() == 0)
    throw InputError(fmt::format("{}: no experiment {} (tracer db info lists the experiments)", db_label, experiment_id));
  const QueryRows::Row r = q[0];
  StoredRun s;
  s.experiment_id = r.Int("experiment_id");
  s.name = r.Text("name");
  s.spec_file = r.Text("spec_file");
  s.spec_path = r.Text("spec_path");
  s.spec_hash = r.Text("spec_hash");
  for (const auto& o : nlohmann::json::parse(r.Text("overrides_json"))) s.overrides.push_back(o.get<std::string>());
  return s;
}

std::filesystem::path SpecFileOf(const StoredRun& run, const std::optional<std::filesystem::path>& given) {
  if (given) return *given;
  std::error_code ec;
  if (!run.spec_path.empty() && std::filesystem::is_regular_file(run.spec_path, ec)) return run.spec_path;
  return run.spec_file;
}

void LoadRunPlugins(ResultStore& store, std::int64_t experiment_id, PluginRegistry& registry) {
  for (const QueryRows::Row row : RunQuery(store, sql::k_run_plugins_sql, {{":experiment_id", experiment_id}})) {
    const std::filesystem::path path = row.Text("path");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec) || Sha256FileHex(path) != row.Text("sha256")) continue;
    // A file of the same name on this tracer's search path (another build or
    // install than the run's) is the one used: two files of one name are
    // refused, and the search path's is what this tracer was built with.
    if (registry.SearchPathOffersAnotherThan(path)) continue;
    try {
      registry.LoadFile(path);
    } catch (const PluginError&) {
      // e.g. a plugin of that name already loaded from elsewhere: the search path decides
    }
  }
}

void CheckSameInputs(ResultStore& store, const std::string& db_label, const StoredRun& run, const ExperimentSpec& spec) {
  if (spec.hash != run.spec_hash)
    throw InputError(fmt::format("{}: the spec {} is not the one experiment '{}' ran (spec hash {}, stored {}); "
                                 "give the run's spec with --spec",
                                 db_label, spec.file, run.name, spec.hash, run.spec_hash));
  for (const QueryRows::Row row : RunQuery(store, sql::k_run_inputs_sql, {{":experiment_id", run.experiment_id}})) {
    const std::string pointer = row.Text("pointer"), stored = row.Text("sha256");
    const auto it = std::find_if(spec.input_files.begin(), spec.input_files.end(),
                                 [&](const InputFile& f) { return f.pointer == pointer; });
    if (it == spec.input_files.end() || it->sha256 != stored)
      throw InputError(fmt::format("{}: the input file at {} changed since the run (stored SHA-256 {}, now {})", db_label,
                                   pointer, stored, it == spec.input_files.end() ? std::string("absent") : it->sha256));
  }
}

ExperimentSpec LoadRunSpec(ResultStore& store, const std::string& db_label, const StoredRun& run,
                           const std::optional<std::filesystem::path>& given, PluginRegistry& registry) {
  LoadRunPlugins(store, run.experiment_id, registry);
  ExperimentSpec spec = LoadSpec(SpecFileOf(run, given), run.overrides, registry);
  CheckSameInputs(store, db_label, run, spec);
  return spec;
}

}  // namespace tracer::analysis

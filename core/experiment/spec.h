#pragma once
// Experiment specs: declarative JSON documents (docs/spec_format.md) that are
// validated whole before anything runs. LoadSpec reports every problem at
// once, each naming the file, the JSON pointer, expected and found.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/experiment/context_generator.h"
#include "core/common/error.h"
#include "core/common/param.h"
#include "core/layers/layer.h"
#include "core/layers/theta.h"
#include "core/records/role.h"
#include "core/trial/trial.h"
#include "core/model/terrain.h"

namespace tracer {

class PluginRegistry;
class RobotModel;

/// A condition of a sweep: its Objective, Interaction, Strategy and
/// Execution plugins (after `condition_defaults` are merged under it) and
/// the preference η. A condition without an `execution` of its own runs the
/// spec's top-level one, so that Executions can be compared and swapped
/// inside one experiment.
/// A training spec has one, `training_layers`, that names the layers the
/// trainer runs (its β is drawn per rollout, not given).
struct ConditionSpec {
  std::string name;
  /// The name its episode seeds are drawn under (EpisodeSeed): its own, or
  /// with `seed_as` another condition's, so that a counterfactual of that
  /// condition (one layer swapped) sees the same per-episode randomness.
  std::string seed_name;
  Role role = Role::kNone;  ///< what it stands for (reports find conditions by role)
  PluginChoice objective, interaction, strategy;
  PluginChoice execution;  ///< the condition's own (`json` has "execution"), or the spec's top-level one
  std::array<double, 3> preference{1.0 / 3, 1.0 / 3, 1.0 / 3};  ///< η
  nlohmann::json json;  ///< the condition's effective JSON
  /// The bounds its configured Strategy commands Θ within (StrategyLayer::ThetaBounds).
  std::vector<ThetaBound> theta_bounds;
};

struct ContextSpec {
  std::string name;
  TerrainContext terrain;
  nlohmann::json json;  ///< the context's effective JSON (defaults merged)
};

/// A file the experiment reads, with the SHA-256 of its contents.
struct InputFile {
  std::string pointer;           ///< where the spec names it, e.g. "/conditions/1/strategy/params/file"
  std::filesystem::path path;    ///< resolved against the spec's folder
  std::string sha256;
};

/// InputFile::pointer of a mesh file the robot's URDF names
/// (core/model/robot_meshes.h): "/robot mesh <uri>".
inline std::string MeshPointer(const std::string& uri) { return "/robot mesh " + uri; }
/// The URI of a MeshPointer, or empty for any other pointer.
inline std::string MeshUriOf(const std::string& pointer) {
  const std::string prefix = MeshPointer("");
  return pointer.rfind(prefix, 0) == 0 ? pointer.substr(prefix.size()) : std::string();
}

struct ExperimentSpec {
  std::string file;                 ///< as given on the command line
  std::filesystem::path dir;        ///< folder relative paths resolve against
  std::vector<std::string> overrides;
  nlohmann::json effective;         ///< the document after --set overrides
  std::string canonical_json;       ///< effective.dump(): what is hashed and stored
  std::string hash;                 ///< SHA-256 of canonical_json

  std::string name;
  std::string description;
  std::int64_t seed = 1;
  std::filesystem::path robot;      ///< resolved path of the robot's URDF
  std::int64_t repeats = 1;
  TaskSpec task;
  TimingSpec timing;
  MetricConstants metrics;          ///< the spec's "metrics" object over the defaults
  PluginChoice execution;           ///< the top-level Execution: every condition's unless it names its own
  std::vector<ConditionSpec> conditions;
  std::vector<ContextSpec> contexts;
  /// The contexts `context_generators` made (already in `contexts` and in
  /// `effective`), with their drawn values: what `tracer validate` lists.
  std::vector<GeneratedContext> generated;
  ConditionSpec training_layers;    ///< training specs only: the layers `tracer train` runs

  /// What the experiment's results depend on besides the spec text: every
  /// file it reads (the robot, each plugin's file parameters) and every
  /// plugin shared object (name -> SHA-256), in spec order.
  std::vector<InputFile> input_files;
  std::map<std::string, std::string> plugin_sha256;
  /// SHA-256 over the spec text, the input files' hashes and the plugins'
  /// hashes: two runs with the same identity read the same inputs.
  std::string identity_hash;

  /// The four plugin choices a condition runs.
  LayerChoices LayersOf(const ConditionSpec& c) const { return {c.objective, c.interaction, c.strategy, c.execution}; }
};

/// Applies `--set a.b.0.c=VALUE` overrides to a document. VALUE is parsed as
/// JSON; text that is not valid JSON is taken as a string. Array indices must
/// exist; object keys may be new (validation then reports unknown ones).
/// Problems are appended to `issues` (pointer = the override's path).
void ApplyOverrides(nlohmann::json& doc, const std::vector<std::string>& overrides, const std::string& file,
                    std::vector<ValidationIssue>* issues);

/// Where a spec's `robot` given as a bare name (no '/' and no ".urdf", e.g.
/// "go2") is looked up as <name>.urdf, in order: the folders of
/// TRACER_ROBOT_PATH (colon-separated); then the robot files installed with
/// this tracer (<prefix>/share/tracer/robots, found from the running
/// executable) or, for a tracer that is not installed (a build tree's), the
/// source tree's experiments/robots. Any other `robot` is a path relative to
/// the spec.
std::vector<std::filesystem::path> RobotSearchPath();

/// Reads, overrides and validates a spec, including every plugin's params
/// (plugins are resolved and instantiated through `registry`, and configured
/// with the robot model so that e.g. a broken policy file is found now).
/// Throws ValidationError listing every problem, or InputError when the file
/// cannot be read or parsed.
/// kTraining: a `tracer train` spec — no `conditions`; top-level
/// `objective`, `interaction` and `strategy` choices (the layers the trainer
/// runs) and a `training` object (validated by the trainer) instead.
enum class SpecKind { kExperiment, kTraining };
ExperimentSpec LoadSpec(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                        PluginRegistry& registry, SpecKind kind = SpecKind::kExperiment);

/// LoadSpec of a document already in memory (`text`), as if read from
/// `file`: messages name `file` and relative paths (robot, policy files,
/// plugin paths) resolve against its folder; `file` itself is never read.
/// The entry point of the spec-parser fuzz target (tests/fuzz).
ExperimentSpec LoadSpecText(const std::string& text, const std::filesystem::path& file,
                            const std::vector<std::string>& overrides, PluginRegistry& registry,
                            SpecKind kind = SpecKind::kExperiment);

/// SHA-256 of the spec text with the hashes of its input files (by JSON
/// pointer) and plugins (by name): ExperimentSpec::identity_hash.
std::string IdentityHash(const ExperimentSpec& spec);

/// kTraining when the file's top-level object has a "training" key, else
/// kExperiment (also for unreadable files: LoadSpec then reports the problem).
SpecKind DetectSpecKind(const std::filesystem::path& file);

/// The fields of a context that the store keeps in typed columns.
struct ContextSummary {
  std::string terrain_type;
  std::int64_t terrain_seed = 0;
  double friction = 1.0;
  double payload_kg = 0.0;
};
ContextSummary Summarize(TerrainContext& context);

}  // namespace tracer

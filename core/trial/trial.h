#pragma once
// The trial engine: the one place where an episode runs. A trial is one
// episode of one condition in one terrain context: the engine builds its four
// layers from plugin choices (validating their parameters), runs the episode
// loop (episode.h) and returns an EpisodeRecord, in this process or in forked
// worker processes with a watchdog and crash isolation (worker_pool.h).
// `tracer run` (core/experiment), `tracer train` (core/learning) and the
// Fixed baseline all run their episodes through RunTrials.

#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/param.h"
#include "core/layers/layer.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"
#include "core/trial/episode.h"
#include "core/trial/metrics.h"
#include "core/records/records.h"

namespace tracer {

class RobotModel;

/// A plugin chosen by name, with its parameters (validated by the plugin's
/// own visitor) and optionally an explicit file.
struct PluginChoice {
  std::string plugin;
  std::optional<std::filesystem::path> path;  ///< resolved against the spec's folder
  nlohmann::json params = nlohmann::json::object();
  std::string pointer;                        ///< JSON pointer of the choice in the spec
};

/// The plugins of the four layers of one trial.
struct LayerChoices {
  PluginChoice objective, interaction, strategy, execution;
};

/// The four configured layer instances of one trial. Owns them (and keeps
/// their libraries loaded).
struct LayerSet {
  LayerPtr<ObjectiveLayer> objective;
  LayerPtr<InteractionLayer> interaction;
  LayerPtr<StrategyLayer> strategy;
  LayerPtr<ExecutionLayer> execution;
  EpisodeLayers view() const { return {objective.get(), interaction.get(), strategy.get(), execution.get()}; }
};

/// Resolves, creates, parameterises and configures one layer. Every issue
/// the plugin's visitor reports is an error (ValidationError naming the
/// JSON pointers); plugin and configuration errors propagate as thrown.
template <class T>
LayerPtr<T> BuildLayer(PluginRegistry& registry, const PluginChoice& choice, const LayerConfig& config);

/// BuildLayer for the four layers, in the order objective, interaction,
/// strategy, execution; `stage` (when given) names the layer being built,
/// so a caller that catches can say which one failed.
LayerSet BuildLayers(PluginRegistry& registry, const LayerChoices& choices, const LayerConfig& config,
                     const char** stage = nullptr);

/// What every trial of one run shares.
struct TrialSetting {
  const RobotModel* robot = nullptr;
  TaskSpec task;
  TimingSpec timing;
  MetricConstants metrics;
  std::filesystem::path spec_dir;       ///< relative plugin file parameters resolve here
  double episode_budget_s = 1800.0;     ///< per-episode wall-clock limit
  bool training = false;                ///< LayerConfig::training of every layer
};

/// The LayerConfig every layer of a trial of `setting` is configured with.
LayerConfig LayerConfigOf(const TrialSetting& setting);

/// One trial: which layers, where, with which preference and seed.
struct TrialInputs {
  LayerChoices layers;
  TerrainContext context;
  Preference preference = Preference::Balanced();
  std::uint64_t seed = 0;
  /// The seed this repeat's perturbation (context.perturbation) is drawn
  /// from: PerturbationSeed(experiment seed, context, repeat).
  std::int64_t perturbation_seed = 0;
};

/// The context a repeat walks on: `context` with the terrain seed `draw`
/// gives it and each patch moved by its PatchShift_m, when the perturbation
/// redraws the terrain (the episode, the replay's terrain and the
/// Interaction report's patch boundaries all use this).
TerrainContext WalkedContext(const TerrainContext& context, const PerturbationDraw& draw);

/// Optional hooks into a trial's layers, called in the process that runs the
/// trial (a worker when jobs > 0). Training uses them to give the Strategy
/// its network and to collect what the Strategy saw.
class TrialHooks {
 public:
  virtual ~TrialHooks() = default;
  /// After the layers are built, before the episode starts.
  virtual void BeforeEpisode(int trial, const EpisodeLayers& layers) { (void)trial, (void)layers; }
  /// Watches trial `trial`'s physics steps (EpisodeInputs::observer), or
  /// none. Only in the process that runs the trial.
  virtual StepObserver* Observer(int trial) {
    (void)trial;
    return nullptr;
  }
  /// After the episode; the returned text travels back with the record.
  virtual std::string AfterEpisode(int trial, const EpisodeLayers& layers, const EpisodeRecord& record) {
    (void)trial, (void)layers, (void)record;
    return {};
  }
};

/// A trial's record plus what TrialHooks::AfterEpisode returned.
struct TrialResult {
  EpisodeRecord record;
  std::string payload;
};

/// Runs one trial in this process. Never throws for what a layer does: a
/// layer that cannot be built, throws or misbehaves gives a failed record
/// whose reason names the layer. `stage_slot` as in EpisodeInputs.
TrialResult RunTrial(PluginRegistry& registry, const TrialSetting& setting, const TrialInputs& trial, int index,
                     TrialHooks* hooks, char* stage_slot);

struct TrialRunOptions {
  int jobs = 1;  ///< worker processes; 0 = run in this process (debugging)
  /// Asked before trial i is started; false drops it (e.g. another run
  /// writing the same database stored it meanwhile). Empty = run all.
  std::function<bool(int)> still_to_run;
};

/// Runs the trials whose indices are in `queue`, calling `on_result(i, r)`
/// in this process as each finishes (completion order). With jobs > 0 every
/// trial runs in a worker process: a worker that crashes or overruns the
/// budget by more than a grace period is killed and its trial comes back
/// failed (or timed out) with the reason and the layer it was in; the other
/// trials go on. Ipopt 3.11 is not thread-safe, hence processes.
void RunTrials(PluginRegistry& registry, const TrialSetting& setting, const std::vector<TrialInputs>& trials,
               std::deque<int> queue, const TrialRunOptions& options, TrialHooks* hooks,
               const std::function<void(int, TrialResult)>& on_result);

/// The shard contract (docs/scaling.md): item `index` of a list belongs to
/// task `task_index` of `task_count` when index % task_count == task_index.
/// The one place that decides it, for sweeps and training populations alike.
inline bool InShard(std::int64_t index, int task_index, int task_count) {
  return index % task_count == task_index;
}
/// Throws InputError unless 0 <= task_index < task_count.
void CheckShard(int task_index, int task_count);

}  // namespace tracer

#include "core/trial/trial.h"

#include <chrono>
#include <cstring>

#include "core/common/error.h"
#include "core/common/json_params.h"
#include "core/common/param_list.h"
#include "core/model/robot_model.h"
#include "core/records/record_codec.h"
#include "core/trial/worker_pool.h"

namespace tracer {

template <class T>
LayerPtr<T> BuildLayer(PluginRegistry& registry, const PluginChoice& choice, const LayerConfig& config) {
  registry.Resolve(choice.plugin, T::kKind, choice.path);
  LayerPtr<T> layer = registry.CreateAs<T>(choice.plugin);
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&choice.params, "", choice.pointer + "/params", &issues);
  reader.ResolveFilesAgainst(config.spec_dir);
  layer->VisitParams(reader);
  reader.ReportUnknownKeys();
  if (!issues.empty()) throw ValidationError(std::move(issues));
  layer->Configure(config);
  return layer;
}

template LayerPtr<ObjectiveLayer> BuildLayer(PluginRegistry&, const PluginChoice&, const LayerConfig&);
template LayerPtr<InteractionLayer> BuildLayer(PluginRegistry&, const PluginChoice&, const LayerConfig&);
template LayerPtr<StrategyLayer> BuildLayer(PluginRegistry&, const PluginChoice&, const LayerConfig&);
template LayerPtr<ExecutionLayer> BuildLayer(PluginRegistry&, const PluginChoice&, const LayerConfig&);

LayerConfig LayerConfigOf(const TrialSetting& setting) {
  LayerConfig config;
  config.robot = setting.robot;
  config.dt_sim_s = setting.timing.dt_sim_s;
  config.dt_decision_s = setting.timing.dt_decision_s;
  config.spec_dir = setting.spec_dir;
  config.training = setting.training;
  return config;
}

LayerSet BuildLayers(PluginRegistry& registry, const LayerChoices& choices, const LayerConfig& config,
                     const char** stage) {
  auto at = [&](const char* name) {
    if (stage != nullptr) *stage = name;
  };
  LayerSet set;
  at("objective layer");
  set.objective = BuildLayer<ObjectiveLayer>(registry, choices.objective, config);
  at("interaction layer");
  set.interaction = BuildLayer<InteractionLayer>(registry, choices.interaction, config);
  at("strategy layer");
  set.strategy = BuildLayer<StrategyLayer>(registry, choices.strategy, config);
  at("execution layer");
  set.execution = BuildLayer<ExecutionLayer>(registry, choices.execution, config);
  return set;
}

void CheckShard(int task_index, int task_count) {
  if (task_count < 1 || task_index < 0 || task_index >= task_count)
    throw InputError("--task-index/--task-count: expected 0 <= index < count, found " + std::to_string(task_index) +
                     " and " + std::to_string(task_count));
}

namespace {


// A worker's message: the encoded record, a NUL (JSON text never holds
// one), then the hook's payload.
std::string EncodeResult(const TrialResult& r) { return EncodeEpisode(r.record) + '\0' + r.payload; }

TrialResult DecodeResult(const std::string& msg) {
  const std::size_t nul = msg.find('\0');
  TrialResult r;
  r.record = DecodeEpisode(msg.substr(0, nul));
  if (nul != std::string::npos) r.payload = msg.substr(nul + 1);
  return r;
}

TrialResult CrashResult(const TrialInputs& trial, const WorkerCrash& crash, double budget_s) {
  TrialResult r;
  EpisodeRecord& rec = r.record;
  rec.seed = static_cast<std::int64_t>(trial.seed);
  rec.wall_time_s = crash.wall_time_s;
  if (crash.killed_for_budget)
    rec.Fail(EpisodeStatus::kTimeout, "exceeded the per-episode wall-clock budget of " + FormatReal(budget_s) +
                                          " s; worker killed while in " + crash.stage);
  else
    rec.Fail(EpisodeStatus::kFailed, "worker process " + crash.exit + " while in " + crash.stage);
  return r;
}

}  // namespace

TerrainContext WalkedContext(const TerrainContext& context, const PerturbationDraw& draw) {
  TerrainContext walked = context;
  if (!draw.redraw_terrain) return walked;
  walked.terrain.seed = draw.terrain_seed;
  for (std::size_t i = 0; i < walked.patches.size(); ++i) {
    GroundPatch& p = walked.patches[i];
    const double shift = PatchShift_m(draw, i, p.x_shift_m);
    p.x_from_m += shift;
    p.x_to_m += shift;
    p.x_shift_m = 0.0;  // placed: the walked context is one repeat's ground
  }
  return walked;
}

TrialResult RunTrial(PluginRegistry& registry, const TrialSetting& setting, const TrialInputs& trial, int index,
                     TrialHooks* hooks, char* stage_slot) {
  TrialResult result;
  const char* stage = "objective layer";
  try {
    if (stage_slot) std::strncpy(stage_slot, "creating layers", kStageSlotSize - 1);
    const LayerSet layers = BuildLayers(registry, trial.layers, LayerConfigOf(setting), &stage);
    stage = "strategy layer";
    if (hooks) hooks->BeforeEpisode(index, layers.view());
    EpisodeInputs in;
    in.robot = setting.robot;
    in.perturbation = DrawPerturbation(trial.context.perturbation, trial.perturbation_seed);
    in.context = WalkedContext(trial.context, in.perturbation);
    in.task = setting.task;
    in.timing = setting.timing;
    in.metrics = setting.metrics;
    in.preference = trial.preference;
    in.seed = trial.seed;
    in.wall_budget_s = setting.episode_budget_s;
    in.stage_slot = stage_slot;
    in.observer = hooks ? hooks->Observer(index) : nullptr;
    result.record = RunEpisode(in, layers.view());
    if (hooks) result.payload = hooks->AfterEpisode(index, layers.view(), result.record);
  } catch (const std::exception& e) {
    result.record = EpisodeRecord{};
    result.record.Fail(EpisodeStatus::kFailed, std::string(stage) + ": configure: " + e.what());
  }
  result.record.seed = static_cast<std::int64_t>(trial.seed);
  result.record.perturbation_seed = trial.perturbation_seed;
  return result;
}

void RunTrials(PluginRegistry& registry, const TrialSetting& setting, const std::vector<TrialInputs>& trials,
               std::deque<int> queue, const TrialRunOptions& options, TrialHooks* hooks,
               const std::function<void(int, TrialResult)>& on_result) {
  if (options.jobs <= 0) {
    char slot[kStageSlotSize] = {};
    for (const int i : queue)
      if (!options.still_to_run || options.still_to_run(i))
        on_result(i, RunTrial(registry, setting, trials.at(static_cast<std::size_t>(i)), i, hooks, slot));
    return;
  }
  const int jobs = std::min<int>(options.jobs, std::max<int>(1, static_cast<int>(queue.size())));
  WorkerPool pool(
      jobs,
      [&](int i, char* slot) {
        return EncodeResult(RunTrial(registry, setting, trials.at(static_cast<std::size_t>(i)), i, hooks, slot));
      },
      setting.episode_budget_s, options.still_to_run);
  pool.Run(
      std::move(queue), [&](int i, std::string msg) { on_result(i, DecodeResult(msg)); },
      [&](int i, const WorkerCrash& crash) {
        on_result(i, CrashResult(trials.at(static_cast<std::size_t>(i)), crash, setting.episode_budget_s));
      });
}

}  // namespace tracer

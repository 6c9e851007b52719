#include "core/experiment/runner.h"

#include <fmt/core.h>

#include <algorithm>

#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <tuple>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/common/json_params.h"
#include "core/trial/trial.h"
#include "core/model/robot_model.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::vector<Trial> ExpandTrials(const ExperimentSpec& spec, const std::vector<std::string>& conditions,
                                const std::vector<std::string>& contexts) {
  auto check = [](const std::vector<std::string>& wanted, const auto& items, const char* what) {
    std::set<std::string> names;
    for (const auto& i : items) names.insert(i.name);
    for (const auto& w : wanted)
      if (!names.count(w)) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw InputError(std::string("--") + what + ": expected one of " + list + ", found '" + w + "'");
      }
  };
  check(conditions, spec.conditions, "conditions");
  check(contexts, spec.contexts, "contexts");
  auto keep = [](const std::vector<std::string>& wanted, const std::string& name) {
    return wanted.empty() || std::find(wanted.begin(), wanted.end(), name) != wanted.end();
  };
  std::vector<Trial> trials;
  int index = 0;
  for (int k = 0; k < static_cast<int>(spec.conditions.size()); ++k)
    for (int c = 0; c < static_cast<int>(spec.contexts.size()); ++c)
      for (int r = 0; r < spec.repeats; ++r, ++index) {
        if (!keep(conditions, spec.conditions[k].name) || !keep(contexts, spec.contexts[c].name)) continue;
        trials.push_back({index, k, c, r, EpisodeSeed(spec.seed, spec.conditions[k].seed_name, spec.contexts[c].name, r),
                          PerturbationSeed(spec.seed, spec.contexts[c].name, r)});
      }
  return trials;
}

std::string ConstantsJson(const ExperimentSpec& spec) {
  ParamLister lister;
  MetricConstants k = spec.metrics;
  k.VisitParams(lister);
  nlohmann::json j = nlohmann::json::object();
  for (const ParamEntry& e : lister.entries()) j["metrics"][e.path] = nlohmann::json::parse(e.value);
  j["observation"]["height_scan_x_m"] = kScanX_m;
  j["observation"]["height_scan_y_m"] = kScanY_m;
  return j.dump();
}

namespace {

// ---- experiment rows --------------------------------------------------------

void AddParams(std::vector<ParamRecord>& out, const std::string& scope, ParamLister& lister) {
  for (const ParamEntry& e : lister.entries()) out.push_back({scope, e.path, e.value, e.unit, {}});
}

// The parameters in force once the layer is configured: the spec's, and
// whatever the plugin read from a file parameter (a Fixed command's v_x
// from `file`), with the SHA-256 of each file beside its row.
template <class T>
void AddPluginParams(std::vector<ParamRecord>& out, const std::string& scope, PluginRegistry& registry,
                     const PluginChoice& choice, const LayerConfig& config, const std::vector<InputFile>& files) {
  const LayerPtr<T> layer = BuildLayer<T>(registry, choice, config);
  ParamLister lister;
  layer->VisitParams(lister);
  for (const ParamEntry& e : lister.entries()) {
    ParamRecord r{scope, e.path, e.value, e.unit, {}};
    const std::string pointer = choice.pointer + "/params/" + e.path;
    for (const InputFile& f : files)
      if (f.pointer == pointer) r.sha256 = f.sha256;
    out.push_back(std::move(r));
  }
}

ExperimentIds StoreExperiment(ResultStore& store, const ExperimentSpec& spec, PluginRegistry& registry,
                              const LayerConfig& config) {
  ExperimentRecord e;
  e.name = spec.name;
  e.spec_file = spec.file;
  if (std::error_code ec; !spec.file.empty() && fs::is_regular_file(spec.file, ec))
    e.spec_path = fs::absolute(spec.file, ec).lexically_normal().string();
  e.spec_json = spec.canonical_json;
  e.spec_hash = spec.hash;
  e.overrides_json = nlohmann::json(spec.overrides).dump();
  e.seed = spec.seed;
#ifdef TRACER_GIT_COMMIT
  e.git_commit = TRACER_GIT_COMMIT;
#endif
#ifdef TRACER_VERSION
  e.tracer_version = TRACER_VERSION;
#endif
  e.constants_json = ConstantsJson(spec);
  e.identity_hash = spec.identity_hash;
  std::vector<InputFileRecord> files;
  for (const InputFile& f : spec.input_files) files.push_back({f.pointer, f.path.string(), f.sha256});

  std::vector<ParamRecord> params;
  std::set<std::string> used_plugins{spec.execution.plugin};
  AddPluginParams<ExecutionLayer>(params, "execution", registry, spec.execution, config, spec.input_files);
  std::vector<ConditionRecord> conditions;
  for (const ConditionSpec& c : spec.conditions) {
    nlohmann::json bounds = nlohmann::json::object();
    for (const ThetaBound& b : c.theta_bounds) bounds[b.name] = {b.lower, b.upper};
    conditions.push_back({c.name, c.objective.plugin, c.interaction.plugin, c.strategy.plugin, c.preference,
                          c.json.dump(), RoleName(c.role), c.theta_bounds.empty() ? std::string() : bounds.dump(),
                          c.execution.plugin});
    used_plugins.insert({c.objective.plugin, c.interaction.plugin, c.strategy.plugin, c.execution.plugin});
    const std::string scope = "condition/" + c.name + "/";
    // A condition's own Execution is listed under the condition; the others
    // run the experiment's, listed once under "execution".
    if (c.json.contains("execution"))
      AddPluginParams<ExecutionLayer>(params, scope + "execution", registry, c.execution, config, spec.input_files);
    AddPluginParams<ObjectiveLayer>(params, scope + "objective", registry, c.objective, config, spec.input_files);
    AddPluginParams<InteractionLayer>(params, scope + "interaction", registry, c.interaction, config, spec.input_files);
    AddPluginParams<StrategyLayer>(params, scope + "strategy", registry, c.strategy, config, spec.input_files);
  }
  std::vector<ContextRecord> contexts;
  for (const ContextSpec& c : spec.contexts) {
    TerrainContext t = c.terrain;
    const ContextSummary s = Summarize(t);
    contexts.push_back({c.name, s.terrain_type, s.terrain_seed, s.friction, s.payload_kg, c.json.dump()});
    ParamLister lister;
    t.VisitParams(lister);
    AddParams(params, "context/" + c.name, lister);
  }
  {
    ParamLister task, timing, metrics;
    TaskSpec ts = spec.task;
    TimingSpec tm = spec.timing;
    MetricConstants mc = spec.metrics;
    ts.VisitParams(task);
    tm.VisitParams(timing);
    mc.VisitParams(metrics);
    AddParams(params, "task", task);
    AddParams(params, "timing", timing);
    AddParams(params, "metrics", metrics);
  }
  std::vector<PluginRecord> plugins;
  for (const PluginDescriptor& d : registry.Loaded())
    if (used_plugins.count(d.name))
      plugins.push_back({d.name, ToString(d.layer), d.version, d.build_id, d.path.string(), d.sha256});
  return store.InsertExperiment(e, plugins, conditions, contexts, params, files);
}

// A stored experiment of the same spec text must have read the same files
// and plugins: resuming it with other inputs would mix two experiments
// under one provenance. Empty when they agree, else what differs.
std::vector<std::string> InputDifferences(const StoredInputs& stored, const ExperimentSpec& spec) {
  std::vector<std::string> out;
  std::map<std::string, const InputFileRecord*> by_pointer;
  for (const InputFileRecord& f : stored.files) by_pointer[f.pointer] = &f;
  for (const InputFile& f : spec.input_files) {
    const auto it = by_pointer.find(f.pointer);
    if (it == by_pointer.end()) out.push_back(f.pointer + " (" + f.path.string() + "): not among the stored inputs");
    else if (it->second->sha256 != f.sha256)
      out.push_back(f.pointer + " (" + f.path.string() + "): stored sha256 " + it->second->sha256.substr(0, 12) +
                    ", now " + f.sha256.substr(0, 12));
    if (it != by_pointer.end()) by_pointer.erase(it);
  }
  for (const auto& [pointer, f] : by_pointer) out.push_back(pointer + " (" + f->path + "): stored, no longer read");
  for (const auto& [name, sha] : spec.plugin_sha256) {
    const auto it = stored.plugin_sha256.find(name);
    if (it != stored.plugin_sha256.end() && it->second != sha)
      out.push_back("plugin '" + name + "': stored sha256 " + it->second.substr(0, 12) + ", now " + sha.substr(0, 12));
  }
  return out;
}

}  // namespace

std::vector<Trial> ShardOf(std::vector<Trial> trials, int task_index, int task_count) {
  CheckShard(task_index, task_count);
  std::erase_if(trials, [&](const Trial& t) { return !InShard(t.index, task_index, task_count); });
  return trials;
}

namespace {

// The engine's inputs of each trial of the sweep.
std::vector<TrialInputs> EngineInputs(const ExperimentSpec& spec, const std::vector<Trial>& trials) {
  std::vector<TrialInputs> out;
  out.reserve(trials.size());
  for (const Trial& t : trials) {
    const ConditionSpec& cond = spec.conditions[t.condition];
    out.push_back({spec.LayersOf(cond), spec.contexts[t.context].terrain, Preference(cond.preference),
                   static_cast<std::uint64_t>(t.seed), t.perturbation_seed});
  }
  return out;
}

// The sweep's episodes as they finish: ids, the one writer, the summary and
// the progress line.
class SweepWriter {
 public:
  SweepWriter(const ExperimentSpec& spec, const std::vector<Trial>& trials, const ExperimentIds& ids,
              ResultStore& store, const RunOptions& options, RunSummary& summary, int to_run)
      : spec_(spec), trials_(trials), ids_(ids), store_(store), options_(options), summary_(summary) {
    progress_.to_run = to_run;
  }

  // Another run may be writing this database at once (docs/reliability.md):
  // a trial it stored since the resume check is not run again.
  bool StillToRun(int i) {
    const Trial& t = trials_.at(static_cast<std::size_t>(i));
    if (!store_.HasEpisode(ids_.experiment_id, ConditionId(t), ContextId(t), t.repeat, /*finished_only=*/true))
      return true;
    Skipped();
    return false;
  }

  void Write(int i, EpisodeRecord rec) {
    const Trial& t = trials_.at(static_cast<std::size_t>(i));
    rec.episode_id = DeterministicEpisodeId(ids_.experiment_id, t.index);
    rec.experiment_id = ids_.experiment_id;
    rec.condition_id = ConditionId(t);
    rec.context_id = ContextId(t);
    rec.repeat_index = t.repeat;
    const auto write_start = Clock::now();
    std::int64_t written = 0;
    try {
      written = store_.WriteEpisode(rec, ResultStore::IfStored::kReplaceUnfinished);
    } catch (const StoreError& e) {
      // The transaction rolled back: nothing of this episode is stored and
      // every episode committed before is intact.
      throw StoreError(std::string(e.what()) + "\n  while storing episode " + Name(t) +
                       ": nothing of it was written; the episodes stored before (" + std::to_string(summary_.ran) +
                       " by this run) are intact. Fix the cause (e.g. free disk space) and rerun with --resume.");
    }
    summary_.write_time_s += std::chrono::duration<double>(Clock::now() - write_start).count();
    if (written == 0) {  // another run stored it while this one ran it: identical rows, keep theirs
      Skipped();
      return;
    }
    summary_.episode_wall_time_s += rec.wall_time_s;
    ++summary_.ran;
    if (!rec.done()) ++summary_.failed;
    Report(t, rec);
  }

 private:
  std::int64_t ConditionId(const Trial& t) const { return ids_.condition_id.at(spec_.conditions[t.condition].name); }
  std::int64_t ContextId(const Trial& t) const { return ids_.context_id.at(spec_.contexts[t.context].name); }
  std::string Name(const Trial& t) const {
    return spec_.conditions[t.condition].name + "/" + spec_.contexts[t.context].name + "#" + std::to_string(t.repeat);
  }
  void Skipped() {
    ++summary_.skipped;
    --progress_.to_run;
  }
  void Report(const Trial& t, const EpisodeRecord& rec) {
    ++progress_.finished;
    progress_.failed = summary_.failed;
    progress_.elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    progress_.eta_s = progress_.elapsed_s / progress_.finished * (progress_.to_run - progress_.finished);
    progress_.last = Name(t) + " " + ToString(rec.result.outcome) +
                     (rec.done() ? "" : " (" + std::string(ToString(rec.status)) + ": " + rec.result.failure_reason + ")");
    if (options_.on_progress) options_.on_progress(progress_);
  }

  const ExperimentSpec& spec_;
  const std::vector<Trial>& trials_;
  const ExperimentIds& ids_;
  ResultStore& store_;
  const RunOptions& options_;
  RunSummary& summary_;
  RunProgress progress_;
  const Clock::time_point start_ = Clock::now();
};

}  // namespace

RunSummary RunSweep(const ExperimentSpec& spec, PluginRegistry& registry, const RunOptions& options) {
  const std::vector<Trial> trials =
      ShardOf(ExpandTrials(spec, options.conditions, options.contexts), options.task_index, options.task_count);
  RunSummary summary;
  summary.trials = static_cast<int>(trials.size());

  const RobotModel robot = RobotModel::FromUrdfFile(spec.robot);
  const TrialSetting setting{&robot, spec.task, spec.timing, spec.metrics, spec.dir, options.episode_budget_s};
  if (!options.db.parent_path().empty()) fs::create_directories(options.db.parent_path());
  auto store = ResultStore::Open(options.db, ResultStore::Access::kReadWrite);
  store->ObserveCommits(options.commit_observer);
  std::optional<ExperimentIds> ids = store->FindExperiment(spec.hash);
  std::map<ResultStore::EpisodeKey, EpisodeStatus> stored;
  if (ids) {
    if (const auto diff = InputDifferences(store->InputsOf(ids->experiment_id), spec); !diff.empty()) {
      std::string list;
      for (const std::string& d : diff) list += "\n  " + d;
      throw InputError(options.db.string() + ": holds experiment '" + spec.name + "' (spec " + spec.hash.substr(0, 12) +
                       ") run with other inputs; continuing it would mix two experiments:" + list +
                       "\nWrite to another --db, or restore the inputs it was run with.");
    }
    stored = store->StoredEpisodes(ids->experiment_id);
    if (!stored.empty() && !options.resume)
      throw InputError(options.db.string() + ": already holds experiment '" + spec.name + "' (spec " +
                       spec.hash.substr(0, 12) + ") with " + std::to_string(stored.size()) +
                       " stored episodes; pass --resume to continue it (failed episodes are rerun), or --db to "
                       "write elsewhere");
  } else {
    ids = StoreExperiment(*store, spec, registry, LayerConfigOf(setting));
  }
  summary.experiment_id = ids->experiment_id;

  // Done episodes are kept; failed and timed-out ones are run again (same
  // seeds) and replaced.
  std::deque<int> queue;
  auto key_of = [&](const Trial& t) {
    return std::make_tuple(ids->condition_id.at(spec.conditions[t.condition].name),
                           ids->context_id.at(spec.contexts[t.context].name), t.repeat);
  };
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const auto it = stored.find(key_of(trials[i]));
    if (it != stored.end() && it->second == EpisodeStatus::kDone) ++summary.skipped;
    else queue.push_back(static_cast<int>(i));
    if (it != stored.end() && it->second != EpisodeStatus::kDone) ++summary.rerun;
  }

  const std::vector<TrialInputs> inputs = EngineInputs(spec, trials);
  SweepWriter writer(spec, trials, *ids, *store, options, summary, static_cast<int>(queue.size()));
  TrialRunOptions run;
  run.jobs = options.jobs;
  run.still_to_run = [&](int i) { return writer.StillToRun(i); };
  const auto start = Clock::now();
  RunTrials(registry, setting, inputs, std::move(queue), run, nullptr,
            [&](int i, TrialResult r) { writer.Write(i, std::move(r.record)); });
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  // The outcome of the run is the state of the database afterwards: a
  // resumed shard whose episodes still fail is not a success.
  const auto after = store->StoredEpisodes(ids->experiment_id);
  for (const Trial& t : trials) {
    const auto it = after.find(key_of(t));
    if (it != after.end() && it->second != EpisodeStatus::kDone) ++summary.unfinished;
  }
  return summary;
}

namespace {
std::string Duration(double s) {
  const int t = static_cast<int>(s + 0.5);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}
}  // namespace

RunEstimate EstimateRun(const ExperimentSpec& spec, std::size_t episodes, int jobs) {
  RunEstimate e;
  e.episodes = episodes;
  e.workers = std::max(jobs, 1);  // -j 0 runs in this process: one worker
  const double timeout = spec.task.timeout_s;
  const double walk = std::min(timeout, spec.task.goal_distance_m / 0.25);
  // Episodes spread evenly over the workers, whole episodes per worker.
  const double per_worker = std::ceil(static_cast<double>(episodes) / e.workers);
  e.typical_s = per_worker * walk / kPlanningRealTimeFactor;
  e.upper_bound_s = per_worker * timeout / kPlanningRealTimeFactor;
  return e;
}

std::string FormatRunEstimate(const RunEstimate& e) {
  return fmt::format("{} episodes on {} worker{}: about {} (at most {} if every episode runs to its timeout)",
                     e.episodes, e.workers, e.workers == 1 ? "" : "s", Duration(e.typical_s),
                     Duration(e.upper_bound_s));
}

std::string FormatTrialList(const ExperimentSpec& spec, const std::vector<Trial>& trials, const RunEstimate* estimate) {
  std::string o = fmt::format("{} trials of experiment '{}' (spec {}){}:\n", trials.size(), spec.name,
                              spec.hash.substr(0, 12), estimate ? "; " + FormatRunEstimate(*estimate) : "");
  o += fmt::format("{:>5}  {:<16} {:<16} {:>6}  {:<20} {}\n", "trial", "condition", "context", "repeat", "seed",
                   "perturbation seed");
  for (const Trial& t : trials) {
    const bool perturbed = spec.contexts[t.context].terrain.perturbation.Any();
    o += fmt::format("{:>5}  {:<16} {:<16} {:>6}  {:<20} {}\n", t.index, spec.conditions[t.condition].name,
                     spec.contexts[t.context].name, t.repeat, t.seed,
                     perturbed ? std::to_string(t.perturbation_seed) : std::string("(no perturbation)"));
  }
  return o;
}

std::string FormatProgress(const RunProgress& p) {
  return fmt::format("[{}/{}] {}  elapsed {}  eta {}{}\n", p.finished, p.to_run, p.last, Duration(p.elapsed_s),
                     Duration(p.eta_s), p.failed ? fmt::format("  ({} failed)", p.failed) : std::string());
}

std::string FormatRunSummary(const ExperimentSpec& spec, const RunOptions& options, const RunSummary& s) {
  std::string o = fmt::format("{}: experiment {} '{}': {} trials, {} already stored, {} run{}, {} failed\n",
                              options.db.string(), s.experiment_id, spec.name, s.trials, s.skipped, s.ran,
                              s.rerun ? fmt::format(" ({} of them failed before)", s.rerun) : std::string(), s.failed);
  if (s.ran > 0)
    o += fmt::format("  wall {:.2f} s with {} workers; episodes {:.2f} s in total; writing records {:.3f} s "
                     "({:.2f} % of episode time)\n",
                     s.wall_time_s, options.jobs, s.episode_wall_time_s, s.write_time_s,
                     100.0 * s.write_time_s / std::max(1e-9, s.episode_wall_time_s));
  return o;
}

}  // namespace tracer

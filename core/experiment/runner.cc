#include "core/experiment/runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <set>
#include <tuple>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/experiment/episode.h"
#include "core/experiment/json_params.h"
#include "core/experiment/record_codec.h"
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
        trials.push_back({index, k, c, r, EpisodeSeed(spec.seed, spec.conditions[k].name, spec.contexts[c].name, r)});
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

// Creates a layer instance from a validated choice and configures it.
template <class T>
LayerPtr<T> MakeLayer(PluginRegistry& registry, const PluginChoice& choice, const LayerConfig& config) {
  registry.Resolve(choice.plugin, T::kKind, choice.path);
  LayerPtr<T> layer = registry.CreateAs<T>(choice.plugin);
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&choice.params, "", choice.pointer + "/params", &issues);
  layer->VisitParams(reader);
  if (!issues.empty()) throw ValidationError(std::move(issues));
  layer->Configure(config);
  return layer;
}

// Runs trials of one spec; lives in each worker process (or in the parent
// with jobs = 0). Fresh layer instances per episode keep episodes independent
// of the order they run in, so worker counts and shards never change rows.
class EpisodeFactory {
 public:
  EpisodeFactory(const ExperimentSpec& spec, PluginRegistry& registry, const RobotModel& robot)
      : spec_(spec), registry_(registry), robot_(robot) {
    config_.robot = &robot_;
    config_.dt_sim_s = spec.timing.dt_sim_s;
    config_.dt_decision_s = spec.timing.dt_decision_s;
    config_.spec_dir = spec.dir;
  }

  EpisodeRecord Run(const Trial& t, char* stage_slot, double budget_s) {
    const ConditionSpec& cond = spec_.conditions[t.condition];
    EpisodeRecord rec;
    const char* stage = "objective layer";
    try {
      if (stage_slot) std::strncpy(stage_slot, "creating layers", kStageSlotSize - 1);
      auto objective = MakeLayer<ObjectiveLayer>(registry_, cond.objective, config_);
      stage = "interaction layer";
      auto interaction = MakeLayer<InteractionLayer>(registry_, cond.interaction, config_);
      stage = "strategy layer";
      auto strategy = MakeLayer<StrategyLayer>(registry_, cond.strategy, config_);
      stage = "execution layer";
      auto execution = MakeLayer<ExecutionLayer>(registry_, spec_.execution, config_);
      EpisodeInputs in;
      in.robot = &robot_;
      in.context = spec_.contexts[t.context].terrain;
      in.task = spec_.task;
      in.timing = spec_.timing;
      in.metrics = spec_.metrics;
      in.preference = Preference(cond.preference);
      in.seed = static_cast<std::uint64_t>(t.seed);
      in.wall_budget_s = budget_s;
      in.stage_slot = stage_slot;
      rec = RunEpisode(in, {objective.get(), interaction.get(), strategy.get(), execution.get()});
    } catch (const std::exception& e) {
      rec.status = "failed";
      rec.result.outcome = EpisodeOutcome::kFailed;
      rec.result.failure_reason = std::string(stage) + ": configure: " + e.what();
    }
    rec.seed = t.seed;
    rec.repeat_index = t.repeat;
    return rec;
  }

 private:
  const ExperimentSpec& spec_;
  PluginRegistry& registry_;
  const RobotModel& robot_;
  LayerConfig config_;
};

// ---- worker processes -------------------------------------------------------

// The episode loop checks its own wall clock at every decision; the parent
// kills a worker only when it overruns by this much (a hang inside a plugin).
constexpr double kWatchdogGrace_s = 2.0;

bool WriteAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool ReadAll(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

[[noreturn]] void WorkerMain(int from_parent, int to_parent, EpisodeFactory& factory, const std::vector<Trial>& trials,
                             char* stage_slot, double budget_s) {
  for (;;) {
    std::int32_t index = -1;
    if (!ReadAll(from_parent, &index, sizeof index) || index < 0) ::_exit(0);
    const EpisodeRecord rec = factory.Run(trials.at(static_cast<std::size_t>(index)), stage_slot, budget_s);
    const std::string msg = EncodeEpisode(rec);
    const std::uint64_t n = msg.size();
    if (!WriteAll(to_parent, &n, sizeof n) || !WriteAll(to_parent, msg.data(), msg.size())) ::_exit(3);
    std::strncpy(stage_slot, "idle", kStageSlotSize - 1);
  }
}

struct Worker {
  pid_t pid = -1;
  int to_child = -1;
  int from_child = -1;
  char* stage_slot = nullptr;
  int trial = -1;              ///< index into the trial list, -1 when idle
  Clock::time_point started;
  bool killed_for_budget = false;
  std::string inbox;           ///< bytes received for the current message
};

std::string DescribeExit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* abbrev = sigabbrev_np(sig);
    return std::string("killed by signal SIG") + (abbrev ? abbrev : std::to_string(sig).c_str()) + " (" +
           strsignal(sig) + ")";
  }
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  return "stopped";
}

class WorkerPool {
 public:
  /// `still_to_run(i)` is asked before trial i is handed to a worker; false
  /// drops it (another run writing the same database stored it meanwhile).
  WorkerPool(int jobs, EpisodeFactory& factory, const std::vector<Trial>& trials, double budget_s,
             std::function<bool(int)> still_to_run)
      : factory_(factory), trials_(trials), budget_s_(budget_s), still_to_run_(std::move(still_to_run)) {
    const std::size_t bytes = static_cast<std::size_t>(jobs) * kStageSlotSize;
    void* mem = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    TRACER_CHECK_MSG(mem != MAP_FAILED, "mmap of worker stage slots failed: " << std::strerror(errno));
    slots_ = static_cast<char*>(mem);
    slots_bytes_ = bytes;
    std::memset(slots_, 0, bytes);
    workers_.resize(static_cast<std::size_t>(jobs));
    for (std::size_t i = 0; i < workers_.size(); ++i) workers_[i].stage_slot = slots_ + i * kStageSlotSize;
  }

  ~WorkerPool() {
    // Run returns only when every worker is idle; a busy worker here means
    // Run is unwinding (the writer failed, e.g. disk full): kill it instead
    // of waiting for its episode to finish, whose result would be lost anyway.
    for (Worker& w : workers_) {
      if (w.pid >= 0 && w.trial >= 0) ::kill(w.pid, SIGKILL);
      Stop(w);
    }
    ::munmap(slots_, slots_bytes_);
  }

  /// Runs every trial index in `queue`; `on_result` gets (trial index, record).
  void Run(std::deque<int> queue, const std::function<void(int, EpisodeRecord)>& on_result) {
    int next = -1;
    for (Worker& w : workers_)
      if (Next(queue, next)) {
        Spawn(w);
        Assign(w, next);
      }
    for (;;) {
      std::vector<pollfd> fds;
      std::vector<Worker*> owners;
      for (Worker& w : workers_)
        if (w.trial >= 0) {
          fds.push_back({w.from_child, POLLIN, 0});
          owners.push_back(&w);
        }
      if (fds.empty()) break;
      const int ready = ::poll(fds.data(), fds.size(), 500);
      if (ready < 0 && errno != EINTR) TRACER_CHECK_MSG(false, "poll failed: " << std::strerror(errno));
      for (std::size_t i = 0; i < fds.size(); ++i) {
        Worker& w = *owners[i];
        if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
          if (!Receive(w)) {
            on_result(w.trial, CrashRecord(w));
            w.trial = -1;
            if (Next(queue, next)) {
              Spawn(w);
              Assign(w, next);
            }
            continue;
          }
          if (HasMessage(w)) {
            const int trial = w.trial;
            EpisodeRecord rec = DecodeEpisode(TakeMessage(w));
            w.trial = -1;
            on_result(trial, std::move(rec));
            if (Next(queue, next)) Assign(w, next);
          }
        }
        // Watchdog: a plugin that hangs cannot check the clock itself.
        if (w.trial >= 0 && !w.killed_for_budget &&
            std::chrono::duration<double>(Clock::now() - w.started).count() > budget_s_ + kWatchdogGrace_s) {
          ::kill(w.pid, SIGKILL);
          w.killed_for_budget = true;
        }
      }
    }
  }

 private:
  void Spawn(Worker& w) {
    Stop(w);
    int down[2], up[2];
    TRACER_CHECK(::pipe2(down, O_CLOEXEC) == 0 && ::pipe2(up, O_CLOEXEC) == 0);
    const pid_t pid = ::fork();
    TRACER_CHECK_MSG(pid >= 0, "fork failed: " << std::strerror(errno));
    if (pid == 0) {
      ::close(down[1]);
      ::close(up[0]);
      WorkerMain(down[0], up[1], factory_, trials_, w.stage_slot, budget_s_);
    }
    ::close(down[0]);
    ::close(up[1]);
    w.pid = pid;
    w.to_child = down[1];
    w.from_child = up[0];
    w.inbox.clear();
  }

  void Stop(Worker& w) {
    if (w.pid < 0) return;
    const std::int32_t quit = -1;
    WriteAll(w.to_child, &quit, sizeof quit);
    ::close(w.to_child);
    ::close(w.from_child);
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    w.pid = -1;
  }

  // Pops the next trial that is still to run; false when none is left.
  bool Next(std::deque<int>& queue, int& out) {
    while (!queue.empty()) {
      const int i = queue.front();
      queue.pop_front();
      if (!still_to_run_ || still_to_run_(i)) {
        out = i;
        return true;
      }
    }
    return false;
  }

  void Assign(Worker& w, int trial) {
    w.trial = trial;
    w.started = Clock::now();
    w.killed_for_budget = false;
    w.inbox.clear();
    std::strncpy(w.stage_slot, "starting", kStageSlotSize - 1);
    const std::int32_t index = w.trial;
    WriteAll(w.to_child, &index, sizeof index);  // a dead child shows up as EOF on its pipe
  }

  // Reads what is available; false on EOF (the worker died).
  bool Receive(Worker& w) {
    char buf[1 << 16];
    const ssize_t r = ::read(w.from_child, buf, sizeof buf);
    if (r < 0 && errno == EINTR) return true;
    if (r <= 0) return false;
    w.inbox.append(buf, static_cast<std::size_t>(r));
    return true;
  }

  static bool HasMessage(const Worker& w) {
    if (w.inbox.size() < sizeof(std::uint64_t)) return false;
    std::uint64_t n = 0;
    std::memcpy(&n, w.inbox.data(), sizeof n);
    return w.inbox.size() >= sizeof n + n;
  }

  static std::string TakeMessage(Worker& w) {
    std::uint64_t n = 0;
    std::memcpy(&n, w.inbox.data(), sizeof n);
    std::string msg = w.inbox.substr(sizeof n, n);
    w.inbox.erase(0, sizeof n + n);
    return msg;
  }

  EpisodeRecord CrashRecord(Worker& w) {
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    ::close(w.to_child);
    ::close(w.from_child);
    w.pid = -1;
    const Trial& t = trials_.at(static_cast<std::size_t>(w.trial));
    EpisodeRecord rec;
    rec.seed = t.seed;
    rec.repeat_index = t.repeat;
    rec.result.outcome = EpisodeOutcome::kFailed;
    rec.wall_time_s = std::chrono::duration<double>(Clock::now() - w.started).count();
    const std::string where(w.stage_slot);
    if (w.killed_for_budget) {
      rec.status = "timeout";
      rec.result.failure_reason = "exceeded the per-episode wall-clock budget of " + std::to_string(budget_s_) +
                                  " s; worker killed while in " + where;
    } else {
      rec.status = "failed";
      rec.result.failure_reason = "worker process " + DescribeExit(status) + " while in " + where;
    }
    return rec;
  }

  EpisodeFactory& factory_;
  const std::vector<Trial>& trials_;
  double budget_s_;
  std::function<bool(int)> still_to_run_;
  std::vector<Worker> workers_;
  char* slots_ = nullptr;
  std::size_t slots_bytes_ = 0;
};

// ---- experiment rows --------------------------------------------------------

void AddParams(std::vector<ParamRecord>& out, const std::string& scope, ParamLister& lister) {
  for (const ParamEntry& e : lister.entries()) out.push_back({scope, e.path, e.value, e.unit});
}

template <class T>
void AddPluginParams(std::vector<ParamRecord>& out, const std::string& scope, PluginRegistry& registry,
                     const PluginChoice& choice) {
  registry.Resolve(choice.plugin, T::kKind, choice.path);
  LayerPtr<T> layer = registry.CreateAs<T>(choice.plugin);
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&choice.params, "", choice.pointer, &issues);
  layer->VisitParams(reader);
  ParamLister lister;
  layer->VisitParams(lister);
  AddParams(out, scope, lister);
}

ExperimentIds StoreExperiment(ResultStore& store, const ExperimentSpec& spec, PluginRegistry& registry) {
  ExperimentRecord e;
  e.name = spec.name;
  e.spec_file = spec.file;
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

  std::vector<ParamRecord> params;
  std::set<std::string> used_plugins{spec.execution.plugin};
  AddPluginParams<ExecutionLayer>(params, "execution", registry, spec.execution);
  std::vector<ConditionRecord> conditions;
  for (const ConditionSpec& c : spec.conditions) {
    conditions.push_back({c.name, c.objective.plugin, c.interaction.plugin, c.strategy.plugin, c.preference,
                          c.json.dump()});
    used_plugins.insert({c.objective.plugin, c.interaction.plugin, c.strategy.plugin});
    AddPluginParams<ObjectiveLayer>(params, "condition/" + c.name + "/objective", registry, c.objective);
    AddPluginParams<InteractionLayer>(params, "condition/" + c.name + "/interaction", registry, c.interaction);
    AddPluginParams<StrategyLayer>(params, "condition/" + c.name + "/strategy", registry, c.strategy);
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
  return store.InsertExperiment(e, plugins, conditions, contexts, params);
}

}  // namespace

RunSummary RunSweep(const ExperimentSpec& spec, PluginRegistry& registry, const RunOptions& options) {
  if (options.task_count < 1 || options.task_index < 0 || options.task_index >= options.task_count)
    throw InputError("--task-index/--task-count: expected 0 <= index < count, found " +
                     std::to_string(options.task_index) + " and " + std::to_string(options.task_count));
  std::vector<Trial> trials;
  for (const Trial& t : ExpandTrials(spec, options.conditions, options.contexts))
    if (t.index % options.task_count == options.task_index) trials.push_back(t);
  RunSummary summary;
  summary.trials = static_cast<int>(trials.size());

  if (!options.db.parent_path().empty()) fs::create_directories(options.db.parent_path());
  auto store = ResultStore::Open(options.db, ResultStore::Access::kReadWrite);
  std::optional<ExperimentIds> ids = store->FindExperiment(spec.hash);
  std::set<std::tuple<std::int64_t, std::int64_t, int>> done;
  if (ids) {
    for (const auto& k : store->CompletedEpisodes(ids->experiment_id)) done.insert(k);
    if (!done.empty() && !options.resume)
      throw InputError(options.db.string() + ": already holds experiment '" + spec.name + "' (spec " +
                       spec.hash.substr(0, 12) + ") with " + std::to_string(done.size()) +
                       " stored episodes; pass --resume to continue it, or --db to write elsewhere");
  } else {
    ids = StoreExperiment(*store, spec, registry);
  }
  summary.experiment_id = ids->experiment_id;

  std::deque<int> queue;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const Trial& t = trials[i];
    const auto key = std::make_tuple(ids->condition_id.at(spec.conditions[t.condition].name),
                                     ids->context_id.at(spec.contexts[t.context].name), t.repeat);
    if (done.count(key)) ++summary.skipped;
    else queue.push_back(static_cast<int>(i));
  }

  const RobotModel robot = RobotModel::FromUrdfFile(spec.robot);
  EpisodeFactory factory(spec, registry, robot);
  RunProgress progress;
  progress.to_run = static_cast<int>(queue.size());
  const auto start = Clock::now();

  auto trial_name = [&](const Trial& t) {
    return spec.conditions[t.condition].name + "/" + spec.contexts[t.context].name + "#" + std::to_string(t.repeat);
  };
  // Another run may be writing this database at once (docs/reliability.md):
  // a trial it stored since `done` was read is not run again.
  auto still_to_run = [&](int trial_index) {
    const Trial& t = trials.at(static_cast<std::size_t>(trial_index));
    if (!store->HasEpisode(ids->experiment_id, ids->condition_id.at(spec.conditions[t.condition].name),
                           ids->context_id.at(spec.contexts[t.context].name), t.repeat))
      return true;
    ++summary.skipped;
    --progress.to_run;
    return false;
  };

  auto on_result = [&](int trial_index, EpisodeRecord rec) {
    const Trial& t = trials.at(static_cast<std::size_t>(trial_index));
    rec.episode_id = DeterministicEpisodeId(ids->experiment_id, t.index);
    rec.experiment_id = ids->experiment_id;
    rec.condition_id = ids->condition_id.at(spec.conditions[t.condition].name);
    rec.context_id = ids->context_id.at(spec.contexts[t.context].name);
    rec.repeat_index = t.repeat;
    const auto write_start = Clock::now();
    std::int64_t written = 0;
    try {
      written = store->WriteEpisode(rec, ResultStore::IfStored::kSkip);
    } catch (const StoreError& e) {
      // The transaction rolled back: nothing of this episode is stored and
      // every episode committed before is intact.
      throw StoreError(std::string(e.what()) + "\n  while storing episode " + trial_name(t) +
                       ": nothing of it was written; the episodes stored before (" + std::to_string(summary.ran) +
                       " by this run) are intact. Fix the cause (e.g. free disk space) and rerun with --resume.");
    }
    summary.write_time_s += std::chrono::duration<double>(Clock::now() - write_start).count();
    if (written == 0) {  // another run stored it while this one ran it: identical rows, keep theirs
      ++summary.skipped;
      --progress.to_run;
      return;
    }
    summary.episode_wall_time_s += rec.wall_time_s;
    ++summary.ran;
    if (rec.status != "done") ++summary.failed;
    ++progress.finished;
    progress.failed = summary.failed;
    progress.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    progress.eta_s = progress.elapsed_s / progress.finished * (progress.to_run - progress.finished);
    progress.last = trial_name(t) + " " + ToString(rec.result.outcome) +
                    (rec.status != "done" ? " (" + rec.status + ": " + rec.result.failure_reason + ")" : "");
    if (options.on_progress) options.on_progress(progress);
  };

  if (options.jobs <= 0) {
    char slot[kStageSlotSize] = {};
    while (!queue.empty()) {
      const int i = queue.front();
      queue.pop_front();
      if (still_to_run(i))
        on_result(i, factory.Run(trials[static_cast<std::size_t>(i)], slot, options.episode_budget_s));
    }
  } else {
    // A worker that dies must not take the writer with it through SIGPIPE.
    // Restored also when the writer fails (RAII).
    struct IgnoreSigpipe {
      struct sigaction previous {};
      IgnoreSigpipe() {
        struct sigaction ignore {};
        ignore.sa_handler = SIG_IGN;
        ::sigaction(SIGPIPE, &ignore, &previous);
      }
      ~IgnoreSigpipe() { ::sigaction(SIGPIPE, &previous, nullptr); }
    } ignore_sigpipe;
    const int jobs = std::min<int>(options.jobs, std::max<int>(1, static_cast<int>(queue.size())));
    WorkerPool pool(jobs, factory, trials, options.episode_budget_s, still_to_run);
    pool.Run(queue, on_result);
  }
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace tracer

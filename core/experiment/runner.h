#pragma once
// A sweep: conditions × contexts × repeats, validated whole before the first
// episode (LoadSpec), its episodes run by the trial engine (core/trial) in
// worker processes, written by one writer, one transaction per episode.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/experiment/spec.h"
#include "core/store/result_store.h"

namespace tracer {

class PluginRegistry;

/// One episode to run.
struct Trial {
  int index = 0;           ///< position in the spec's deterministic order
  int condition = 0;       ///< index into spec.conditions
  int context = 0;         ///< index into spec.contexts
  int repeat = 0;
  std::int64_t seed = 0;   ///< EpisodeSeed(spec.seed, condition, context, repeat)
  /// PerturbationSeed(spec.seed, context, repeat): the same for every
  /// condition, so the conditions of one repeat stay paired.
  std::int64_t perturbation_seed = 0;
};

/// Every trial of the spec in order (condition-major, then context, then
/// repeat), restricted to the named conditions/contexts when given. Throws
/// InputError for a name that is not in the spec.
std::vector<Trial> ExpandTrials(const ExperimentSpec& spec, const std::vector<std::string>& conditions,
                                const std::vector<std::string>& contexts);

/// The trials of shard `task_index` of `task_count` (InShard on the trial's
/// index in the full sweep). Throws InputError for an impossible shard.
std::vector<Trial> ShardOf(std::vector<Trial> trials, int task_index, int task_count);

struct RunProgress {
  int finished = 0;        ///< episodes finished in this run
  int to_run = 0;          ///< episodes this run will run
  int failed = 0;          ///< of the finished, status != done
  double elapsed_s = 0.0;
  double eta_s = 0.0;      ///< estimate from the mean episode time so far
  std::string last;        ///< "condition/context#repeat outcome"
};

struct RunOptions {
  std::filesystem::path db;
  int jobs = 1;                 ///< worker processes; 0 = run in this process (debugging)
  bool resume = false;          ///< keep stored done episodes, rerun stored failed ones
  std::vector<std::string> conditions, contexts;  ///< subsets (empty = all)
  double episode_budget_s = 1800.0;  ///< per-episode wall-clock limit
  /// Shard contract (docs/scaling.md): run only trials whose index in the
  /// full sweep satisfies index % task_count == task_index. Seeds and episode
  /// ids never depend on the shard.
  int task_index = 0;
  int task_count = 1;
  std::function<void(const RunProgress&)> on_progress;  ///< called by the writer
  /// Around every episode's commit (ResultStore::ObserveCommits); unset: nothing.
  ResultStore::CommitObserver commit_observer;
};

struct RunSummary {
  std::int64_t experiment_id = 0;
  int trials = 0;     ///< in the (filtered) spec
  int skipped = 0;    ///< already stored (resume)
  int ran = 0;
  int failed = 0;     ///< run by this invocation with status failed or timeout
  int rerun = 0;      ///< stored failed/timed-out episodes run again (resume)
  int unfinished = 0; ///< of the trials, stored with status failed or timeout at the end
  double wall_time_s = 0.0;          ///< whole sweep
  double episode_wall_time_s = 0.0;  ///< Σ of the episodes' own wall times (all workers)
  double write_time_s = 0.0;         ///< time the writer spent in database transactions
};

/// Runs the sweep into options.db. Throws InputError when the database
/// already holds this experiment and resume is off, or on storage errors.
RunSummary RunSweep(const ExperimentSpec& spec, PluginRegistry& registry, const RunOptions& options);

/// How long a run of `episodes` episodes is expected to take on `jobs`
/// workers before it starts (the progress line's ETA takes over once
/// episodes finish). Planned at kPlanningRealTimeFactor simulated seconds
/// per wall second and worker — the nmpc closed loop's rate measured over
/// the Table I sweep on one core of the reference machine (docs/scaling.md)
/// — for an episode that walks to the goal at 0.25 m/s, and for the upper
/// bound one that runs to its timeout.
struct RunEstimate {
  std::size_t episodes = 0;
  int workers = 1;
  double typical_s = 0.0;      ///< every episode walks to the goal
  double upper_bound_s = 0.0;  ///< every episode runs to its timeout
};
inline constexpr double kPlanningRealTimeFactor = 4.5;
/// Above this typical duration `tracer run` prints the estimate before it
/// starts (and --dry-run always does).
inline constexpr double kLongRunNotice_s = 600.0;
RunEstimate EstimateRun(const ExperimentSpec& spec, std::size_t episodes, int jobs);
/// "400 episodes on 2 workers: about 0:06:10 (at most 0:14:49 if every
/// episode runs to its timeout)".
std::string FormatRunEstimate(const RunEstimate& e);

/// What `tracer run` prints: the trial list of --dry-run, one progress line,
/// and the run's summary (with the wall-clock split when episodes ran).
/// With an estimate, the list's first line ends with it ("…; 400 episodes on
/// 2 workers: about …"); the table below is unchanged, one trial per line
/// after two header lines, for scripts that read it.
std::string FormatTrialList(const ExperimentSpec& spec, const std::vector<Trial>& trials,
                            const RunEstimate* estimate = nullptr);
std::string FormatProgress(const RunProgress& p);
std::string FormatRunSummary(const ExperimentSpec& spec, const RunOptions& options, const RunSummary& s);

/// The fixed constants in force for a spec, as stored in experiment.constants_json.
std::string ConstantsJson(const ExperimentSpec& spec);

}  // namespace tracer

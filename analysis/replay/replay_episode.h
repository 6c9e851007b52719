#pragma once
// A stored episode made into a replay page (docs/replay.md): its frames are
// re-simulated, not stored. The episode's experiment spec is loaded again
// (the file the run recorded, or another given), must have the identity
// hash stored with the run — same spec text, same input files, same
// plugins — and the trial is run again in this process with the stored
// seed, a StepObserver taking a frame every 20 ms of simulated time (50 Hz).
// The re-simulated decisions are compared with the stored ones; any
// difference is an error, so a page never shows another episode than the
// database's. Why re-simulate: a frame is ~0.5 kB (pose, 12 joints, four
// feet with forces), 50 Hz over a 20 s episode ~0.5 MB per episode, which
// every sweep would pay for a replay few episodes need; the episode engine
// is deterministic (docs/reliability.md), so the frames are recoverable.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/replay/replay_data.h"
#include "analysis/commands.h"
#include "analysis/report/report.h"

namespace tracer {
class PluginRegistry;
class ResultStore;
}  // namespace tracer

namespace tracer::analysis {

/// How the re-simulation matched the stored episode.
struct ReplayCheck {
  int decisions = 0;                 ///< compared (all of them)
  double max_theta_difference = 0.0;  ///< over every component of Θ of every decision
  double max_base_difference_m = 0.0; ///< over the base (x, y) at the end of every decision
};

struct EpisodeReplay {
  ReplayData data;
  ReplayCheck check;
};

/// How a replay finds the run's spec and how long it may take.
struct ReplayOptions {
  /// The experiment's spec; empty: where the run found it (its absolute
  /// path, recorded since schema 8), else the path as the run was given it.
  std::optional<std::filesystem::path> spec;
  /// The watchdog, as `tracer run --episode-budget-s`: a re-simulation
  /// running longer (a hung layer) is killed and reported.
  double episode_budget_s = 1800.0;
};

/// Re-simulates stored episode `episode_id` of `store` (labelled `db_label`
/// in messages) in a worker process with the run's crash isolation and
/// watchdog. The plugins are the files the run loaded when they are still
/// there unchanged, else those the search path finds. Throws InputError
/// when the episode does not exist, the spec cannot be found or its
/// identity differs from the stored one (naming both hashes), the
/// re-simulation crashes or hangs (naming the episode and the reason), or
/// its decisions differ from the stored ones (naming the first decision
/// that differs).
EpisodeReplay ReplayStoredEpisode(ResultStore& store, const std::string& db_label, std::int64_t episode_id,
                                  const ReplayOptions& options, PluginRegistry& registry);

/// The replays `tracer report all` links: for the first context of
/// experiment `experiment_id`, each condition's first stored episode,
/// written under out_dir/replay/. An episode that cannot be replayed (it
/// was stored failed or timed out, its re-simulation crashed, hung or
/// differs) gets a link whose `missing` says why; the others are written.
/// When the experiment cannot be re-simulated at all (spec moved or
/// changed): no links, and the reason in `why_not`.
std::vector<ReplayLink> WriteReportReplays(ResultStore& store, const std::string& db_label,
                                           std::int64_t experiment_id, const std::filesystem::path& out_dir,
                                           const ReplayOptions& options, PluginRegistry& registry,
                                           std::string* why_not);

/// `tracer report all`: the replays (WriteReportReplays) and then the
/// report (WriteFullReport) linking them, into `out_dir` (empty: the
/// default report folder of the experiment).
WrittenReport WriteFullReportWithReplays(ResultStore& store, const ExperimentSelector& selector,
                                         const std::filesystem::path& out_dir, const std::string& database_label,
                                         const ReplayOptions& options, PluginRegistry& registry);

}  // namespace tracer::analysis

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
#include "analysis/report.h"

namespace tracer {
class PluginRegistry;
class ResultStore;
}  // namespace tracer

namespace tracer::analysis {

/// How the re-simulation matched the stored episode.
struct ReplayCheck {
  int decisions = 0;                 ///< compared (all of them)
  double max_theta_difference = 0.0;  ///< over v_x, ω_z, h_body of every decision
  double max_base_difference_m = 0.0; ///< over the base (x, y) at the end of every decision
};

struct EpisodeReplay {
  ReplayData data;
  ReplayCheck check;
};

/// The mesh files `urdf_text` (read from `urdf_file`) names that can be
/// found, keyed as written, holding their bytes: a relative filename next to
/// the URDF; package://<pkg>/<path> as <path> under the URDF's folder or
/// under any folder above it named <pkg> (the usual <pkg>/urdf/robot.urdf
/// layout). The physics ignores meshes; the page draws the found ones and
/// the collision shapes of the rest.
std::map<std::string, std::string> ResolveMeshFiles(const std::string& urdf_text,
                                                    const std::filesystem::path& urdf_file);

/// Re-simulates stored episode `episode_id` of `store` (labelled `db_label`
/// in messages). `spec`: the experiment's spec file; empty = the path the
/// run recorded (relative to the working directory, as it was given).
/// Throws InputError when the episode does not exist, the spec cannot be
/// found or its identity differs from the stored one (naming both hashes),
/// or the re-simulated decisions differ from the stored ones (naming the
/// first decision that differs).
EpisodeReplay ReplayStoredEpisode(ResultStore& store, const std::string& db_label, std::int64_t episode_id,
                                  const std::optional<std::filesystem::path>& spec, PluginRegistry& registry);

/// The replays `tracer report all` links: for the first context of
/// experiment `experiment_id`, each condition's first stored episode,
/// written under out_dir/replay/. Returns the links and, when the
/// experiment cannot be re-simulated (spec moved or changed), no links and
/// the reason in `why_not`.
std::vector<ReplayLink> WriteReportReplays(ResultStore& store, const std::string& db_label,
                                           std::int64_t experiment_id, const std::filesystem::path& out_dir,
                                           PluginRegistry& registry, std::string* why_not);

/// `tracer report all`: the replays (WriteReportReplays) and then the
/// report (WriteFullReport) linking them, into `out_dir` (empty: the
/// default report folder of the experiment).
WrittenReport WriteFullReportWithReplays(ResultStore& store, const ExperimentSelector& selector,
                                         const std::filesystem::path& out_dir, const std::string& database_label,
                                         PluginRegistry& registry);

}  // namespace tracer::analysis

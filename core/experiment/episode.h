#pragma once
// One episode of the decision loop (docs/architecture.md, "Call order"):
// Objective once, then every Δt_HL Interaction -> Strategy, and Execution at
// every physics step, with the paper's costs metered per decision. Layer
// failures are caught and returned as a failed episode, never thrown.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "core/experiment/metrics.h"
#include "core/experiment/spec.h"
#include "core/layers/layer.h"
#include "core/model/robot_model.h"
#include "core/store/result_store.h"

namespace tracer {

/// Observation layout of o_t.height_scan_m: terrain height minus the height
/// under the base, at points of a grid in the yaw-aligned body frame
/// (x forward, y left), x in kScanX, y in kScanY, x running fastest.
inline constexpr std::array<double, 3> kScanX_m = {0.15, 0.35, 0.55};
inline constexpr std::array<double, 3> kScanY_m = {-0.15, 0.0, 0.15};

inline constexpr std::size_t kStageSlotSize = 64;

/// The four layer instances of one condition.
struct EpisodeLayers {
  ObjectiveLayer* objective = nullptr;
  InteractionLayer* interaction = nullptr;
  StrategyLayer* strategy = nullptr;
  ExecutionLayer* execution = nullptr;
};

struct EpisodeInputs {
  const RobotModel* robot = nullptr;
  TerrainContext context;
  TaskSpec task;
  TimingSpec timing;
  MetricConstants metrics;
  Preference preference = Preference::Balanced();
  std::uint64_t seed = 0;
  double wall_budget_s = 1800.0;  ///< wall-clock limit; exceeded -> status "timeout"
  /// Optional buffer of kStageSlotSize bytes that always holds the name of the
  /// code running now ("strategy layer", "simulation", ...), so a parent
  /// process can say which layer a crashed worker was in.
  char* stage_slot = nullptr;
};

/// Runs one episode. Returns the record without database ids. The layers
/// must be configured (VisitParams + Configure); Reset is called here.
EpisodeRecord RunEpisode(const EpisodeInputs& in, const EpisodeLayers& layers);

/// Deterministic per-episode seed from (experiment seed, condition, context,
/// repeat) only, so shards and worker counts never change it. 63 bits.
std::int64_t EpisodeSeed(std::int64_t experiment_seed, const std::string& condition, const std::string& context,
                         int repeat);

}  // namespace tracer

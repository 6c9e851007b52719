#pragma once
// What one episode leaves behind: the domain records of the trial engine.
// The store (core/store) maps them to rows; the worker pool sends them
// through pipes (record_codec.h); nothing here knows SQL or processes.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/layers/messages.h"

namespace tracer {

/// Whether an episode's numbers are a result. kDone: the episode ran to one
/// of its ends (goal, fall, timeout of the task) and every number is real.
/// kFailed: a layer threw, the simulation blew up or the worker died.
/// kTimeout: the per-episode wall-clock budget ran out (a hang).
enum class EpisodeStatus { kDone, kFailed, kTimeout };
const char* ToString(EpisodeStatus s);
/// Inverse of ToString; throws InvariantError for any other text.
EpisodeStatus ParseEpisodeStatus(const std::string& text);

/// o_t as stored (decision_response.o_json, docs/schema.md): every field but
/// previous_action, which is the previous decision's Θ. Non-finite numbers
/// are written as null and read back as NaN.
std::string ObservationToJson(const Observation& o);
/// Throws InputError naming `where` when the text is not such an object.
Observation ObservationFromJson(const std::string& text, const std::string& where);

/// One decision step's row.
/// A signal a layer emitted during one decision (Layer::EmitSignal).
struct DecisionSignal {
  std::string layer;  ///< objective | interaction | strategy | execution
  std::string name;
  double value = 0.0;
};

struct DecisionRecord {
  int step = 0;
  double t_s = 0.0;
  std::array<double, 3> beta{};
  StrategyAction theta;
  DecisionCosts costs;
  double base_x_m = 0.0, base_y_m = 0.0, base_yaw_rad = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, goal_distance_m = 0.0;
  Response response;                             ///< r_t, what the interval's physics showed
  std::optional<ResponsePrediction> prediction;  ///< r̂_t and σ, when the Interaction layer predicts
  std::optional<double> response_error;          ///< ResponseError(*prediction, response)
  std::vector<double> z;                         ///< z_t of the Interaction layer
  /// o_t as the Strategy and Interaction layers saw it (goal, velocities,
  /// attitude, height, scan; previous_action is the previous row's Θ).
  Observation observation;
  std::vector<DecisionSignal> signals;  ///< what the layers emitted for this decision
};

/// A named per-episode figure (long key/value rows: what varies by run).
struct MetricRecord {
  std::string name;
  double value = 0.0;
  std::string unit;
};

/// A finished episode and all its rows, written in one transaction.
struct EpisodeRecord {
  /// 0 = let SQLite choose; the runner sets a deterministic id (see
  /// DeterministicEpisodeId) so parallel runs give identical rows.
  std::int64_t episode_id = 0;
  std::int64_t experiment_id = 0, condition_id = 0, context_id = 0;
  int repeat_index = 0;
  std::int64_t seed = 0;
  std::int64_t perturbation_seed = 0;  ///< PerturbationSeed(experiment seed, context, repeat)
  EpisodeStatus status = EpisodeStatus::kDone;
  EpisodeResult result;
  double wall_time_s = 0.0;
  std::vector<DecisionRecord> decisions;
  std::vector<SolveRecord> solves;
  std::vector<MetricRecord> metrics;

  bool done() const { return status == EpisodeStatus::kDone; }
  /// Marks the record failed (or timed out) with its reason.
  void Fail(EpisodeStatus why_status, const std::string& reason);
};

/// One ARS iteration of `tracer train`: a row of the training curve.
struct TrainingIterationRecord {
  int iteration = 0;
  double mean_return = 0, max_return = 0, min_return = 0;
  int episodes = 0, falls = 0, failures = 0;  ///< failures: rollouts whose status is not done
  double step_norm = 0, wall_time_s = 0;
};

/// One training rollout (an episode of a perturbed policy), kept so that
/// every failure has its reason on record.
struct TrainingRolloutRecord {
  int rollout = 0;     ///< index in the iteration's population
  int direction = 0;   ///< ARS direction k
  int sign = 0;        ///< +1 or -1
  std::string context;
  std::array<double, 3> beta{};
  std::int64_t seed = 0;
  EpisodeStatus status = EpisodeStatus::kDone;
  EpisodeOutcome outcome = EpisodeOutcome::kTimeout;
  double episode_return = 0.0;  ///< the score ARS used
  int n_decisions = 0;
  std::string failure_reason;
};

/// experiment_id * 10^7 + trial_index + 1: the same trial of the same
/// experiment always gets the same episode_id, whatever order episodes finish in.
inline std::int64_t DeterministicEpisodeId(std::int64_t experiment_id, int trial_index) {
  return experiment_id * 10'000'000 + trial_index + 1;
}

}  // namespace tracer

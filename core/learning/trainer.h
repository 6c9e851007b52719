#pragma once
// `tracer train`: trains the β-conditioned π_HL with ARS (ars.h) on the
// spec's training contexts, with β drawn over the simplex (including the
// four anchors) per episode and the paper's reward r_t = −β·C − C_aux
// (episode score: TrainingOptions::objective). The training spec names its
// four layers like a condition does; the Strategy must be trainable
// (trainable_strategy.h) and the drawn β reaches it as the preference η
// through the spec's Objective (e.g. one that returns β = η). Rollouts run
// through the trial engine (core/trial) in worker processes; every
// iteration is a checkpoint (policy file + state), resumable, a row of the
// training curve and one row per rollout in SQLite. docs/training.md
// explains the choices.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/common/param.h"
#include "core/experiment/spec.h"
#include "core/learning/policy_network.h"
#include "core/records/records.h"

namespace tracer {
class PluginRegistry;
}

namespace tracer::learning {

/// The spec's "training" object.
struct TrainingOptions {
  std::int64_t iterations = 30;
  std::int64_t directions = 8;
  std::int64_t top_directions = 4;
  std::int64_t episodes_per_direction = 2;  ///< rollouts per ± evaluation (common random numbers)
  double step_size = 0.02;
  double noise = 0.03;
  std::int64_t hidden_width = 0;            ///< one tanh hidden layer of this width; 0 = linear policy
  std::int64_t seed = 1;
  std::string output = "policies/go2_hl.json";  ///< relative to the spec
  /// What ARS maximises per episode (docs/training.md, "Training objective"):
  /// "mean_cost": −N_max β·C̄ − Σ_t C_aux,t — the β-weighted costs averaged
  ///   over the episode's decisions exactly as the paper's C̄_i and held at
  ///   that rate over the full horizon (N_max = ⌈timeout / Δt_HL⌉ decisions),
  ///   the β-independent task terms (fall, timeout, goal, torque limits) summed;
  /// "sum": Σ_t r_t, the plain undiscounted return.
  std::string objective = "mean_cost";
  /// The components of Θ the policy outputs (policy::ActionSpace::Named):
  /// "paper" = [v_x, ω_z, h_body]; "gait" adds swing apex, gait period and
  /// duty factor; "residual" outputs the six as a bounded correction around
  /// the steered command in `nominal` (policy::ResidualForm).
  std::string action = "paper";
  /// A constant command file (relative to the spec; e.g. the best steered
  /// constant baseline): the nominal of the residual action. Required by, and
  /// only allowed with, action "residual".
  std::string nominal;
  /// ω_z's half width in the residual action (rad/s): how far the policy may
  /// turn beyond the heading term; 0 leaves steering to the heading term.
  double residual_yaw_half_width_radps = 0.15;
  void VisitParams(ParamVisitor& v);
};

/// Validates spec.effective["training"]; throws ValidationError.
TrainingOptions ParseTrainingOptions(const ExperimentSpec& spec);

/// The action space `options` ask for; "residual" reads its nominal command
/// file (relative to the spec), a bad one an InputError naming it.
policy::ActionSpace TrainedActionSpace(const ExperimentSpec& spec, const TrainingOptions& options);

struct TrainProgress {
  int iteration = 0, iterations = 0;
  double mean_return = 0, max_return = 0;
  int falls = 0, failures = 0, episodes = 0;
  double elapsed_s = 0, eta_s = 0;
};

struct TrainRunOptions {
  std::filesystem::path db;              ///< training curve database
  std::filesystem::path checkpoint_dir;  ///< checkpoint.json lives here
  int jobs = 1;
  bool resume = false;
  double episode_budget_s = 1800.0;
  std::function<void(const TrainProgress&)> on_progress;
  /// Sharded population evaluation (EvaluateShard / GatherShards): this
  /// invocation's task, the number of tasks, and where shard results go.
  int task_index = 0, task_count = 1;
  std::filesystem::path shard_dir;
};

struct TrainSummary {
  int iterations_done = 0;
  std::filesystem::path policy_file;
  double wall_time_s = 0;
};

/// The score ARS maximises for one episode under `objective` (see
/// TrainingOptions::objective); `horizon_decisions` is N_max. Exposed for tests.
double EpisodeScore(const std::vector<DecisionRecord>& decisions, const std::array<double, 3>& beta,
                    const std::string& objective, double horizon_decisions);

TrainSummary Train(const ExperimentSpec& spec, const TrainingOptions& options, PluginRegistry& registry,
                   const TrainRunOptions& run);

/// Sharded ARS (docs/scaling.md): one iteration's population of rollouts is
/// evaluated by `run.task_count` independent tasks (any machines sharing the
/// checkpoint folder), then gathered into the update. EvaluateShard runs the
/// rollouts with index % task_count == task_index of the iteration that
/// follows the checkpoint (iteration 0 without one) and writes their results
/// to run.shard_dir; nothing else changes. GatherShards reads every task's
/// file for that iteration, refuses missing, foreign or duplicated results,
/// and applies the update exactly as Train does (same policy, bit for bit),
/// writing the curve row and the checkpoint. Both return at once when the
/// checkpoint already has training.iterations iterations.
TrainSummary EvaluateShard(const ExperimentSpec& spec, const TrainingOptions& options, PluginRegistry& registry,
                           const TrainRunOptions& run);
TrainSummary GatherShards(const ExperimentSpec& spec, const TrainingOptions& options, PluginRegistry& registry,
                          const TrainRunOptions& run);

}  // namespace tracer::learning

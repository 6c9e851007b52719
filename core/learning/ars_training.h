#pragma once
// The state machine of one ARS training run (internal to tracer_training),
// shared by `tracer train` in one process and by its sharded form
// (--task-index / --gather): the checkpoint, the plan of an iteration (all
// drawn from (seed, iteration)), the update, the curve and rollout rows.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/learning/rollouts.h"
#include "core/learning/trainer.h"
#include "core/model/robot_model.h"
#include "core/store/result_store.h"

namespace tracer::learning {

// The trainer's state between iterations: what checkpoint.json holds.
struct TrainerState {
  policy::PolicyNetwork net;
  RunningStats stats;
  int iterations_done = 0;
  double previous_wall_s = 0.0;
};

// One ARS iteration's rollouts, all derived from (seed, iteration).
struct IterationPlan {
  int iteration = 0;
  ArsBatch batch;
  std::vector<policy::PolicyNetwork> nets;  ///< [θ, θ+νδ_0, θ−νδ_0, θ+νδ_1, ...]
  std::vector<Rollout> rollouts;
};

class ArsTraining {
 public:
  /// Builds the training spec's Strategy once to check that it is trainable
  /// and to get the untrained network. Throws InputError otherwise.
  ArsTraining(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry, const TrainRunOptions& run);

  const std::string& run_key() const { return run_key_; }

  /// A fresh state, or the checkpoint's when `from_checkpoint` and one exists.
  TrainerState LoadState(bool from_checkpoint) const;

  /// Everything random in iteration `it` derives from (seed, it): a resumed
  /// run redoes exactly the iteration it was killed in, and every shard of
  /// a sharded iteration draws the same rollouts.
  IterationPlan Plan(TrainerState& st) const;

  /// Runs the rollouts of `plan` with indices `which`, `run.jobs` workers.
  std::vector<RolloutResult> Evaluate(const IterationPlan& plan, const std::vector<std::size_t>& which);

  /// The ARS update from every rollout's result, then the curve and rollout
  /// rows and the checkpoint (policy with the statistics it will be used
  /// with, and the trainer state, each written atomically).
  TrainingIterationRecord Apply(TrainerState& st, const IterationPlan& plan, std::vector<RolloutResult> results,
                                double iteration_wall_s, double invocation_wall_s);

  void Report(const TrainingIterationRecord& rec, int first_iteration, double elapsed_s) const;

  std::filesystem::path ShardFile(int iteration, int task_index) const;
  int num_features() const { return untrained_.num_inputs(); }

 private:
  ResultStore& Store();
  std::int64_t RunId();

  const ExperimentSpec& spec_;
  const TrainingOptions& o_;
  const TrainRunOptions& run_;
  PluginRegistry& registry_;
  const RobotModel robot_;
  const ArsOptions ars_;
  policy::PolicyNetwork untrained_;
  RolloutSetting rollouts_;
  std::string run_key_;
  std::string nominal_sha256_;  ///< of the residual nominal, read once (empty without one)
  std::filesystem::path checkpoint_;
  std::unique_ptr<ResultStore> store_;
  std::int64_t run_id_ = -1;
};


}  // namespace tracer::learning

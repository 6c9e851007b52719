#pragma once
// `tracer train`: trains the β-conditioned π_HL with ARS (ars.h) on the
// spec's training contexts, with β drawn over the simplex (including the
// four anchors) per episode and the paper's reward r_t = −β·C − C_aux summed
// over the episode. Rollouts run in worker processes; every iteration is a
// checkpoint (policy file + state), resumable, and a row of the training
// curve in SQLite. docs/training.md explains the choices.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/common/param.h"
#include "core/experiment/spec.h"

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
  void VisitParams(ParamVisitor& v);
};

/// Validates spec.effective["training"]; throws ValidationError.
TrainingOptions ParseTrainingOptions(const ExperimentSpec& spec);

struct TrainProgress {
  int iteration = 0, iterations = 0;
  double mean_return = 0, max_return = 0;
  int falls = 0, episodes = 0;
  double elapsed_s = 0, eta_s = 0;
};

struct TrainRunOptions {
  std::filesystem::path db;              ///< training curve database
  std::filesystem::path checkpoint_dir;  ///< checkpoint.json lives here
  int jobs = 1;
  bool resume = false;
  double episode_budget_s = 1800.0;
  std::function<void(const TrainProgress&)> on_progress;
};

struct TrainSummary {
  int iterations_done = 0;
  std::filesystem::path policy_file;
  double wall_time_s = 0;
};

TrainSummary Train(const ExperimentSpec& spec, const TrainingOptions& options, PluginRegistry& registry,
                   const TrainRunOptions& run);

}  // namespace tracer::learning

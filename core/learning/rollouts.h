#pragma once
// Training rollouts (internal to tracer_training): one ARS iteration's
// population of episodes, each a perturbed policy on a training context
// with a drawn β, run through the trial engine (core/trial) with the
// training spec's four layers. The Strategy must be trainable
// (trainable_strategy.h): a trial hook gives it its network before the
// episode and takes the feature statistics after.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/experiment/spec.h"
#include "core/learning/ars.h"
#include "core/learning/policy_network.h"
#include "core/model/portable_random.h"
#include "core/records/records.h"
#include "core/trial/trial.h"

namespace tracer::learning {

struct Rollout {
  int direction = 0;  ///< ARS direction k
  int sign = 0;       ///< +1, -1
  int context = 0;    ///< index into the spec's contexts
  std::array<double, 3> beta{};
  std::uint64_t seed = 0;
};

struct RolloutResult {
  double episode_return = 0;
  int fell = 0, failed = 0;
  RunningStats stats;
  TrainingRolloutRecord record;  ///< what the training tables keep
};

/// β over the simplex: the four anchors in turn for half the episodes,
/// uniform on the simplex (Dirichlet(1,1,1)) for the other half.
std::array<double, 3> DrawBeta(SplitMix64& rng, int episode);

/// Everything the rollouts of one training run share.
struct RolloutSetting {
  const ExperimentSpec* spec = nullptr;
  TrialSetting trial;           ///< robot, task, timing, metrics, budget
  std::string objective;        ///< TrainingOptions::objective
  int num_features = 0;         ///< of the networks (for empty statistics)
};

/// Runs rollouts[i] for every i in `which` with net_of(rollout) in `jobs`
/// worker processes; results in the order of `which`. A rollout whose
/// episode failed (or whose worker crashed) scores −fall_penalty and keeps
/// its reason in its record.
std::vector<RolloutResult> EvaluateRollouts(PluginRegistry& registry, const RolloutSetting& setting,
                                            const std::vector<policy::PolicyNetwork>& nets,
                                            const std::vector<Rollout>& rollouts, const std::vector<std::size_t>& which,
                                            int jobs);

nlohmann::json StatsJson(const RunningStats& s);
/// Throws json::exception on a missing or mistyped field, InputError on a
/// vector of the wrong length (`file` names where it came from).
RunningStats StatsFromJson(const nlohmann::json& j, int num_features, const std::string& file);

/// A rollout result as a shard file row, and back.
nlohmann::json RolloutResultJson(std::size_t index, const RolloutResult& r);
RolloutResult RolloutResultFromJson(const nlohmann::json& row, int num_features, const std::string& file);

}  // namespace tracer::learning

#pragma once
// What makes a Strategy plugin trainable by `tracer train`: its behaviour is
// a PolicyNetwork that the trainer can replace. The trainer builds the
// training spec's Strategy like any layer (with LayerConfig::training set),
// casts it to TrainableStrategy, and before every rollout hands it the
// perturbed network; after the rollout it takes the statistics of the
// features the network saw (ARS V2 normalises observations with them).
//
// Contract: outside training, a trainable Strategy reads its trained network
// from its `file` parameter (a policy file, policy_network.h); with
// LayerConfig::training it may be configured without one. The Fixed
// baseline relies on the `file` parameter (core/experiment/fixed_baseline.h).

#include <vector>

#include "core/learning/ars.h"
#include "core/learning/policy_network.h"

namespace tracer::learning {

class TrainableStrategy {
 public:
  virtual ~TrainableStrategy() = default;
  /// A network of this Strategy's architecture with every weight zero (its
  /// output is the middle of its action bounds), `hidden` tanh layers wide,
  /// reading the z of `interaction` (z_dim 0: none), outputting `action`.
  virtual policy::PolicyNetwork UntrainedNetwork(const std::vector<int>& hidden,
                                                 const policy::InteractionInput& interaction,
                                                 const policy::ActionSpace& action) const = 0;
  /// Acts with `net` from now on.
  virtual void UseNetwork(const policy::PolicyNetwork& net) = 0;
  /// Statistics of the feature vectors computed since the last call.
  virtual RunningStats TakeFeatureStats() = 0;
};

}  // namespace tracer::learning

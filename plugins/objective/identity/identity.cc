// Objective plugin `identity`: β = η, the condition's physical preference
// used unchanged as the policy's conditioning — the naive calibration the
// paper warns about (η and β need not mean the same thing) and the way
// `tracer train` reaches the policy with the β it draws for each rollout.

#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class IdentityObjective final : public ObjectiveLayer {
 private:
  Conditioning DoSelect(const Task&, const Preference& eta, const ContextFeatures&) override {
    return Conditioning(eta.weights());
  }
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::IdentityObjective, "identity", "1.0.0")

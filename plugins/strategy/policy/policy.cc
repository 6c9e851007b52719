// Strategy plugin `policy`: the learned, β-conditioned high-level policy
// π_HL(o, g, β, z_int) → Θ (paper III-B), read from a policy file
// (policy_network.h) that declares which components of Θ it outputs: the
// paper's [v_x, ω_z, h_body] or those and the gait variables of Eq. (1). A pure function of its inputs: no state
// carries between calls except what the observation holds (Θ_{t−1}).
// Trainable by `tracer train` (core/learning/trainable_strategy.h).

#include "core/common/error.h"
#include "core/learning/trainable_strategy.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class PolicyStrategy final : public StrategyLayer, public learning::TrainableStrategy {
 public:
  policy::PolicyNetwork UntrainedNetwork(const std::vector<int>& hidden, const policy::InteractionInput& interaction,
                                         const policy::ActionSpace& action) const override {
    return policy::PolicyNetwork(hidden, action, interaction);
  }
  void UseNetwork(const policy::PolicyNetwork& net) override {
    network_ = std::make_unique<policy::PolicyNetwork>(net);
    if (stats_.mean.size() != net.num_inputs()) stats_ = learning::RunningStats(net.num_inputs());
  }
  learning::RunningStats TakeFeatureStats() override {
    learning::RunningStats out = std::move(stats_);
    stats_ = learning::RunningStats(network_ ? network_->num_inputs() : policy::kNumFeatures);
    return out;
  }

 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "file", .unit = "",
             .description = "policy file (JSON), relative to the spec; required except in a training spec",
             .file = true},
            file_, {});
  }
  void DoConfigure(const LayerConfig& config) override {
    if (file_.empty()) {
      if (config.training) return;  // the trainer hands over the network
      throw InputError("policy: the `file` parameter is required (a policy file written by `tracer train`)");
    }
    network_ = std::make_unique<policy::PolicyNetwork>(policy::PolicyNetwork::FromFile(config.ResolveFile(file_)));
    stats_ = learning::RunningStats(network_->num_inputs());
  }
  std::vector<ThetaBound> DoThetaBounds() const override {
    return network_ ? network_->ThetaBounds() : std::vector<ThetaBound>{};
  }
  std::string DoInteractionProblem(const InteractionLatent& z) const override {
    return network_ ? policy::InteractionMismatch(network_->interaction(), z) : std::string();
  }
  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning& beta,
                       const InteractionLatent& z) override {
    if (!network_) throw InputError("policy: Act called before a network was given (file or trainer)");
    const Eigen::VectorXd f = network_->FeaturesFor(o, beta, z);
    stats_.Add(f);
    return network_->Act(f);
  }

  std::string file_;
  std::unique_ptr<policy::PolicyNetwork> network_;
  learning::RunningStats stats_{policy::kNumFeatures};
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::PolicyStrategy, "policy", "1.1.0")

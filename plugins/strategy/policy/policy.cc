// Strategy plugin `policy`: the learned, β-conditioned high-level policy
// π_HL(o, g, β, z_int) → Θ = [v_x, ω_z, h_body] (paper III-B), read from a
// policy file (policy_network.h). A pure function of its inputs: no state
// carries between calls except what the observation holds (Θ_{t−1}).
// Trainable by `tracer train` (core/learning/trainable_strategy.h).

#include "core/common/error.h"
#include "core/learning/trainable_strategy.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class PolicyStrategy final : public StrategyLayer, public learning::TrainableStrategy {
 public:
  policy::PolicyNetwork UntrainedNetwork(const std::vector<int>& hidden) const override {
    return policy::PolicyNetwork(hidden, policy::ActionBounds{});
  }
  void UseNetwork(const policy::PolicyNetwork& net) override {
    network_ = std::make_unique<policy::PolicyNetwork>(net);
  }
  learning::RunningStats TakeFeatureStats() override {
    learning::RunningStats out = std::move(stats_);
    stats_ = learning::RunningStats(policy::kNumFeatures);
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
    const std::filesystem::path path = std::filesystem::path(file_).is_absolute() ? std::filesystem::path(file_)
                                                                                  : config.spec_dir / file_;
    network_ = std::make_unique<policy::PolicyNetwork>(policy::PolicyNetwork::FromFile(path));
  }
  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning& beta,
                       const InteractionLatent&) override {
    if (!network_) throw InputError("policy: Act called before a network was given (file or trainer)");
    const Eigen::VectorXd f = policy::Features(o, beta);
    stats_.Add(f);
    return network_->Act(f);
  }

  std::string file_;
  std::unique_ptr<policy::PolicyNetwork> network_;
  learning::RunningStats stats_{policy::kNumFeatures};
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::PolicyStrategy, "policy", "1.1.0")

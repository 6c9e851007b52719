// Strategy plugin `fault_strategy`: an injected Strategy fault, for
// validating the interventional diagnosis (docs/analysis.md). It runs a
// trained policy file as the `policy` Strategy does, but wrongly:
//
//   ignore_beta  the policy is always given β_bal, whatever β the Objective
//                chose: the Strategy ignores its conditioning.
//   freeze       the first decision's Θ is held for the whole episode: the
//                Strategy stops adapting (steering included).
//
// The Objective, the Interaction layer and the Execution are untouched, so a
// preference lost under this plugin is lost at the Strategy.

#include <memory>
#include <optional>
#include <string>

#include "core/common/error.h"
#include "core/learning/policy_network.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class FaultStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "file", .unit = "", .description = "policy file (JSON, `tracer train`), relative to the spec",
             .required = true, .file = true},
            file_, {});
    v.Visit({.name = "mode",
             .description = "ignore_beta: the policy is given β_bal whatever β; freeze: the first Θ is held"},
            mode_, {"ignore_beta", "freeze"});
  }
  void DoConfigure(const LayerConfig& config) override {
    network_ = std::make_unique<policy::PolicyNetwork>(policy::PolicyNetwork::FromFile(config.ResolveFile(file_)));
  }
  void DoReset(const EpisodeSetup&) override { frozen_.reset(); }
  std::vector<ThetaBound> DoThetaBounds() const override { return network_->ThetaBounds(); }
  std::string DoInteractionProblem(const InteractionLatent& z) const override {
    return policy::InteractionMismatch(network_->interaction(), z);
  }
  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning& beta,
                       const InteractionLatent& z) override {
    if (mode_ == "freeze" && frozen_) return *frozen_;
    const Conditioning given = mode_ == "ignore_beta" ? Conditioning::Balanced() : beta;
    const StrategyAction a = network_->Act(network_->FeaturesFor(o, given, z));
    if (mode_ == "freeze") frozen_ = a;
    return a;
  }

  std::string file_;
  std::string mode_ = "ignore_beta";
  std::unique_ptr<policy::PolicyNetwork> network_;
  std::optional<StrategyAction> frozen_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::FaultStrategy, "fault_strategy", "1.0.0")

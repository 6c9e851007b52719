// Strategy plugin `policy`: the learned, β-conditioned high-level policy
// π_HL(o, g, β, z_int) → Θ = [v_x, ω_z, h_body] (paper III-B), read from a
// policy file (policy_network.h). A pure function of its inputs: no state
// carries between calls except what the observation holds (Θ_{t−1}).

#include "core/common/error.h"
#include "core/plugin/plugin_abi.h"
#include "core/learning/policy_network.h"

namespace tracer::plugins {

class PolicyStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "file", .unit = "", .description = "policy file (JSON), relative to the spec",
             .required = true},
            file_, {});
  }
  void DoConfigure(const LayerConfig& config) override {
    const std::filesystem::path path = std::filesystem::path(file_).is_absolute() ? std::filesystem::path(file_)
                                                                                  : config.spec_dir / file_;
    network_ = std::make_unique<policy::PolicyNetwork>(policy::PolicyNetwork::FromFile(path));
  }
  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning& beta,
                       const InteractionLatent&) override {
    if (!network_) throw InputError("policy: Act called before Configure");
    return network_->Act(policy::Features(o, beta));
  }

  std::string file_;
  std::unique_ptr<policy::PolicyNetwork> network_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::PolicyStrategy, "policy", "1.0.0")

// Strategy plugin `constant`: Θ from parameters, ignoring the observation and
// β. With Θ set to the mean Balanced command over the training contexts it
// is the paper's Fixed baseline (IV-A). Its parameters are the components of
// Θ (core/layers/theta.h), each with the range every Execution accepts; the
// optional ones are left to the Execution when not set.

#include <string>

#include "core/plugin/plugin_abi.h"
#include "core/layers/constant_command.h"

namespace tracer::plugins {

class ConstantStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    VisitThetaParams(v, theta_);
    v.Visit({.name = "file", .unit = "",
             .description = "JSON with a value for each required component of Θ and optionally the optional ones "
                            "(e.g. `tracer baseline fixed`); its values replace those parameters",
             .file = true},
            file_, {});
  }

  void DoConfigure(const LayerConfig& config) override {
    if (!file_.empty()) ReadConstantCommandFile(config.ResolveFile(file_), theta_);
  }

  std::vector<ThetaBound> DoThetaBounds() const override {
    std::vector<ThetaBound> out;
    for (const ThetaComponent& c : kThetaComponents)
      if (const std::optional<double>& v = theta_[ThetaIndex(c.name)]) out.push_back({std::string(c.name), *v, *v});
    return out;
  }

  StrategyAction DoAct(const Observation&, const Task&, const Conditioning&, const InteractionLatent&) override {
    return ActionOf(theta_);
  }

  ThetaValues theta_ = NominalTheta();
  std::string file_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::ConstantStrategy, "constant", "1.1.0")

// Objective plugin `anchor`: returns a fixed conditioning β from its
// parameters, whatever the task, preference or context. This is the paper's
// controlled-evaluation setting (the four conditioning anchors, IV-A).

#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class AnchorObjective final : public ObjectiveLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.VisitSimplex3({.name = "beta",
                     .unit = "1",
                     .description = "conditioning weights [motion, stability, energy] on the simplex"},
                    beta_);
  }
  Conditioning DoSelect(const Task&, const Preference&, const ContextFeatures&) override {
    return Conditioning(beta_);
  }

  std::array<double, 3> beta_{1.0 / 3, 1.0 / 3, 1.0 / 3};
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::AnchorObjective, "anchor", "1.0.0")

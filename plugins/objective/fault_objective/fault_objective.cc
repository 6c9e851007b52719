// Objective plugin `fault_objective`: an injected Objective fault, for
// validating the interventional diagnosis (docs/analysis.md) on a case whose
// failing layer is known. Not an Objective anyone should run for its own
// sake: it returns a β contrary to the preference η.
//
//   reverse   β is η with its ranks reversed: the objective η weights most
//             gets the weight η gives its least, and so on (ties by index:
//             η_M = (0.7, 0.15, 0.15) gives β = (0.15, 0.15, 0.7)).
//   balanced  β = β_bal whatever η: the preference is ignored.
//
// η = β_bal gives β_bal under either mode, so the Balanced reference of a
// study is unchanged by it.

#include <algorithm>
#include <array>
#include <numeric>
#include <string>

#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class FaultObjective final : public ObjectiveLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "mode",
             .description = "reverse: β is η with its ranks reversed; balanced: β = β_bal whatever η"},
            mode_, {"reverse", "balanced"});
  }

  Conditioning DoSelect(const Task&, const Preference& eta, const ContextFeatures&) override {
    if (mode_ == "balanced") return Conditioning::Balanced();
    const std::array<double, 3>& w = eta.weights();
    std::array<int, 3> by_rank{0, 1, 2};  // indices, largest weight first (stable: ties by index)
    std::stable_sort(by_rank.begin(), by_rank.end(), [&](int a, int b) { return w[a] > w[b]; });
    std::array<double, 3> beta{};
    for (int r = 0; r < 3; ++r) beta[by_rank[r]] = w[by_rank[2 - r]];
    return Conditioning(beta);
  }

  std::string mode_ = "reverse";
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::FaultObjective, "fault_objective", "1.0.0")

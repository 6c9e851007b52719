#include "core/layers/layer.h"

#include <cmath>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/layers/theta.h"

namespace tracer {

const char* ToString(LayerKind k) {
  switch (k) {
    case LayerKind::kObjective: return "objective";
    case LayerKind::kInteraction: return "interaction";
    case LayerKind::kStrategy: return "strategy";
    case LayerKind::kExecution: return "execution";
  }
  return "unknown";
}

void Layer::Configure(const LayerConfig& config) { DoConfigure(config); }

void Layer::Reset(const EpisodeSetup& episode) {
  signals_.clear();
  DoReset(episode);
}

void Layer::EmitSignal(const std::string& name, double value) {
  const bool named = !name.empty() && name.size() <= 64 &&
                     name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
  TRACER_CHECK_MSG(named, "signal name '" << name << "': expected 1-64 characters of [a-z0-9_]");
  TRACER_CHECK_MSG(std::isfinite(value), "signal '" << name << "' is not finite: " << value);
  // A name seen before in this decision keeps its slot (the last value
  // wins); the count bound keeps this search short.
  for (LayerSignal& s : signals_)
    if (s.name == name) {
      s.value = value;
      return;
    }
  TRACER_CHECK_MSG(signals_.size() < kMaxSignalsPerDecision,
                   "more than " << kMaxSignalsPerDecision << " signals in one decision (the next was '" << name << "')");
  signals_.push_back({name, value});
}

std::vector<LayerSignal> Layer::TakeSignals() {
  std::vector<LayerSignal> out;
  out.swap(signals_);
  return out;
}

Conditioning ObjectiveLayer::Select(const Task& g, const Preference& eta, const ContextFeatures& c) {
  return DoSelect(g, eta, c);  // Conditioning validates itself on construction
}

InteractionLatent InteractionLayer::Infer(const InteractionHistory& history) {
  InteractionLatent z = DoInfer(history);
  for (double v : z.z) TRACER_CHECK_MSG(std::isfinite(v), "interaction layer returned a non-finite latent");
  return z;
}

std::optional<ResponsePrediction> InteractionLayer::Predict(const InteractionLatent& z, const Observation& o,
                                                           const StrategyAction& theta) {
  std::optional<ResponsePrediction> p = DoPredict(z, o, theta);
  if (p)
    for (int i = 0; i < Response::kSize; ++i) {
      TRACER_CHECK_MSG(std::isfinite(p->r_hat[i]), "interaction layer predicted a non-finite response");
      TRACER_CHECK_MSG(std::isfinite(p->sigma[i]) && p->sigma[i] > 0.0,
                       "interaction layer gave a response scale that is not positive and finite");
    }
  return p;
}

StrategyAction StrategyLayer::Act(const Observation& o, const Task& g, const Conditioning& beta,
                                  const InteractionLatent& z) {
  StrategyAction a = DoAct(o, g, beta, z);
  TRACER_CHECK_MSG(a.IsFinite(), "strategy layer returned a non-finite action");
  const std::string out_of_range = ThetaRangeViolation(a);
  TRACER_CHECK_MSG(out_of_range.empty(), "strategy layer returned Θ with " << out_of_range
                                                                           << " (the range every Execution accepts)");
  return a;
}

JointTorques ExecutionLayer::Control(const RobotState& x, const StrategyAction& theta) {
  JointTorques u = DoControl(x, theta);
  TRACER_CHECK_MSG(u.tau_Nm.size() == x.q_rad.size(),
                   "execution layer returned " << u.tau_Nm.size() << " torques for "
                                               << x.q_rad.size() << " joints");
  TRACER_CHECK_MSG(u.tau_Nm.allFinite(), "execution layer returned non-finite torques");
  return u;
}

}  // namespace tracer

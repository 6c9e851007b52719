// Objective plugin `calibrated`: β* = argmin over the candidate set B of the
// regret model R̂(c, β; η) (the paper's section V-A; docs/calibration.md).
// η is the condition's `preference`; c is read before the episode starts —
// the terrain along the path to the goal on the height map the physics
// uses, and the designer-known ground and payload descriptors. One β per
// episode; deterministic (no randomness: ties go to the first candidate).

#include <cmath>
#include <filesystem>

#include "core/calibration/context_descriptor.h"
#include "core/calibration/regret_model.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class CalibratedObjective final : public ObjectiveLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "file", .unit = "",
             .description = "regret model file (tracer fit objective), relative to the spec",
             .required = true, .file = true},
            file_, {});
  }

  void DoConfigure(const LayerConfig& config) override {
    model_ = calibration::LoadRegretModel(config.ResolveFile(file_)).model;
  }

  void DoReset(const EpisodeSetup& episode) override {
    // Every episode starts at the world origin (the episode loop's reset).
    features_ = calibration::ContextDescriptor(*episode.terrain, episode.context, Eigen::Vector2d::Zero(),
                                               episode.task.p_W_goal_m);
  }

  Conditioning DoSelect(const Task&, const Preference& eta, const ContextFeatures&) override {
    const std::size_t pick = model_.Select(features_, eta.weights());
    // What the model expects of its pick, to set beside the realised Ω_η.
    EmitSignal("predicted_omega", calibration::Omega(eta.weights(), model_.Predict(features_, pick)));
    // A (context, β) model with a goal model also says how likely the pick
    // is to arrive.
    if (const double p = model_.GoalProbability(features_, pick); !std::isnan(p))
      EmitSignal("predicted_goal_probability", p);
    return Conditioning(model_.candidates[pick].beta);
  }

  std::string file_;
  calibration::RegretModel model_;
  std::vector<double> features_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::CalibratedObjective, "calibrated", "1.0.0")

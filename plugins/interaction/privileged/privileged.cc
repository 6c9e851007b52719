// Interaction plugin `privileged`: the upper bound for context inference.
// It is told what no deployed Interaction layer knows — the context's true
// lowest friction, largest compliance and payload (PrivilegedFeatures, read
// at Reset from the episode's ContextFeatures) — and predicts r̂ from them
// and the present with a model of class "privileged" (tracer fit
// interaction). No history. z is the model's encoding of those properties.

#include <vector>

#include "core/common/error.h"
#include "core/interaction/response_model.h"
#include "core/layers/layer.h"
#include "core/plugin/plugin_abi.h"
#include "plugins/interaction/response_model_layer.h"

namespace tracer::plugins {

class PrivilegedInteraction final : public InteractionLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override { VisitResponseModelFile(v, file_); }

  void DoConfigure(const LayerConfig& config) override {
    const std::filesystem::path path = config.ResolveFile(file_);
    model_ = LoadResponseModel(path);
    if (!model_.model.privileged())
      throw InputError(path.string() + ": /model_class: expected \"privileged\" (a model fitted on the context's true "
                       "properties), found \"" + model_.model.model_class + "\"");
  }

  void DoReset(const EpisodeSetup& episode) override { z_ = model_.model.EncodePrivileged(PrivilegedFeatures(episode.context)); }

  InteractionLatent DoInfer(const InteractionHistory&) override {
    InteractionLatent z;
    z.model_sha256 = model_.sha256;
    z.z = z_;
    return z;
  }

  std::optional<ResponsePrediction> DoPredict(const InteractionLatent& z, const Observation& o,
                                              const StrategyAction& theta) override {
    return model_.model.Predict(z.z, o, theta);
  }

  std::string file_;
  ResponseModelFile model_;
  std::vector<double> z_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::PrivilegedInteraction, "privileged", "1.0.0")

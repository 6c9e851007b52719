// Interaction plugin `fault_interaction`: an injected Interaction fault, for
// validating the interventional diagnosis (docs/analysis.md). It reads the
// same model file as the `history` plugin (`file`) and hands the Strategy a
// corrupted z, under the model's identity (so a policy trained with that
// model runs with it):
//
//   shuffle  the z of a uniformly drawn earlier decision of the episode (the
//            current one only at the first decision): right values, wrong time.
//   noise    z replaced by independent N(0, noise_scale²) components.
//
// Draws come from the episode's seed (SplitMix64): the same episode gives
// the same corruption. The prediction r̂ is made from the corrupted z, so
// the stored prediction error shows the fault as well.

#include <string>
#include <vector>

#include "core/interaction/response_model.h"
#include "plugins/interaction/response_model_layer.h"
#include "core/model/portable_random.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class FaultInteraction final : public InteractionLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    VisitResponseModelFile(v, file_);
    v.Visit({.name = "mode",
             .description = "shuffle: the z of a random earlier decision; noise: z replaced by Gaussian noise"},
            mode_, {"shuffle", "noise"});
    v.Visit({.name = "noise_scale", .unit = "1", .description = "standard deviation of each z component (noise)",
             .min = 0.0, .max = 100.0},
            noise_scale_);
  }
  void DoConfigure(const LayerConfig& config) override { model_ = LoadResponseModel(config.ResolveFile(file_)); }
  void DoReset(const EpisodeSetup& episode) override {
    rng_ = SplitMix64(MixSeed(episode.seed, kStream));
    past_.clear();
  }

  InteractionLatent DoInfer(const InteractionHistory& history) override {
    InteractionLatent z;
    z.model_sha256 = model_.sha256;
    z.z = model_.model.Encode(history);
    if (mode_ == "noise") {
      for (double& c : z.z) c = noise_scale_ * rng_.Normal();
      return z;
    }
    past_.push_back(z.z);
    // An earlier decision's z (the current one when there is none yet).
    const std::size_t earlier = past_.size() - 1;
    if (earlier > 0) z.z = past_[rng_.UniformBelow(earlier)];
    return z;
  }

  std::optional<ResponsePrediction> DoPredict(const InteractionLatent& z, const Observation& o,
                                              const StrategyAction& theta) override {
    return model_.model.Predict(z.z, o, theta);
  }

  int DoHistoryLength() const override { return model_.model.history_intervals; }

  static constexpr std::uint64_t kStream = 0xFA017;  ///< this plugin's sub-stream of the episode seed
  std::string file_;
  std::string mode_ = "shuffle";
  double noise_scale_ = 1.0;
  ResponseModelFile model_;
  SplitMix64 rng_{0};
  std::vector<std::vector<double>> past_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::FaultInteraction, "fault_interaction", "1.0.0")

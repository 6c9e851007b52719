#pragma once
// The Interaction layer over a ResponseModel file (core/interaction, the
// reusable model), shared by the `history`
// plugin (z = the encoder over the last K intervals) and the `no_history`
// plugin (z ≡ 0: the baseline predictor of the same file). Both predict r̂
// for every interval, so the episode stores the prediction error of either.

#include <filesystem>
#include <string>

#include "core/common/error.h"
#include "core/interaction/response_model.h"
#include "core/layers/layer.h"

namespace tracer {

/// The `file` parameter of every plugin over a ResponseModel file.
inline void VisitResponseModelFile(ParamVisitor& v, std::string& file) {
  v.Visit({.name = "file", .unit = "",
           .description = "interaction model file (tracer fit interaction), relative to the spec",
           .required = true, .file = true},
          file, {});
}

template <bool kWithHistory>
class ResponseModelLayer : public InteractionLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override { VisitResponseModelFile(v, file_); }

  void DoConfigure(const LayerConfig& config) override {
    const std::filesystem::path path = config.ResolveFile(file_);
    model_ = LoadResponseModel(path);
    if (model_.model.privileged())
      throw InputError(path.string() + ": /model_class: expected a history model (\"linear\" or \"bilinear\"), found "
                       "\"privileged\": its predictor needs the context's true properties (the `privileged` plugin)");
  }

  InteractionLatent DoInfer(const InteractionHistory& history) override {
    InteractionLatent z;
    z.model_sha256 = model_.sha256;
    if (kWithHistory) z.z = model_.model.Encode(history);
    return z;
  }

  std::optional<ResponsePrediction> DoPredict(const InteractionLatent& z, const Observation& o,
                                              const StrategyAction& theta) override {
    return model_.model.Predict(kWithHistory ? z.z : std::vector<double>{}, o, theta);
  }

  int DoHistoryLength() const override { return kWithHistory ? model_.model.history_intervals : 0; }

  std::string file_;
  ResponseModelFile model_;
};

}  // namespace tracer

// Interaction plugin `persistence`: the baseline that any history model must
// beat — r̂_t = r_{t−1}, the response of the interval just run, with the
// σ of a model file so that its error is on the same scale as `history`'s
// and `no_history`'s (docs/interaction.md). At an episode's first decision
// there is no r_{t−1}; it predicts the model's training mean μ_r. z is empty.

#include <optional>

#include "core/interaction/response_model.h"
#include "core/layers/layer.h"
#include "core/plugin/plugin_abi.h"
#include "plugins/interaction/response_model_layer.h"

namespace tracer::plugins {

class PersistenceInteraction final : public InteractionLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override { VisitResponseModelFile(v, file_); }

  void DoConfigure(const LayerConfig& config) override { model_ = LoadResponseModel(config.ResolveFile(file_)); }

  InteractionLatent DoInfer(const InteractionHistory& history) override {
    last_ = history.responses.empty() ? std::nullopt : std::optional<Response>(history.responses.back());
    return {};
  }

  std::optional<ResponsePrediction> DoPredict(const InteractionLatent&, const Observation&,
                                              const StrategyAction&) override {
    ResponsePrediction p;
    p.sigma = model_.model.response_sigma;
    p.r_hat = last_ ? last_->values : model_.model.response_mean;
    return p;
  }

  int DoHistoryLength() const override { return 1; }

  std::string file_;
  ResponseModelFile model_;
  std::optional<Response> last_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::PersistenceInteraction, "persistence", "1.0.0")

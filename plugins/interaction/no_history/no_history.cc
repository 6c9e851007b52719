// Interaction plugin `no_history`: the baseline of the `history` plugin —
// the same model file's predictor fitted with z ≡ 0, so r̂_t = f(0, o_t, Θ_t)
// uses no past interval (docs/interaction.md). z is empty.

#include "plugins/interaction/response_model_layer.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class NoHistoryInteraction final : public ResponseModelLayer</*kWithHistory=*/false> {};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::NoHistoryInteraction, "no_history", "1.0.0")

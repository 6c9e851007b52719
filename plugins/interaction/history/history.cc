// Interaction plugin `history`: z_t = E(H_t), the encoder of an Interaction
// model over the last K decision intervals, and r̂_t = f(z_t, o_t, Θ_t) for
// the interval about to run (docs/interaction.md). Model file: `file`.

#include "plugins/interaction/response_model_layer.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class HistoryInteraction final : public ResponseModelLayer</*kWithHistory=*/true> {};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::HistoryInteraction, "history", "1.0.0")

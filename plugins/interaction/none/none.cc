// Interaction plugin `none`: the empty interaction representation. The
// paper's study does not instantiate the Interaction path (Fig. 1b).

#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class NoInteraction final : public InteractionLayer {
 private:
  InteractionLatent DoInfer(const InteractionHistory&) override { return {}; }
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::NoInteraction, "none", "1.0.0")

// The `nmpc` Execution plugin: registers NmpcController (nmpc_controller.h).

#include "core/plugin/plugin_abi.h"
#include "plugins/execution/nmpc/nmpc_controller.h"

TRACER_REGISTER_PLUGIN(tracer::nmpc::NmpcController, "nmpc", "1.0.0")

// The `nmpc` Execution plugin: registers NmpcController (nmpc_controller.h).
// Its benchmarks need the simulator, which a plugin does not link: they are
// the tool `tracer-bench-nmpc` (bench/), which `tracer bench` runs.

#include "core/plugin/plugin_abi.h"
#include "plugins/execution/nmpc/nmpc_controller.h"

TRACER_REGISTER_PLUGIN(tracer::nmpc::NmpcController, "nmpc", "1.0.0")

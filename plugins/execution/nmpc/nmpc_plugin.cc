// The `nmpc` Execution plugin: registers NmpcController (nmpc_controller.h)
// and its two benchmarks (nmpc_bench.h), which `tracer bench nmpc` and
// `tracer bench closed-loop` run through the plugin ABI, so the host links
// neither Ipopt nor the controller.

#include <cstdlib>
#include <cstring>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/plugin/plugin_abi.h"
#include "core/sim/sim_bench.h"
#include "plugins/execution/nmpc/nmpc_bench.h"
#include "plugins/execution/nmpc/nmpc_controller.h"

namespace {

using nlohmann::json;

char* Copy(const std::string& s) {
  char* out = static_cast<char*>(std::malloc(s.size() + 1));
  if (out != nullptr) std::memcpy(out, s.c_str(), s.size() + 1);
  return out;
}

// The terrain of a benchmark: options "context" (a BenchContext name,
// default "perlin") and "seed" (default 1).
std::string ContextName(const json& o) { return o.value("context", std::string("perlin")); }
tracer::TerrainContext ContextOf(const json& o) {
  return tracer::BenchContext(ContextName(o), o.value("seed", std::int64_t{1}));
}

// Runs `body` on the parsed options; any exception becomes {"error": ...}.
template <class Body>
char* RunBench(const char* options_json, Body body) {
  try {
    const json o = json::parse(options_json ? options_json : "{}");
    const tracer::RobotModel model = tracer::RobotModel::FromUrdfFile(o.value("robot", std::string()));
    return Copy(body(o, model).dump());
  } catch (const std::exception& e) {
    return Copy(json{{"error", e.what()}}.dump());
  }
}

char* SolveTimeBench(const char* options_json) {
  return RunBench(options_json, [](const json& o, const tracer::RobotModel& model) {
    const auto r = tracer::nmpc::RunNmpcBench(model, tracer::nmpc::NmpcParams{}, o.value("seconds", 6.0),
                                              o.value("repeats", 3), ContextOf(o));
    return json{{"figures",
                 {{"median_ms", r.median_ms},
                  {"p99_ms", r.p99_ms},
                  {"median_cpu_ms", r.median_cpu_ms},
                  {"p99_cpu_ms", r.p99_cpu_ms},
                  {"mean_iterations", r.mean_iterations},
                  {"converged_fraction", r.converged_fraction},
                  {"solves", r.solves},
                  {"horizon_s", r.horizon_s},
                  {"context", ContextName(o)}}},
                {"summary", fmt::format("bench nmpc: {} solves, horizon {:.2f} s: median {:.3f} ms, p99 {:.3f} ms, "
                                        "{:.2f} iterations, {:.2f} % converged",
                                        r.solves, r.horizon_s, r.median_ms, r.p99_ms, r.mean_iterations,
                                        100.0 * r.converged_fraction)}};
  });
}

char* ClosedLoopBench(const char* options_json) {
  return RunBench(options_json, [](const json& o, const tracer::RobotModel& model) {
    const auto r =
        tracer::nmpc::RunClosedLoopBench(model, tracer::nmpc::NmpcParams{}, o.value("seconds", 6.0), ContextOf(o));
    return json{{"figures",
                 {{"realtime_factor", r.realtime_factor},
                  {"mpc_hz", r.mpc_hz},
                  {"sim_time_s", r.sim_time_s},
                  {"fell", r.fell},
                  {"context", ContextName(o)}}},
                {"summary", fmt::format("bench closed-loop on {}: {:.1f} s simulated: {:.1f}x real time, NMPC at {:.1f} Hz{}",
                                        ContextName(o), r.sim_time_s, r.realtime_factor,
                                        r.mpc_hz, r.fell ? " (the robot FELL)" : "")}};
  });
}

const TracerBench kBenches[] = {
    {"nmpc", "NMPC solve time: replays the solver over the states of a closed-loop walk (--context, default perlin)",
     &SolveTimeBench},
    {"closed-loop", "Physics + nmpc controller + metering of a 0.3 m/s walk (--context, default perlin)",
     &ClosedLoopBench},
};

}  // namespace

TRACER_REGISTER_PLUGIN_WITH_BENCHES(tracer::nmpc::NmpcController, "nmpc", "1.0.0", kBenches, 2)

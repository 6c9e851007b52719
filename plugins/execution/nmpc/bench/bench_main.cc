// `tracer-bench-nmpc`: the nmpc plugin's benchmarks (the solver's solve
// time over a recorded walk, and physics + controller + metering in closed
// loop). They need the simulator, which the plugin does not link, so they
// live in this tool, which `tracer bench nmpc|closed-loop` runs (the host
// links neither Ipopt nor the controller):
//   tracer-bench-nmpc --list            one JSON array of {"name", "description"}
//   tracer-bench-nmpc NAME OPTIONS      OPTIONS a JSON object ({"robot": URDF
//                                       path, "seconds", "repeats", "context",
//                                       "seed"}); prints {"figures": {...},
//                                       "summary": "..."} or {"error": "..."}

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/sim/sim_bench.h"
#include "plugins/execution/nmpc/bench/nmpc_bench.h"

namespace {

using nlohmann::json;

// The terrain of a benchmark: options "context" (a BenchContext name,
// default "perlin") and "seed" (default 1).
std::string ContextName(const json& o) { return o.value("context", std::string("perlin")); }
tracer::TerrainContext ContextOf(const json& o) {
  return tracer::BenchContext(ContextName(o), o.value("seed", std::int64_t{1}));
}

// Runs `body` on the parsed options; any exception becomes {"error": ...}.
template <class Body>
json RunBench(const char* options_json, Body body) {
  try {
    const json o = json::parse(options_json ? options_json : "{}");
    const tracer::RobotModel model = tracer::RobotModel::FromUrdfFile(o.value("robot", std::string()));
    return body(o, model);
  } catch (const std::exception& e) {
    return json{{"error", e.what()}};
  }
}

json SolveTimeBench(const char* options_json) {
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

json ClosedLoopBench(const char* options_json) {
  return RunBench(options_json, [](const json& o, const tracer::RobotModel& model) {
    const auto r =
        tracer::nmpc::RunClosedLoopBench(model, tracer::nmpc::NmpcParams{}, o.value("seconds", 6.0), ContextOf(o));
    // Shares of the wall time, so that runs on machines of different speed
    // compare (the absolute seconds are in time_split_s).
    const double wall = std::max(r.wall_time_s, 1e-12);
    const tracer::nmpc::TickTiming& c = r.controller;
    const json split_s = {{"physics", r.physics_s},
                          {"state_readout", r.sensing_s},
                          {"controller_state", c.state_s},
                          {"controller_footholds", c.footholds_s},
                          {"controller_solve", c.solve_s},
                          {"ipopt_solves", r.ipopt_s},
                          {"controller_legs", c.legs_s},
                          {"metering", r.metering_s}};
    json share = json::object();
    for (const auto& [k, v] : split_s.items()) share[k] = v.get<double>() / wall;
    return json{{"figures",
                 {{"realtime_factor", r.realtime_factor},
                  {"mpc_hz", r.mpc_hz},
                  {"sim_time_s", r.sim_time_s},
                  {"wall_time_s", r.wall_time_s},
                  {"time_split_s", split_s},
                  {"time_share", share},
                  {"fell", r.fell},
                  {"context", ContextName(o)}}},
                {"summary", fmt::format("bench closed-loop on {}: {:.1f} s simulated: {:.1f}x real time, NMPC at {:.1f} Hz{}; "
                                        "wall time: physics {:.0f} %, NMPC solves {:.0f} % (Ipopt {:.0f} %), "
                                        "footholds {:.0f} %, legs {:.0f} %, state {:.0f} %, read-out {:.0f} %, metering {:.0f} %",
                                        ContextName(o), r.sim_time_s, r.realtime_factor, r.mpc_hz,
                                        r.fell ? " (the robot FELL)" : "", 100 * r.physics_s / wall,
                                        100 * c.solve_s / wall, 100 * r.ipopt_s / wall, 100 * c.footholds_s / wall,
                                        100 * c.legs_s / wall, 100 * c.state_s / wall, 100 * r.sensing_s / wall,
                                        100 * r.metering_s / wall)}};
  });
}

struct Bench {
  const char* name;
  const char* description;
  json (*run)(const char* options_json);
};
const Bench kBenches[] = {
    {"nmpc", "NMPC solve time: replays the solver over the states of a closed-loop walk (--context, default perlin)",
     &SolveTimeBench},
    {"closed-loop", "Physics + nmpc controller + metering of a 0.3 m/s walk (--context, default perlin)",
     &ClosedLoopBench},
};

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--list") == 0) {
    json list = json::array();
    for (const Bench& b : kBenches) list.push_back({{"name", b.name}, {"description", b.description}});
    std::printf("%s\n", list.dump().c_str());
    return 0;
  }
  if (argc == 3)
    for (const Bench& b : kBenches)
      if (std::strcmp(argv[1], b.name) == 0) {
        std::printf("%s\n", b.run(argv[2]).dump().c_str());
        return 0;
      }
  std::fprintf(stderr, "usage: %s --list | NAME OPTIONS_JSON\n", argv[0]);
  return 2;
}

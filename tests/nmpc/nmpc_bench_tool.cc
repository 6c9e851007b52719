// Runs the nmpc benchmarks the way `tracer bench nmpc|closed-loop` will once
// the CLI wires them (plugins/execution/nmpc/bench/nmpc_bench.h):
//   build/tests/nmpc_bench_tool nmpc        [options] [--repeats N]
//   build/tests/nmpc_bench_tool closed-loop [options] [--seconds S]
// options: --robot go2|aliengo  --solver ldlt|mumps  --rate HZ
//          --swing-leg-forces zero_force_map|bounded_at_zero
// Prints the same keys the CLI will, as JSON.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "plugins/execution/nmpc/bench/nmpc_bench.h"

int main(int argc, char** argv) {
  using namespace tracer;
  using namespace tracer::nmpc;
  if (argc < 2 || (std::strcmp(argv[1], "nmpc") != 0 && std::strcmp(argv[1], "closed-loop") != 0)) {
    std::fprintf(stderr,
                 "usage: %s nmpc|closed-loop [--robot go2|aliengo] [--solver ldlt|mumps] [--rate HZ] "
                 "[--swing-leg-forces zero_force_map|bounded_at_zero] [--repeats N] [--seconds S]\n",
                 argv[0]);
    return 2;
  }
  std::string robot = "go2";
  NmpcParams params;
  int repeats = 3;
  double seconds = 6.0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--robot") robot = value;
    else if (key == "--solver") params.linear_solver = value;
    else if (key == "--swing-leg-forces") params.swing_leg_forces = value;
    else if (key == "--rate") params.mpc_rate_hz = std::atof(value.c_str());
    else if (key == "--repeats") repeats = std::atoi(value.c_str());
    else if (key == "--seconds") seconds = std::atof(value.c_str());
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  const RobotModel model = RobotModel::FromUrdfFile(std::string(TRACER_SOURCE_DIR) + "/experiments/robots/" + robot + ".urdf");
  if (std::strcmp(argv[1], "nmpc") == 0) {
    const NmpcBenchResult r = RunNmpcBench(model, params, seconds, repeats);
    std::printf("{\"median_ms\": %.4f, \"p99_ms\": %.4f, \"mean_iterations\": %.3f, \"converged_fraction\": %.5f, "
                "\"solves\": %d, \"horizon_s\": %.3f, \"median_cpu_ms\": %.4f, \"p99_cpu_ms\": %.4f}\n",
                r.median_ms, r.p99_ms, r.mean_iterations, r.converged_fraction, r.solves, r.horizon_s,
                r.median_cpu_ms, r.p99_cpu_ms);
  } else {
    const ClosedLoopBenchResult r = RunClosedLoopBench(model, params, seconds);
    std::printf("{\"realtime_factor\": %.2f, \"mpc_hz\": %.2f, \"sim_time_s\": %.2f, \"fell\": %s}\n",
                r.realtime_factor, r.mpc_hz, r.sim_time_s, r.fell ? "true" : "false");
  }
  return 0;
}

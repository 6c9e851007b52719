#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/sim/sim_bench.h"
#include "plugins/execution/nmpc/nmpc_bench.h"

namespace tracer::cli {

void AddBenchCommand(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (figures, not pass/fail)");
  bench->require_subcommand(1);

  auto* sim = bench->add_subcommand("sim", "Physics throughput: robot held standing by joint PD on a Perlin context");
  struct SimArgs {
    std::string robot = "experiments/robots/go2.urdf";
    int steps = 20000;
    std::int64_t seed = 1;
    bool json = false;
  };
  auto s = std::make_shared<SimArgs>();
  sim->add_option("--robot", s->robot, "Robot URDF");
  sim->add_option("--steps", s->steps, "Physics steps (dt 0.002 s)")->check(CLI::PositiveNumber);
  sim->add_option("--seed", s->seed, "Terrain seed");
  sim->add_flag("--json", s->json, "Print JSON");
  sim->callback([&action, s] {
    action = [s]() -> int {
      const RobotModel model = RobotModel::FromUrdfFile(s->robot);
      TerrainContext context;  // the default rough Perlin context
      context.name = "bench";
      context.terrain.seed = s->seed;
      const SimBenchResult r = RunStandingBench(model, context, s->steps);
      if (s->json) {
        fmt::print("{}\n", nlohmann::json{{"us_per_step", r.us_per_step}, {"realtime_factor", r.realtime_factor}}.dump());
      } else {
        fmt::print("bench sim: {} steps of {} on Perlin seed {}: {:.1f} us/step, {:.1f}x real time\n", r.steps,
                   model.name(), s->seed, r.us_per_step, r.realtime_factor);
      }
      return 0;
    };
  });

  // The nmpc Execution's benchmarks (plugins/execution/nmpc/nmpc_bench.h).
  struct NmpcArgs {
    std::string robot = "experiments/robots/go2.urdf";
    double seconds = 6.0;
    int repeats = 3;
    bool json = false;
  };
  auto n = std::make_shared<NmpcArgs>();
  auto* nmpc = bench->add_subcommand(
      "nmpc", "NMPC solve time: replays the solver over the states of a closed-loop walk on a rough Perlin context");
  nmpc->add_option("--robot", n->robot, "Robot URDF");
  nmpc->add_option("--walk-s", n->seconds, "Length of the recorded walk")->check(CLI::PositiveNumber);
  nmpc->add_option("--repeats", n->repeats, "Replays of the recorded sequence")->check(CLI::PositiveNumber);
  nmpc->add_flag("--json", n->json, "Print JSON");
  nmpc->callback([&action, n] {
    action = [n]() -> int {
      const RobotModel model = RobotModel::FromUrdfFile(n->robot);
      const nmpc::NmpcBenchResult r = nmpc::RunNmpcBench(model, nmpc::NmpcParams{}, n->seconds, n->repeats);
      if (n->json) {
        fmt::print("{}\n", nlohmann::json{{"median_ms", r.median_ms}, {"p99_ms", r.p99_ms},
                                          {"mean_iterations", r.mean_iterations},
                                          {"converged_fraction", r.converged_fraction}}.dump());
      } else {
        fmt::print("bench nmpc: {} solves, horizon {:.2f} s: median {:.3f} ms, p99 {:.3f} ms, {:.2f} iterations, "
                   "{:.2f} % converged\n",
                   r.solves, r.horizon_s, r.median_ms, r.p99_ms, r.mean_iterations, 100.0 * r.converged_fraction);
      }
      return 0;
    };
  });

  auto c = std::make_shared<NmpcArgs>();
  auto* loop = bench->add_subcommand("closed-loop", "Physics + nmpc controller + metering on a rough Perlin context");
  loop->add_option("--robot", c->robot, "Robot URDF");
  loop->add_option("--sim-s", c->seconds, "Simulated seconds")->check(CLI::PositiveNumber);
  loop->add_flag("--json", c->json, "Print JSON");
  loop->callback([&action, c] {
    action = [c]() -> int {
      const RobotModel model = RobotModel::FromUrdfFile(c->robot);
      const nmpc::ClosedLoopBenchResult r = nmpc::RunClosedLoopBench(model, nmpc::NmpcParams{}, c->seconds);
      if (c->json) {
        fmt::print("{}\n", nlohmann::json{{"realtime_factor", r.realtime_factor}, {"mpc_hz", r.mpc_hz}}.dump());
      } else {
        fmt::print("bench closed-loop: {:.1f} s simulated: {:.1f}x real time, NMPC at {:.1f} Hz{}\n", r.sim_time_s,
                   r.realtime_factor, r.mpc_hz, r.fell ? " (the robot FELL)" : "");
      }
      return 0;
    };
  });
}

}  // namespace tracer::cli

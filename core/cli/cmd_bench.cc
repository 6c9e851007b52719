#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/sim/sim_bench.h"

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
}

}  // namespace tracer::cli

// `tracer bench NAME`: figures, not pass/fail. `sim` is the simulator's own
// benchmark; every other NAME is a benchmark a plugin offers through the
// plugin ABI (TracerBench), so the host links no plugin internals.

#include <fmt/core.h>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"
#include "core/sim/sim_bench.h"

namespace tracer::cli {

namespace {

struct BenchArgs {
  std::string name;
  std::string robot = "experiments/robots/go2.urdf";
  int steps = 20000;
  std::int64_t seed = 1;
  std::string context = "perlin";
  double seconds = 6.0;
  int repeats = 3;
  bool json = false, list = false;
};

int SimBench(const BenchArgs& a) {
  const RobotModel model = RobotModel::FromUrdfFile(a.robot);
  const TerrainContext context = BenchContext(a.context, a.seed);
  const SimBenchResult r = RunStandingBench(model, context, a.steps);
  if (a.json)
    fmt::print("{}\n", nlohmann::json{{"us_per_step", r.us_per_step},
                                      {"realtime_factor", r.realtime_factor},
                                      {"context", a.context}}
                           .dump());
  else
    fmt::print("bench sim: {} steps of {} on {} (seed {}): {:.1f} us/step, {:.1f}x real time\n", r.steps,
               model.name(), a.context, a.seed, r.us_per_step, r.realtime_factor);
  return 0;
}

int PluginBench(const BenchArgs& a) {
  PluginRegistry registry;
  registry.DiscoverAll();
  if (a.list) {
    fmt::print("{:<14} {:<10} {}\n{:<14} {:<10} {}\n", "bench", "plugin", "what", "sim", "(built in)",
               "physics throughput: robot held standing by joint PD (--context, default perlin)");
    for (const BenchDescriptor& b : registry.Benches())
      fmt::print("{:<14} {:<10} {}\n", b.name, b.plugin, b.description);
    return 0;
  }
  const nlohmann::json options = {
      {"robot", a.robot}, {"seconds", a.seconds}, {"repeats", a.repeats}, {"context", a.context}, {"seed", a.seed}};
  const nlohmann::json r = nlohmann::json::parse(registry.RunBench(a.name, options.dump()));
  if (r.contains("error")) throw InputError("bench " + a.name + ": " + r["error"].get<std::string>());
  if (a.json) fmt::print("{}\n", r.at("figures").dump());
  else fmt::print("{}\n", r.value("summary", r.at("figures").dump()));
  return 0;
}

}  // namespace

void AddBenchCommand(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (figures, not pass/fail): sim, or one a plugin offers (--list)");
  auto a = std::make_shared<BenchArgs>();
  bench->add_option("NAME", a->name, "sim, or a plugin benchmark (e.g. nmpc, closed-loop; see --list)");
  bench->add_flag("--list", a->list, "List the benchmarks the plugins offer");
  bench->add_option("--robot", a->robot, "Robot URDF");
  bench->add_option("--steps", a->steps, "sim: physics steps (dt 0.002 s)")->check(CLI::PositiveNumber);
  bench->add_option("--seed", a->seed, "terrain seed")->check(kInteger64);
  bench->add_option("--context", a->context, "terrain family: " + fmt::format("{}", fmt::join(BenchContextNames(), ", ")))
      ->check(CLI::IsMember(BenchContextNames()));
  bench->add_option("--seconds,--walk-s,--sim-s", a->seconds, "plugin benchmarks: simulated seconds")
      ->check(CLI::PositiveNumber);
  bench->add_option("--repeats", a->repeats, "plugin benchmarks: repetitions")->check(CLI::PositiveNumber);
  bench->add_flag("--json", a->json, "Print JSON");
  bench->callback([&action, a] {
    action = [a]() -> int {
      if (a->name.empty() && !a->list) {
        fmt::print(stderr, "bench: expected NAME: sim, or a plugin benchmark (tracer bench --list)\n");
        return 2;
      }
      return a->name == "sim" ? SimBench(*a) : PluginBench(*a);
    };
  });
}

}  // namespace tracer::cli

// `tracer bench NAME`: figures, not pass/fail. `sim` is the simulator's own
// benchmark. Every other NAME is offered by a bench tool — an executable
// `tracer-bench-*` next to `tracer` (a plugin's benchmarks that need the
// simulator, which no plugin links: `tracer-bench-nmpc`) — or by a plugin
// through the plugin ABI (TracerBench). Either way the host links no plugin
// internals.

#include <fmt/core.h>
#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"
#include "core/sim/sim_bench.h"

namespace tracer::cli {

namespace {

namespace fs = std::filesystem;

// A bench tool and what it offers (its `--list`).
struct BenchTool {
  fs::path path;
  std::vector<BenchDescriptor> benches;
};

// Runs `path` with `args` and returns what it printed on stdout (no shell:
// the arguments are passed as they are). Throws InputError when it cannot
// be started or exits with another code than 0.
std::string RunTool(const fs::path& path, const std::vector<std::string>& args) {
  int fd[2];
  if (::pipe(fd) != 0) throw InputError("bench: cannot create a pipe");
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError("bench: cannot start " + path.string());
  if (pid == 0) {
    ::dup2(fd[1], STDOUT_FILENO);
    ::close(fd[0]);
    ::close(fd[1]);
    std::vector<char*> argv = {const_cast<char*>(path.c_str())};
    for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(fd[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("bench: " + path.string() + " failed (" + (WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status)) : std::string("killed by a signal")) + ")");
  return out;
}

// Every `tracer-bench-*` executable in the folder of this `tracer`.
std::vector<BenchTool> FindBenchTools() {
  std::vector<BenchTool> tools;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return tools;
  for (const fs::directory_entry& e : fs::directory_iterator(self.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("tracer-bench-", 0) != 0 || !e.is_regular_file() || ::access(e.path().c_str(), X_OK) != 0) continue;
    BenchTool t{e.path(), {}};
    const nlohmann::json list = nlohmann::json::parse(RunTool(e.path(), {"--list"}), nullptr, false);
    if (list.is_array())
      for (const auto& b : list) t.benches.push_back({b.value("name", ""), b.value("description", ""), name});
    tools.push_back(std::move(t));
  }
  std::sort(tools.begin(), tools.end(), [](const BenchTool& x, const BenchTool& y) { return x.path < y.path; });
  return tools;
}

std::string RunBenchTool(const BenchTool& t, const std::string& name, const std::string& options_json) {
  return RunTool(t.path, {name, options_json});
}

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
  const std::vector<BenchTool> tools = FindBenchTools();
  if (a.list) {
    fmt::print("{:<14} {:<18} {}\n{:<14} {:<18} {}\n", "bench", "from", "what", "sim", "(built in)",
               "physics throughput: robot held standing by joint PD (--context, default perlin)");
    for (const BenchTool& t : tools)
      for (const BenchDescriptor& b : t.benches)
        fmt::print("{:<14} {:<18} {}\n", b.name, t.path.filename().string(), b.description);
    for (const BenchDescriptor& b : registry.Benches())
      fmt::print("{:<14} {:<18} {}\n", b.name, "plugin " + b.plugin, b.description);
    return 0;
  }
  const nlohmann::json options = {
      {"robot", a.robot}, {"seconds", a.seconds}, {"repeats", a.repeats}, {"context", a.context}, {"seed", a.seed}};
  std::string text;
  for (const BenchTool& t : tools)
    for (const BenchDescriptor& b : t.benches)
      if (b.name == a.name && text.empty()) text = RunBenchTool(t, a.name, options.dump());
  if (text.empty()) text = registry.RunBench(a.name, options.dump());
  const nlohmann::json r = nlohmann::json::parse(text, nullptr, false);
  if (r.is_discarded() || !r.is_object()) throw InputError("bench " + a.name + ": the tool printed no result: " + text);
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

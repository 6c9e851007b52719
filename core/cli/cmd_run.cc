#include <fmt/core.h>
#include <unistd.h>

#include <sstream>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"

namespace tracer::cli {

namespace {

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string Duration(double s) {
  const int t = static_cast<int>(s + 0.5);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

}  // namespace

void AddRunCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("run", "Run a sweep (conditions x contexts x repeats) into a result database");
  struct Args {
    std::string spec, db, conditions, contexts;
    std::vector<std::string> sets;
    int jobs = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
    bool resume = false, dry_run = false, quiet = false;
    double budget_s = 1800.0;
    int task_index = 0, task_count = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("SPEC", a->spec, "Experiment spec (JSON)")->required();
  cmd->add_option("--db", a->db, "Output database (default results/<name>.sqlite)");
  cmd->add_option("-j,--jobs", a->jobs, "Worker processes (default: number of cores; 0 = in this process)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--resume", a->resume, "Skip episodes already stored; rerun unfinished ones");
  cmd->add_flag("--dry-run", a->dry_run, "List the trials and exit; writes nothing");
  cmd->add_option("--conditions", a->conditions, "Run only these conditions (comma-separated)");
  cmd->add_option("--contexts", a->contexts, "Run only these contexts (comma-separated)");
  cmd->add_option("--set", a->sets, "Override a spec value before validation: a.b.0.c=VALUE");
  cmd->add_option("--episode-budget-s", a->budget_s, "Wall-clock limit per episode")->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  cmd->add_option("--task-index", a->task_index, "Shard: run trials with index % task-count == task-index")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--task-count", a->task_count, "Shard: number of shards")->check(CLI::PositiveNumber);
  cmd->callback([&action, a] {
    action = [a]() -> int {
      PluginRegistry registry;
      const ExperimentSpec spec = LoadSpec(a->spec, a->sets, registry);
      RunOptions opt;
      opt.db = a->db.empty() ? std::filesystem::path("results") / (spec.name + ".sqlite") : std::filesystem::path(a->db);
      opt.jobs = a->jobs;
      opt.resume = a->resume;
      opt.conditions = SplitCommas(a->conditions);
      opt.contexts = SplitCommas(a->contexts);
      opt.episode_budget_s = a->budget_s;
      opt.task_index = a->task_index;
      opt.task_count = a->task_count;
      if (a->dry_run) {
        const std::vector<Trial> trials =
            ShardOf(ExpandTrials(spec, opt.conditions, opt.contexts), opt.task_index, opt.task_count);
        fmt::print("{} trials of experiment '{}' (spec {}):\n", trials.size(), spec.name, spec.hash.substr(0, 12));
        fmt::print("{:>5}  {:<16} {:<16} {:>6}  {}\n", "trial", "condition", "context", "repeat", "seed");
        for (const Trial& t : trials)
          fmt::print("{:>5}  {:<16} {:<16} {:>6}  {}\n", t.index, spec.conditions[t.condition].name,
                     spec.contexts[t.context].name, t.repeat, t.seed);
        return 0;
      }
      if (!a->quiet) {
        opt.on_progress = [](const RunProgress& p) {
          fmt::print(stderr, "[{}/{}] {}  elapsed {}  eta {}{}\n", p.finished, p.to_run, p.last,
                     Duration(p.elapsed_s), Duration(p.eta_s),
                     p.failed ? fmt::format("  ({} failed)", p.failed) : std::string());
        };
      }
      const RunSummary s = RunSweep(spec, registry, opt);
      fmt::print("{}: experiment {} '{}': {} trials, {} already stored, {} run{}, {} failed\n", opt.db.string(),
                 s.experiment_id, spec.name, s.trials, s.skipped, s.ran,
                 s.rerun ? fmt::format(" ({} of them failed before)", s.rerun) : std::string(), s.failed);
      if (s.unfinished > 0)
        fmt::print(stderr, "{} of the {} trials are stored failed or timed out (tracer run --resume reruns them)\n",
                   s.unfinished, s.trials);
      if (s.ran > 0)
        fmt::print("  wall {:.2f} s with {} workers; episodes {:.2f} s in total; writing records {:.3f} s "
                   "({:.2f} % of episode time)\n",
                   s.wall_time_s, opt.jobs, s.episode_wall_time_s, s.write_time_s,
                   100.0 * s.write_time_s / std::max(1e-9, s.episode_wall_time_s));
      return s.unfinished > 0 ? 1 : 0;
    };
  });
}

}  // namespace tracer::cli

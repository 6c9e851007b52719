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
      const std::vector<Trial> trials =
          ShardOf(ExpandTrials(spec, opt.conditions, opt.contexts), opt.task_index, opt.task_count);
      const RunEstimate estimate = EstimateRun(spec, trials.size(), opt.jobs);
      if (a->dry_run) {
        fmt::print("{}", FormatTrialList(spec, trials, &estimate));
        return 0;
      }
      // A long run says how long before it starts (stored episodes that
      // --resume skips are counted: an upper bound of what is left).
      if (estimate.typical_s > kLongRunNotice_s) fmt::print(stderr, "{}\n", FormatRunEstimate(estimate));
      if (!a->quiet) opt.on_progress = [](const RunProgress& p) { fmt::print(stderr, "{}", FormatProgress(p)); };
      const RunSummary s = RunSweep(spec, registry, opt);
      fmt::print("{}", FormatRunSummary(spec, opt, s));
      if (s.unfinished > 0)
        fmt::print(stderr, "{} of the {} trials are stored failed or timed out (tracer run --resume reruns them)\n",
                   s.unfinished, s.trials);
      return s.unfinished > 0 ? 1 : 0;
    };
  });
}

}  // namespace tracer::cli

// `tracer submit slurm`: job arrays of shards plus a merge (core/submit/submit.h).

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/plugin/registry.h"
#include "core/submit/submit.h"

namespace tracer::cli {

void AddSubmitCommand(CLI::App& app, Action& action) {
  auto* submit = app.add_subcommand("submit", "Run a sweep as shards on a scheduler, then merge them");
  submit->require_subcommand(1);
  auto* slurm = submit->add_subcommand(
      "slurm", "Write (and with --now submit) a Slurm job array of N shards plus a dependent merge job; "
               "--local: a script running the shards with xargs -P instead");
  auto a = std::make_shared<submit::SubmitOptions>();
  slurm->add_option("SPEC", a->spec, "Experiment spec, or a training spec (sharded ARS populations)")->required();
  slurm->add_option("--tasks", a->tasks, "Shards (array tasks)")->required()->check(CLI::Range(1, 100000));
  auto* partition = slurm->add_option("--partition", a->partition, "Slurm partition (default: the cluster's)");
  auto* time = slurm->add_option("--time", a->time, "Time limit per task, e.g. 02:00:00 or 1-00:00:00");
  slurm->add_option("--cpus-per-task", a->cpus_per_task, "Cores per task (tracer run -j inside each shard)")
      ->check(CLI::Range(1, 256));
  slurm->add_option("--out", a->out, "Folder for scripts, logs, shards and merged.sqlite "
                                     "(default results/slurm_<name>, with --local results/local_<name>)");
  slurm->add_flag("--now", a->now, "Submit with sbatch and print the job ids (--local: run the script)");
  slurm->add_option("--set", a->sets, "Override a spec value before validation: a.b.0.c=VALUE");
  auto* local = slurm->add_flag("--local", a->local, "No Slurm: write run_local.sh (shards via xargs -P, then merge)");
  slurm->add_option("--parallel", a->parallel, "--local: shards at a time (default: the machine's cores)")
      ->check(CLI::Range(1, 1024))
      ->needs(local);
  partition->excludes(local);
  time->excludes(local);
  slurm->callback([&action, a] {
    action = [a]() -> int {
      PluginRegistry registry;
      const submit::SubmitResult r = submit::Submit(*a, registry);
      for (const std::string& line : r.lines) fmt::print("{}\n", line);
      return r.exit_code;
    };
  });
}

}  // namespace tracer::cli

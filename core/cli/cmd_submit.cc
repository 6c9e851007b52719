// `tracer submit slurm`: job arrays of shards plus a merge (core/submit/submit.h);
// with --diagnose, of the counterfactual episodes of `tracer diagnose`.

#include <fmt/core.h>

#include <filesystem>

#include "analysis/diagnose/interventional.h"
#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/plugin/registry.h"
#include "core/submit/submit.h"

namespace tracer::cli {

namespace {

// What `--diagnose` selects: the study's database, and within it.
struct DiagnoseArgs {
  std::string db;
  std::int64_t experiment_id = 0;
  std::vector<std::string> conditions, contexts;
};

// The diagnosis is planned (its dry run) before anything is written, so a
// database it refuses never reaches the queue; every shard and the merge
// then select the same experiment by id.
submit::SubmitResult SubmitDiagnosis(const submit::SubmitOptions& o, const DiagnoseArgs& d,
                                     PluginRegistry& registry) {
  if (!std::filesystem::exists(d.db)) throw InputError("--diagnose " + d.db + ": no such database");
  analysis::InterventionOptions plan;
  plan.db = d.db;
  if (d.experiment_id != 0) plan.selector = analysis::ExperimentSelector::Id(d.experiment_id);
  plan.conditions = d.conditions;
  plan.contexts = d.contexts;
  plan.dry_run = true;
  const analysis::InterventionalDiagnosis r = analysis::RunInterventionalDiagnosis(plan, registry);
  submit::DiagnosisSubmission s;
  s.db = d.db;
  s.experiment = r.experiment.name;
  s.spec_hash = r.experiment.spec_hash;
  s.episodes = r.episodes_planned;
  s.arguments = {"--experiment-id", std::to_string(r.experiment.id)};
  for (const std::string& c : d.conditions) s.arguments.insert(s.arguments.end(), {"--condition", c});
  for (const std::string& c : d.contexts) s.arguments.insert(s.arguments.end(), {"--context", c});
  return submit::SubmitDiagnosis(o, s);
}

}  // namespace

void AddSubmitCommand(CLI::App& app, Action& action) {
  auto* submit = app.add_subcommand("submit", "Run a sweep as shards on a scheduler, then merge them");
  submit->require_subcommand(1);
  auto* slurm = submit->add_subcommand(
      "slurm", "Write (and with --now submit) a Slurm job array of N shards plus a dependent merge job; "
               "--local: a script running the shards with xargs -P instead");
  auto a = std::make_shared<submit::SubmitOptions>();
  auto d = std::make_shared<DiagnoseArgs>();
  auto* spec = slurm->add_option("SPEC", a->spec, "Experiment spec, or a training spec (sharded ARS populations)");
  auto* diagnose = slurm->add_option(
      "--diagnose", d->db,
      "Instead of a spec: a study's database, whose `tracer diagnose` counterfactual episodes run as the shards; "
      "the merge job attributes every case into <out>/report");
  spec->excludes(diagnose);
  slurm->add_option("--experiment-id", d->experiment_id, "--diagnose: the experiment (when the database holds several)")
      ->needs(diagnose);
  slurm->add_option("--condition", d->conditions, "--diagnose: examine only these conditions (repeatable)")
      ->needs(diagnose);
  slurm->add_option("--context", d->contexts, "--diagnose: examine only these contexts (repeatable)")->needs(diagnose);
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
  slurm->callback([&action, a, d, spec, diagnose] {
    if (spec->count() + diagnose->count() != 1) throw CLI::ValidationError("SPEC", "give a SPEC or --diagnose DB");
    action = [a, d]() -> int {
      PluginRegistry registry;
      const submit::SubmitResult r = d->db.empty() ? submit::Submit(*a, registry) : SubmitDiagnosis(*a, *d, registry);
      for (const std::string& line : r.lines) fmt::print("{}\n", line);
      return r.exit_code;
    };
  });
}

}  // namespace tracer::cli

#include <fmt/core.h>
#include <unistd.h>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/learning/trainer.h"
#include "core/plugin/registry.h"

namespace tracer::cli {

void AddTrainCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("train", "Train the beta-conditioned high-level policy (ARS) on training contexts");
  struct Args {
    std::string spec, db, checkpoints;
    std::vector<std::string> sets;
    int jobs = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
    bool resume = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("SPEC", a->spec, "Training spec (JSON)")->required();
  cmd->add_option("--db", a->db, "Training-curve database (default results/train_<name>.sqlite)");
  cmd->add_option("--checkpoints", a->checkpoints, "Checkpoint folder (default results/train_<name>/)");
  cmd->add_option("-j,--jobs", a->jobs, "Worker processes")->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", a->resume, "Continue from the checkpoint");
  cmd->add_option("--set", a->sets, "Override a spec value before validation: a.b.0.c=VALUE");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  cmd->callback([&action, a] {
    action = [a]() -> int {
      PluginRegistry registry;
      ExperimentSpec spec;
      learning::TrainingOptions options;
      try {
        spec = LoadSpec(a->spec, a->sets, registry, SpecKind::kTraining);
        options = learning::ParseTrainingOptions(spec);
      } catch (const InputError& e) {
        fmt::print(stderr, "{}: invalid: {}\n", a->spec, e.what());
        return 1;
      }
      learning::TrainRunOptions run;
      run.db = a->db.empty() ? std::filesystem::path("results") / ("train_" + spec.name + ".sqlite")
                             : std::filesystem::path(a->db);
      run.checkpoint_dir = a->checkpoints.empty() ? std::filesystem::path("results") / ("train_" + spec.name)
                                                  : std::filesystem::path(a->checkpoints);
      run.jobs = a->jobs;
      run.resume = a->resume;
      if (!a->quiet)
        run.on_progress = [](const learning::TrainProgress& p) {
          fmt::print(stderr, "[iteration {}/{}] mean return {:.3f}  max {:.3f}  falls {}/{}  elapsed {:.0f} s  eta {:.0f} s\n",
                     p.iteration, p.iterations, p.mean_return, p.max_return, p.falls, p.episodes, p.elapsed_s, p.eta_s);
        };
      const learning::TrainSummary s = learning::Train(spec, options, registry, run);
      fmt::print("trained {} iterations in {:.0f} s; policy written to {}\n", s.iterations_done, s.wall_time_s,
                 s.policy_file.string());
      return 0;
    };
  });
}

}  // namespace tracer::cli

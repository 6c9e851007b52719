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
    std::string spec, db, checkpoints, shard_dir;
    std::vector<std::string> sets;
    int jobs = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
    int task_index = -1, task_count = 0;
    std::int64_t seed = -1;
    bool resume = false, quiet = false, gather = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("SPEC", a->spec, "Training spec (JSON)")->required();
  cmd->add_option("--db", a->db, "Training-curve database (default results/train_<name>.sqlite)");
  cmd->add_option("--checkpoints", a->checkpoints, "Checkpoint folder (default results/train_<name>/)");
  cmd->add_option("-j,--jobs", a->jobs, "Worker processes")->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", a->resume, "Continue from the checkpoint");
  cmd->add_option("--set", a->sets, "Override a spec value before validation: a.b.0.c=VALUE");
  cmd->add_option("--seed", a->seed,
                  "Training seed (the same as --set training.seed=S: part of the run's identity, recorded in the "
                  "policy file's metadata)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{9000000000000000}));
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  auto* index = cmd->add_option("--task-index", a->task_index,
                                "Sharded ARS: evaluate only this task's rollouts (index % N == I) of the next "
                                "iteration and write them to --shard-dir; no update")
                    ->check(CLI::NonNegativeNumber);
  auto* count = cmd->add_option("--task-count", a->task_count, "Number of tasks N of a sharded iteration")
                    ->check(CLI::PositiveNumber);
  auto* gather = cmd->add_flag("--gather", a->gather,
                               "Sharded ARS: read the N task results of the next iteration and apply the update");
  cmd->add_option("--shard-dir", a->shard_dir, "Where task results go (default <checkpoints>/shards)");
  index->needs(count)->excludes(gather);
  gather->needs(count);
  count->excludes("--resume");
  cmd->callback([&action, a] {
    action = [a]() -> int {
      PluginRegistry registry;
      std::vector<std::string> sets = a->sets;
      if (a->seed >= 0) sets.push_back("training.seed=" + std::to_string(a->seed));
      const ExperimentSpec spec = LoadSpec(a->spec, sets, registry, SpecKind::kTraining);
      const learning::TrainingOptions options = learning::ParseTrainingOptions(spec);
      learning::TrainRunOptions run;
      run.db = a->db.empty() ? std::filesystem::path("results") / ("train_" + spec.name + ".sqlite")
                             : std::filesystem::path(a->db);
      run.checkpoint_dir = a->checkpoints.empty() ? std::filesystem::path("results") / ("train_" + spec.name)
                                                  : std::filesystem::path(a->checkpoints);
      run.jobs = a->jobs;
      run.resume = a->resume;
      run.task_count = std::max(1, a->task_count);
      run.task_index = std::max(0, a->task_index);
      run.shard_dir = a->shard_dir.empty() ? run.checkpoint_dir / "shards" : std::filesystem::path(a->shard_dir);
      if (a->task_index >= 0 && a->task_index >= a->task_count) {
        fmt::print(stderr, "error: --task-index {} is not below --task-count {}\n", a->task_index, a->task_count);
        return 2;
      }
      if (!a->quiet)
        run.on_progress = [](const learning::TrainProgress& p) {
          fmt::print(stderr, "[iteration {}/{}] mean return {:.3f}  max {:.3f}  falls {}/{}{}  elapsed {:.0f} s  eta {:.0f} s\n",
                     p.iteration, p.iterations, p.mean_return, p.max_return, p.falls, p.episodes,
                     p.failures ? fmt::format("  failed {}", p.failures) : std::string(), p.elapsed_s, p.eta_s);
        };
      if (a->task_index >= 0) {
        const learning::TrainSummary s = learning::EvaluateShard(spec, options, registry, run);
        if (s.iterations_done >= options.iterations)
          fmt::print("training already has {} iterations: nothing to evaluate\n", s.iterations_done);
        else
          fmt::print("evaluated task {} of {} of iteration {} in {:.1f} s; results in {}\n", run.task_index,
                     run.task_count, s.iterations_done, s.wall_time_s, run.shard_dir.string());
        return 0;
      }
      if (a->gather) {
        const int done = learning::GatherShards(spec, options, registry, run).iterations_done;
        fmt::print("{} iterations done; policy written to {}\n", done,
                   (spec.dir / options.output).string());
        return 0;
      }
      const learning::TrainSummary s = learning::Train(spec, options, registry, run);
      fmt::print("trained {} iterations in {:.0f} s; policy written to {}\n", s.iterations_done, s.wall_time_s,
                 s.policy_file.string());
      return 0;
    };
  });
}

}  // namespace tracer::cli

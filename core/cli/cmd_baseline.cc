// `tracer baseline fixed`: the paper's Fixed baseline (core/experiment/fixed_baseline.h);
// `tracer baseline steered`: the best steered constant command of a sweep
// (core/experiment/steered_baseline.h).

#include <fmt/core.h>
#include <unistd.h>

#include "core/cli/commands.h"
#include "core/layers/theta.h"
#include "core/experiment/fixed_baseline.h"
#include "core/experiment/steered_baseline.h"
#include "core/plugin/registry.h"

namespace tracer::cli {

void AddBaselineCommand(CLI::App& app, Action& action) {
  auto* baseline = app.add_subcommand("baseline", "Compute baselines from trained policies");
  baseline->require_subcommand(1);
  auto* fixed = baseline->add_subcommand("fixed", "Mean Balanced command of a policy over the training contexts");
  struct Args {
    std::string training_spec, policy, out, db;
    int jobs = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  };
  auto a = std::make_shared<Args>();
  fixed->add_option("--spec", a->training_spec, "Training spec (its contexts, task and layers)")->required();
  fixed->add_option("--policy", a->policy, "Trained policy file")->required();
  fixed->add_option("--out", a->out, "Output JSON (default: fixed_command.json beside the policy)");
  fixed->add_option("--db", a->db, "Database of the Balanced rollouts (default results/fixed_baseline.sqlite)");
  fixed->add_option("-j,--jobs", a->jobs, "Worker processes")->check(CLI::Range(0, 256));
  fixed->callback([&action, a] {
    action = [a]() -> int {
      PluginRegistry registry;
      const FixedCommand c = DeriveFixedCommand({a->training_spec, a->policy, a->out, a->db, a->jobs, {}}, registry);
      std::string command;
      for (const ThetaComponent& t : kThetaComponents)
        if (const std::string k(t.name); c.file.contains(k))
          command += fmt::format("{}{} = {:.4f}", command.empty() ? "" : ", ", k, c.file[k].get<double>());
      fmt::print("Fixed command {} over {} decisions -> {}\n", command, c.n_decisions, c.out.string());
      return 0;
    };
  });

  auto* steered = baseline->add_subcommand(
      "steered", "The best steered constant command of a sweep: most goals, then the lowest mean Balanced cost");
  struct SteeredArgs {
    std::string db, out, experiment;
  };
  auto s = std::make_shared<SteeredArgs>();
  steered->add_option("--db", s->db, "Database of a sweep whose conditions run the `steered` Strategy")->required();
  steered->add_option("--out", s->out, "Constant command file written (the best condition's v_x, h_body, gait)");
  steered->add_option("--experiment", s->experiment, "Experiment name, when the database holds several");
  steered->callback([&action, s] {
    action = [s]() -> int {
      const SteeredChoice choice = RankSteeredConditions(s->db, s->experiment);
      fmt::print("{:<28} {:>11} {:>20}\n", "condition (" + choice.experiment + ")", "goals", "mean Balanced cost");
      for (const SteeredCandidate& c : choice.ranked)
        fmt::print("{:<28} {:>5}/{:<5} {:>20.5f}\n", c.condition, c.goals, c.episodes, c.mean_balanced_cost);
      fmt::print("best: {} {}\n", choice.ranked.front().condition, choice.ranked.front().command.dump());
      if (!s->out.empty()) {
        WriteSteeredCommand(choice, s->db, s->out);
        fmt::print("-> {}\n", s->out);
      }
      return 0;
    };
  });
}

}  // namespace tracer::cli

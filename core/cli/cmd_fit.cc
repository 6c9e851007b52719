// `tracer fit interaction|objective FIT_SPEC`: the Interaction model and the
// calibrated Objective's regret model from stored sweeps, each chosen on
// validation (core/interaction/fit.h, core/calibration/fit.h).
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/calibration/fit.h"
#include "core/common/error.h"
#include "core/interaction/fit.h"

namespace tracer::cli {

void AddFitCommand(CLI::App& app, Action& action) {
  auto* fit = app.add_subcommand("fit", "Fit a model from stored sweeps");
  auto* cmd = fit->add_subcommand("interaction", "The Interaction model (encoder + response predictor), chosen on validation");
  fit->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  cmd->add_option("FIT_SPEC", *file, "Fit spec (JSON): train_db, validation_db, output, candidates")->required();
  cmd->callback([&action, file] {
    action = [file]() -> int {
      const InteractionFitSpec spec = LoadInteractionFitSpec(*file);
      const InteractionFitSummary s = FitInteraction(spec);
      fmt::print("{:<10} {:>3} {:>9}  {:>14} {:>14}\n", "class", "K", "lambda", "val. error", "no history");
      for (std::size_t i = 0; i < s.validation.size(); ++i) {
        const auto& [c, e] = s.validation[i];
        fmt::print("{:<10} {:>3} {:>9.3g}  {:>14.4f} {:>14.4f}{}\n", c.model_class, c.history_intervals,
                   c.ridge_lambda, e.history, e.no_history, i == s.chosen ? "  <- chosen" : "");
      }
      fmt::print("{} training decisions; wrote {}\n", s.train_rows, s.output.string());
      return 0;
    };
  });

  auto* obj = fit->add_subcommand("objective", "The calibrated Objective's regret model, chosen on validation");
  auto obj_file = std::make_shared<std::string>();
  obj->add_option("FIT_SPEC", *obj_file, "Fit spec (JSON): train_db, validation_db, output, preferences, candidates")
      ->required();
  obj->callback([&action, obj_file] {
    action = [obj_file]() -> int {
      const calibration::ObjectiveFitSummary s = calibration::FitObjective(calibration::LoadObjectiveFitSpec(*obj_file));
      fmt::print("mean regret on validation ({} contexts x {} candidates of beta):\n", s.validation_contexts,
                 s.n_candidates);
      auto row = [](const calibration::MethodRegret& r, const char* mark) {
        fmt::print("  {:<32} {:>8.4f}  [", r.method, r.mean);
        for (double x : r.per_preference) fmt::print(" {:.4f}", x);
        fmt::print(" ]{}\n", mark);
      };
      for (std::size_t i = 0; i < s.validation.size(); ++i) row(s.validation[i].second, i == s.chosen ? "  <- chosen" : "");
      row(s.anchor, "");
      row(s.direct, "");
      row(s.oracle, "");
      fmt::print("{} training contexts; wrote {}\n", s.train_contexts, s.output.string());
      return 0;
    };
  });
}

}  // namespace tracer::cli

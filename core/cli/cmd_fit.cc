// `tracer fit interaction|objective FIT_SPEC`: the Interaction model and the
// calibrated Objective's regret model from stored sweeps, each chosen on
// validation (core/interaction/fit.h, core/calibration/fit.h).
#include <fmt/core.h>

#include "core/calibration/fit.h"
#include "core/cli/commands.h"
#include "core/interaction/fit.h"

namespace tracer::cli {

void AddFitCommand(CLI::App& app, Action& action) {
  auto* fit = app.add_subcommand("fit", "Fit a model from stored sweeps");
  fit->require_subcommand(1);
  auto add = [&](const char* name, const char* description, std::function<std::string(const std::string&)> run) {
    auto* cmd = fit->add_subcommand(name, description);
    auto file = std::make_shared<std::string>();
    cmd->add_option("FIT_SPEC", *file, "Fit spec (JSON): train_db, validation_db, output, candidates")->required();
    cmd->callback([&action, file, run] {
      action = [file, run]() -> int {
        fmt::print("{}", run(*file));
        return 0;
      };
    });
  };
  add("interaction", "The Interaction model (encoder + response predictor), chosen on validation",
      [](const std::string& f) { return FormatInteractionFit(FitInteraction(LoadInteractionFitSpec(f))); });
  add("objective", "The calibrated Objective's regret model, chosen on validation", [](const std::string& f) {
    return calibration::FormatObjectiveFit(calibration::FitObjective(calibration::LoadObjectiveFitSpec(f)));
  });
}

}  // namespace tracer::cli

#pragma once
// Each `tracer` subcommand registers itself on the CLI11 app. A command's
// callback returns the process exit code: 0 success, 1 invalid input or
// failed work, 2 usage error (CLI11 parse errors).

#include <functional>

#include <CLI/CLI.hpp>

namespace tracer::cli {

/// Set by the chosen subcommand's callback; run after parsing.
using Action = std::function<int()>;

void AddPluginsCommand(CLI::App& app, Action& action);
void AddValidateCommand(CLI::App& app, Action& action);
void AddDbCommand(CLI::App& app, Action& action);
void AddRunCommand(CLI::App& app, Action& action);
void AddBenchCommand(CLI::App& app, Action& action);
void AddReplayCommand(CLI::App& app, Action& action);
void AddReportCommand(CLI::App& app, Action& action);
void AddTrainCommand(CLI::App& app, Action& action);
void AddBaselineCommand(CLI::App& app, Action& action);
void AddMergeCommand(CLI::App& app, Action& action);
void AddSubmitCommand(CLI::App&, Action&);
void AddFitCommand(CLI::App& app, Action& action);

}  // namespace tracer::cli

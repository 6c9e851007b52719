// `tracer`: the command-line front end. Library code never prints; this is
// where results and errors reach the console.

#include <fmt/core.h>

#include <exception>
#include <string>

#include "core/cli/commands.h"
#include "core/common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"TRACER: hierarchical terrain-adaptive quadruped locomotion experiments"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("tracer ") + TRACER_VERSION + " (" + TRACER_GIT_COMMIT + ")");
  tracer::cli::Action action;
  tracer::cli::AddPluginsCommand(app, action);
  tracer::cli::AddValidateCommand(app, action);
  tracer::cli::AddDbCommand(app, action);
  tracer::cli::AddRunCommand(app, action);
  tracer::cli::AddBenchCommand(app, action);
  tracer::cli::AddReportCommand(app, action);
  tracer::cli::AddReplayCommand(app, action);
  tracer::cli::AddDiagnoseCommand(app, action);
  tracer::cli::AddTrainCommand(app, action);
  tracer::cli::AddBaselineCommand(app, action);
  tracer::cli::AddMergeCommand(app, action);
  tracer::cli::AddSubmitCommand(app, action);
  tracer::cli::AddFitCommand(app, action);
  if (const std::string unknown = tracer::cli::UnknownCommandMessage(app, argc, argv); !unknown.empty()) {
    fmt::print(stderr, "error: {}\n", unknown);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    return action ? action() : 2;
  } catch (const tracer::ValidationError& e) {
    fmt::print(stderr, "invalid: {}\n", e.what());
    return 1;
  } catch (const tracer::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 1;
  }
}

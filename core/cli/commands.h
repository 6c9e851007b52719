#pragma once
// Each `tracer` subcommand registers itself on the CLI11 app. A command's
// callback returns the process exit code: 0 success, 1 invalid input or
// failed work, 2 usage error (CLI11 parse errors).

#include <cstdint>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace tracer::cli {

/// Set by the chosen subcommand's callback; run after parsing.
using Action = std::function<int()>;

/// `text` as an integer in [min, max], the whole string in decimal; throws
/// InputError "<option>: expected an integer in [min, max], found '<text>'"
/// (a number too large for 64 bits included: it never saturates).
std::int64_t ParseInteger(const std::string& option, const std::string& text, std::int64_t min, std::int64_t max);

/// A CLI11 check for 64-bit integer options: CLI11 reads them with
/// strtoll, which saturates (99999999999999999999999 would become
/// 2^63 − 1); this refuses what does not fit before it is converted.
extern const CLI::Validator kInteger64;

/// When argv names a subcommand that does not exist ("tracer rnu",
/// "tracer report tabel1"): the message "unknown command ... (did you mean
/// ...?)" for the closest existing one; else empty.
std::string UnknownCommandMessage(const CLI::App& app, int argc, const char* const* argv);

void AddPluginsCommand(CLI::App& app, Action& action);
void AddValidateCommand(CLI::App& app, Action& action);
void AddDbCommand(CLI::App& app, Action& action);
void AddRunCommand(CLI::App& app, Action& action);
void AddBenchCommand(CLI::App& app, Action& action);
void AddReplayCommand(CLI::App& app, Action& action);
void AddDiagnoseCommand(CLI::App& app, Action& action);
void AddReportCommand(CLI::App& app, Action& action);
void AddTrainCommand(CLI::App& app, Action& action);
void AddBaselineCommand(CLI::App& app, Action& action);
void AddMergeCommand(CLI::App& app, Action& action);
void AddSubmitCommand(CLI::App&, Action&);
void AddFitCommand(CLI::App& app, Action& action);

}  // namespace tracer::cli

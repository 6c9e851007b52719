// What every command shares about its own arguments: strict integers and
// "did you mean" for a mistyped subcommand.
#include <charconv>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/common/json_params.h"

namespace tracer::cli {

std::int64_t ParseInteger(const std::string& option, const std::string& text, std::int64_t min, std::int64_t max) {
  std::int64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || v < min || v > max)
    throw InputError(option + ": expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                     "], found '" + text + "'");
  return v;
}

const CLI::Validator kInteger64(
    [](std::string& text) -> std::string {
      std::int64_t v = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, v);
      if (ec != std::errc() || ptr != end) return "expected a 64-bit integer, found '" + text + "'";
      return {};
    },
    "INT64");

std::string UnknownCommandMessage(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* at = &app;
  std::string path = "tracer";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty() || arg[0] == '-') return {};  // options: CLI11 reports those
    std::vector<std::string> names;
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : at->get_subcommands([](const CLI::App*) { return true; })) {
      names.push_back(sub->get_name());
      if (sub->check_name(arg)) next = sub;
    }
    if (next != nullptr) {
      at = next;
      path += " " + arg;
      continue;
    }
    // Only where a subcommand must follow is a bare word a mistyped command.
    if (names.empty() || at->get_require_subcommand_min() == 0) return {};
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    const std::string hint = DidYouMean(arg, names);
    return "unknown command '" + path + " " + arg + "'" + (hint.empty() ? "" : " (" + hint + ")") +
           "; the commands are: " + list;
  }
  return {};
}

}  // namespace tracer::cli

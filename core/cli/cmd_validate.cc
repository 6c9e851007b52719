#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/experiment/spec.h"
#include "core/learning/trainer.h"
#include "core/plugin/registry.h"

namespace tracer::cli {

namespace {

// The contexts the spec's generators made, one line each with its draws.
void PrintGenerated(const ExperimentSpec& spec) {
  if (spec.generated.empty()) return;
  fmt::print("{} of the {} contexts drawn by context_generators (experiment seed {}):\n", spec.generated.size(),
             spec.contexts.size(), spec.seed);
  for (const GeneratedContext& g : spec.generated) {
    std::string values;
    for (const auto& [path, v] : g.values.items())
      values += fmt::format("  {}={}", path, v.is_number_float() ? FormatReal(v.get<double>()) : v.dump());
    fmt::print("  {:<16} {}\n", g.name, values);
  }
}

}  // namespace

void AddValidateCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("validate", "Validate an experiment spec (exit 0 valid, 1 invalid, 2 usage)");
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("SPEC", *file, "Experiment spec (JSON)")->required();
  cmd->add_option("--set", *sets, "Override a spec value before validation: a.b.0.c=VALUE (VALUE is JSON)");
  cmd->callback([&action, file, sets] {
    action = [file, sets]() -> int {
      PluginRegistry registry;
      try {
        const SpecKind kind = DetectSpecKind(*file);
        const ExperimentSpec spec = LoadSpec(*file, *sets, registry, kind);
        if (kind == SpecKind::kTraining) {
          learning::ParseTrainingOptions(spec);
          fmt::print("{}: valid: training spec '{}', {} training contexts\n", *file, spec.name, spec.contexts.size());
          PrintGenerated(spec);
          return 0;
        }
        fmt::print("{}: valid: experiment '{}', {} conditions x {} contexts x {} repeats = {} episodes\n", *file,
                   spec.name, spec.conditions.size(), spec.contexts.size(), spec.repeats,
                   spec.conditions.size() * spec.contexts.size() * static_cast<std::size_t>(spec.repeats));
        PrintGenerated(spec);
        return 0;
      } catch (const InputError& e) {
        fmt::print(stderr, "{}: invalid: {}\n", *file, e.what());
        return 1;
      }
    };
  });
}

}  // namespace tracer::cli

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/common/param_list.h"
#include "core/plugin/registry.h"

namespace tracer::cli {

void AddPluginsCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("plugins", "List the plugins found on the search path with their parameters");
  auto json_out = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json_out, "Print JSON instead of text");
  cmd->callback([&action, json_out] {
    action = [json_out]() -> int {
      PluginRegistry registry;
      const std::vector<std::string> problems = registry.DiscoverAll();
      nlohmann::json out = nlohmann::json::array();
      for (const PluginDescriptor& d : registry.Loaded()) {
        ParamLister lister;
        registry.Create(d.name)->VisitParams(lister);
        nlohmann::json params = nlohmann::json::array();
        for (const ParamEntry& e : lister.entries()) {
          nlohmann::json p = {{"name", e.path}, {"type", e.type}, {"unit", e.unit}, {"description", e.description},
                              {"default", nlohmann::json::parse(e.value)}};
          if (e.has_range) p["range"] = {FormatReal(e.min), FormatReal(e.max)};
          if (!e.choices.empty()) p["choices"] = e.choices;
          params.push_back(p);
        }
        out.push_back({{"name", d.name}, {"layer", ToString(d.layer)}, {"version", d.version},
                       {"build_id", d.build_id}, {"path", d.path.string()}, {"sha256", d.sha256},
                       {"parameters", params}});
      }
      if (*json_out) {
        fmt::print("{}\n", nlohmann::json{{"plugins", out}, {"problems", problems}}.dump(2));
      } else {
        for (const auto& p : out) {
          fmt::print("{:<12} {:<12} v{:<8} {}\n", p["name"].get<std::string>(), p["layer"].get<std::string>(),
                     p["version"].get<std::string>(), p["path"].get<std::string>());
          for (const auto& q : p["parameters"]) {
            std::string range;
            if (q.contains("range")) range = fmt::format(" in [{}, {}]", q["range"][0].get<std::string>(),
                                                         q["range"][1].get<std::string>());
            if (q.contains("choices")) {
              range += " one of";
              for (const auto& c : q["choices"]) range += " " + c.get<std::string>();
            }
            fmt::print("    {:<22} {:<9} [{}] default {}{}  {}\n", q["name"].get<std::string>(),
                       q["type"].get<std::string>(), q["unit"].get<std::string>(), q["default"].dump(), range,
                       q["description"].get<std::string>());
          }
        }
        for (const auto& p : problems) fmt::print(stderr, "warning: {}\n", p);
      }
      return 0;
    };
  });
}

}  // namespace tracer::cli

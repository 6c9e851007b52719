#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/common/param_list.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"

namespace tracer::cli {
namespace {

nlohmann::json ParamsJson(const std::vector<ParamEntry>& entries) {
  nlohmann::json params = nlohmann::json::array();
  for (const ParamEntry& e : entries) {
    nlohmann::json p = {{"name", e.path}, {"type", e.type}, {"unit", e.unit}, {"description", e.description},
                        {"default", nlohmann::json::parse(e.value)}};
    if (e.has_range) p["range"] = {FormatReal(e.min), FormatReal(e.max)};
    if (!e.choices.empty()) p["choices"] = e.choices;
    if (!e.fields.empty()) p["fields"] = ParamsJson(e.fields);
    params.push_back(p);
  }
  return params;
}

void PrintParams(const nlohmann::json& params, const std::string& indent) {
  for (const auto& q : params) {
    std::string range;
    if (q.contains("range"))
      range = fmt::format(" in [{}, {}]", q["range"][0].get<std::string>(), q["range"][1].get<std::string>());
    if (q.contains("choices")) {
      range += " one of";
      for (const auto& c : q["choices"]) range += " " + c.get<std::string>();
    }
    fmt::print("{}{:<22} {:<9} [{}] default {}{}  {}\n", indent, q["name"].get<std::string>(),
               q["type"].get<std::string>(), q["unit"].get<std::string>(), q["default"].dump(), range,
               q["description"].get<std::string>());
    if (q.contains("fields")) PrintParams(q["fields"], indent + "    ");
  }
}

}  // namespace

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
        const nlohmann::json params = ParamsJson(lister.entries());
        out.push_back({{"name", d.name}, {"layer", ToString(d.layer)}, {"version", d.version},
                       {"build_id", d.build_id}, {"path", d.path.string()}, {"sha256", d.sha256},
                       {"parameters", params}});
      }
      // Every context of a spec takes these (docs/simulation.md, section 3).
      TerrainContext context;
      ParamLister context_lister;
      context.VisitParams(context_lister);
      const nlohmann::json context_params = ParamsJson(context_lister.entries());
      if (*json_out) {
        fmt::print("{}\n", nlohmann::json{{"plugins", out}, {"context_parameters", context_params},
                                          {"problems", problems}}
                               .dump(2));
      } else {
        for (const auto& p : out) {
          fmt::print("{:<12} {:<12} v{:<8} {}\n", p["name"].get<std::string>(), p["layer"].get<std::string>(),
                     p["version"].get<std::string>(), p["path"].get<std::string>());
          PrintParams(p["parameters"], "    ");
        }
        fmt::print("context parameters (every entry of `contexts`; docs/simulation.md section 3)\n");
        PrintParams(context_params, "    ");
        for (const auto& p : problems) fmt::print(stderr, "warning: {}\n", p);
      }
      return 0;
    };
  });
}

}  // namespace tracer::cli

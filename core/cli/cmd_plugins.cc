#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/common/param_list.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"

namespace tracer::cli {

void AddPluginsCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("plugins", "List the plugins found on the search path with their parameters");
  auto json_out = std::make_shared<bool>(false);
  auto markdown_out = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json_out, "Print JSON instead of text");
  cmd->add_flag("--markdown", *markdown_out,
                "Print each plugin's parameter table as its README holds it (between the README's "
                "'parameters' markers)")
      ->excludes(cmd->get_option("--json"));
  cmd->callback([&action, json_out, markdown_out] {
    action = [json_out, markdown_out]() -> int {
      PluginRegistry registry;
      const std::vector<std::string> problems = registry.DiscoverAll();
      nlohmann::json out = nlohmann::json::array();
      for (const PluginDescriptor& d : registry.Loaded()) {
        ParamLister lister;
        registry.Create(d.name)->VisitParams(lister);
        const nlohmann::json params = ParamEntriesJson(lister.entries());
        out.push_back({{"name", d.name}, {"layer", ToString(d.layer)}, {"version", d.version},
                       {"build_id", d.build_id}, {"path", d.path.string()}, {"sha256", d.sha256},
                       {"parameters", params}});
      }
      // Every context of a spec takes these (docs/simulation.md, section 3).
      TerrainContext context;
      ParamLister context_lister;
      context.VisitParams(context_lister);
      const nlohmann::json context_params = ParamEntriesJson(context_lister.entries());
      if (*markdown_out) {
        for (const auto& p : out)
          fmt::print("## {} ({})\n\n{}\n", p["name"].get<std::string>(), p["layer"].get<std::string>(),
                     p["parameters"].empty() ? std::string("No parameters.\n") : ParamTableMarkdown(p["parameters"]));
      } else if (*json_out) {
        fmt::print("{}\n", nlohmann::json{{"plugins", out}, {"context_parameters", context_params},
                                          {"problems", problems}}
                               .dump(2));
      } else {
        for (const auto& p : out) {
          fmt::print("{:<12} {:<12} v{:<8} {}\n", p["name"].get<std::string>(), p["layer"].get<std::string>(),
                     p["version"].get<std::string>(), p["path"].get<std::string>());
          fmt::print("{}", FormatParamEntries(p["parameters"], "    "));
        }
        fmt::print("context parameters (every entry of `contexts`; docs/simulation.md section 3)\n");
        fmt::print("{}", FormatParamEntries(context_params, "    "));
        for (const auto& p : problems) fmt::print(stderr, "warning: {}\n", p);
      }
      return 0;
    };
  });
}

}  // namespace tracer::cli

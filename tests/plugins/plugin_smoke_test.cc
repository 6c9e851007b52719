#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/common/param_list.h"
#include "core/common/json_params.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

TEST(PluginSmokeTest, EveryBuiltPluginConfiguresResetsAndRunsOneStep) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const auto problems = registry.DiscoverAll();
  EXPECT_TRUE(problems.empty()) << problems.front();
  const auto plugins = registry.Loaded();
  ASSERT_GE(plugins.size(), 4u);

  const RobotModel robot = RobotModel::FromUrdfFile(fs::path(TRACER_SOURCE_DIR) / "experiments/robots/go2.urdf");
  const TerrainMap terrain = TerrainMap::Flat();
  LayerConfig config;
  config.robot = &robot;
  EpisodeSetup episode;
  episode.terrain = &terrain;
  episode.task.p_W_goal_m = {3.0, 0.0};

  RobotState x;
  x.q_rad = robot.home_q_rad();
  x.qd_radps = Eigen::VectorXd::Zero(robot.num_joints());
  x.p_W_base_m = {0.0, 0.0, robot.nominal_standing_height_m()};
  x.foot_contact = {true, true, true, true};
  Observation o;
  o.goal_B_m = {3.0, 0.0};
  o.goal_distance_m = 3.0;

  // Plugins with required parameters (e.g. a policy file) get them from
  // this fixture; every other plugin runs on its defaults.
  const nlohmann::json smoke_params = nlohmann::json::parse(
      std::ifstream(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/plugin_smoke_params.json"));
  config.spec_dir = fs::path(TRACER_SOURCE_DIR);

  for (const PluginDescriptor& d : plugins) {
    SCOPED_TRACE(d.name);
    LayerPtr<Layer> layer = registry.Create(d.name);
    const nlohmann::json params = smoke_params.value(d.name, nlohmann::json::object());
    std::vector<ValidationIssue> issues;
    JsonParamReader reader(&params, "plugin_smoke_params.json", "/" + d.name, &issues);
    layer->VisitParams(reader);
    reader.ReportUnknownKeys();
    EXPECT_TRUE(issues.empty()) << (issues.empty() ? "" : issues[0].ToString());
    ParamLister lister;
    layer->VisitParams(lister);
    for (const ParamEntry& e : lister.entries()) EXPECT_FALSE(e.description.empty()) << e.path;

    layer->Configure(config);
    layer->Reset(episode);
    switch (d.layer) {
      case LayerKind::kObjective: {
        auto* obj = dynamic_cast<ObjectiveLayer*>(layer.get());
        ASSERT_NE(obj, nullptr);
        EXPECT_NO_THROW(obj->Select(episode.task, Preference::Balanced(), episode.context));
        break;
      }
      case LayerKind::kInteraction: {
        auto* inter = dynamic_cast<InteractionLayer*>(layer.get());
        ASSERT_NE(inter, nullptr);
        InteractionHistory h;
        h.observations.push_back(o);
        EXPECT_NO_THROW(inter->Infer(h));
        break;
      }
      case LayerKind::kStrategy: {
        auto* s = dynamic_cast<StrategyLayer*>(layer.get());
        ASSERT_NE(s, nullptr);
        EXPECT_TRUE(s->Act(o, episode.task, Conditioning::Balanced(), {}).IsFinite());
        break;
      }
      case LayerKind::kExecution: {
        auto* e = dynamic_cast<ExecutionLayer*>(layer.get());
        ASSERT_NE(e, nullptr);
        const JointTorques u = e->Control(x, StrategyAction{});
        EXPECT_EQ(u.tau_Nm.size(), robot.num_joints());
        break;
      }
    }
  }
}

// A plugin links the layer interfaces and what its own job needs: the nmpc
// plugin no simulator. Its simulator-linked benchmarks are the tool
// `tracer-bench-nmpc`, which `tracer bench` finds next to itself and runs.
// The parameter table between a README's markers, or "" when it has none.
std::string DocumentedParamTable(const fs::path& readme) {
  std::ifstream in(readme);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string begin = "<!-- parameters: tracer plugins --markdown -->\n";
  const std::string end = "<!-- end of parameters -->";
  const std::size_t b = text.find(begin);
  const std::size_t e = text.find(end, b == std::string::npos ? 0 : b);
  if (b == std::string::npos || e == std::string::npos) return "";
  return text.substr(b + begin.size(), e - b - begin.size());
}

TEST(PluginReadmeTest, EveryPluginsReadmeHoldsTheParameterTableThePluginLists) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  registry.DiscoverAll();
  int checked = 0;
  for (const PluginDescriptor& d : registry.Loaded()) {
    SCOPED_TRACE(d.name);
    const fs::path readme = fs::path(TRACER_SOURCE_DIR) / "plugins" / ToString(d.layer) / d.name / "README.md";
    ASSERT_TRUE(fs::exists(readme)) << "every shipped plugin has a README: " << readme;
    ParamLister lister;
    registry.Create(d.name)->VisitParams(lister);
    const nlohmann::json params = ParamEntriesJson(lister.entries());
    const std::string want = params.empty() ? "No parameters.\n" : ParamTableMarkdown(params);
    EXPECT_EQ(DocumentedParamTable(readme), want)
        << readme << " must hold, between '<!-- parameters: tracer plugins --markdown -->' and "
        << "'<!-- end of parameters -->', what `tracer plugins --markdown` prints for " << d.name;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(BenchToolTest, TheNmpcBenchmarksRunThroughTheirToolAndThePluginLinksNoSimulator) {
  const std::string plugin = std::string(TRACER_PLUGIN_DIR) + "/tracer_nmpc.so";
  const std::string tracer = std::string(TRACER_BINARY_DIR) + "/bin/tracer";
  auto output = [](const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[512];
      while (std::fgets(buf, sizeof buf, p)) out += buf;
      ::pclose(p);
    }
    return out;
  };
  const std::string needed = output("readelf -d " + plugin + " 2>&1");
  ASSERT_NE(needed.find("NEEDED"), std::string::npos) << needed;
  EXPECT_EQ(needed.find("Bullet"), std::string::npos) << needed;
  EXPECT_EQ(needed.find("tracer_sim"), std::string::npos) << needed;
  const std::string list = output(tracer + " bench --list");
  EXPECT_NE(list.find("closed-loop    tracer-bench-nmpc"), std::string::npos) << list;
  const nlohmann::json r = nlohmann::json::parse(
      output(tracer + " bench closed-loop --seconds 0.4 --json --robot " + std::string(TRACER_SOURCE_DIR) +
             "/experiments/robots/go2.urdf"),
      nullptr, false);
  ASSERT_TRUE(r.is_object()) << r.dump();
  EXPECT_GT(r.value("realtime_factor", 0.0), 0.0) << r.dump();
  EXPECT_EQ(r.value("sim_time_s", 0.0), 0.4) << r.dump();
}

}  // namespace
}  // namespace tracer

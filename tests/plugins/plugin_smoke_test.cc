#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/common/json_params.h"
#include "core/experiment/runner.h"
#include "core/experiment/spec.h"
#include "core/experiment/steered_baseline.h"
#include "core/store/result_store.h"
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

// The steered baseline: ω_z = clip(k · bearing) towards the goal, the other
// components constant; a Fixed command file gives v_x, h_body and gait, and
// its ω_z is not used.
LayerPtr<StrategyLayer> SteeredWith(PluginRegistry& registry, const nlohmann::json& params,
                                    const fs::path& spec_dir = {}) {
  registry.Resolve("steered", LayerKind::kStrategy);
  LayerPtr<StrategyLayer> s = registry.CreateAs<StrategyLayer>("steered");
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&params, "steered.json", "", &issues);
  s->VisitParams(reader);
  reader.ReportUnknownKeys();
  EXPECT_TRUE(issues.empty()) << issues.front().pointer << ": expected " << issues.front().expected;
  LayerConfig config;
  config.spec_dir = spec_dir;
  s->Configure(config);
  return s;
}

Observation GoalAt(double x, double y) {
  Observation o;
  o.goal_B_m = {x, y};
  o.goal_distance_m = std::hypot(x, y);
  return o;
}

TEST(SteeredStrategyTest, TurnsTowardsTheGoalInProportionToTheBearingWithinItsLimit) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  auto s = SteeredWith(registry, {{"v_x_mps", 0.4}, {"body_height_m", 0.26}, {"heading_gain_per_s", 2.0},
                                  {"max_yaw_rate_radps", 0.3}});
  const auto act = [&](double x, double y) { return s->Act(GoalAt(x, y), {}, Conditioning::Balanced(), {}); };
  // Goal 0.1 rad to the left: ω_z = 2 · 0.1; to the right, the mirror.
  const double b = 0.1;
  EXPECT_NEAR(act(std::cos(b), std::sin(b)).omega_z_radps, 0.2, 1e-12);
  EXPECT_NEAR(act(std::cos(b), -std::sin(b)).omega_z_radps, -0.2, 1e-12);
  // Behind on the left: the limit.
  EXPECT_DOUBLE_EQ(act(-1.0, 0.5).omega_z_radps, 0.3);
  EXPECT_DOUBLE_EQ(act(2.0, 0.0).omega_z_radps, 0.0);
  const StrategyAction a = act(1.0, 1.0);
  EXPECT_DOUBLE_EQ(a.v_x_mps, 0.4);
  EXPECT_DOUBLE_EQ(a.body_height_m, 0.26);
  EXPECT_FALSE(a.swing_height_m.has_value()) << "unset gait components stay the Execution's";
}

TEST(SteeredStrategyTest, TakesTheFixedCommandsSpeedHeightAndGaitButNotItsYawRate) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_steered_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "fixed.json") << R"({"v_x_mps": 0.35, "omega_z_radps": -0.027, "body_height_m": 0.27,
                                          "swing_height_m": 0.09, "gait_period_s": 0.5, "duty_factor": 0.62})";
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  auto s = SteeredWith(registry, {{"file", (dir / "fixed.json").string()}}, dir);
  const StrategyAction a = s->Act(GoalAt(3.0, 0.0), {}, Conditioning::Balanced(), {});
  EXPECT_DOUBLE_EQ(a.v_x_mps, 0.35);
  EXPECT_DOUBLE_EQ(a.body_height_m, 0.27);
  EXPECT_DOUBLE_EQ(*a.swing_height_m, 0.09);
  EXPECT_DOUBLE_EQ(*a.duty_factor, 0.62);
  EXPECT_DOUBLE_EQ(a.omega_z_radps, 0.0) << "goal straight ahead: no turn, whatever the file's mean ω_z";
  // A bad file is refused with its name and JSON pointer.
  std::ofstream(dir / "bad.json") << R"({"v_x_mps": 3.0, "body_height_m": 0.27})";
  try {
    SteeredWith(registry, {{"file", (dir / "bad.json").string()}}, dir);
    ADD_FAILURE() << "a v_x of 3 m/s was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /v_x_mps: expected a number in [-1, 1]"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// `tracer baseline steered`: the ranking of a sweep's steered conditions
// (goal rate, then the mean over contexts of the mean over episodes of
// β_bal · C̄) recomputed here from the decision rows, and the best one's
// constant command written for the steered and residual Strategies.
TEST(SteeredBaselineTest, RanksTheSteeredConditionsAndWritesTheBestCommand) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_steered_rank_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const fs::path spec_file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/report_tiny.json";
  std::vector<std::string> overrides;
  const std::vector<double> speeds = {0.1, 0.45, 0.3};
  for (std::size_t i = 0; i < speeds.size(); ++i)
    overrides.push_back("conditions." + std::to_string(i) + ".strategy={\"plugin\": \"steered\", \"params\": " +
                        "{\"v_x_mps\": " + std::to_string(speeds[i]) + ", \"swing_height_m\": 0.08}}");
  overrides.push_back("conditions.0.role=null");
  RunOptions run;
  run.db = dir / "grid.sqlite";
  run.jobs = 1;
  RunSweep(LoadSpec(spec_file, overrides, registry), registry, run);

  const SteeredChoice choice = RankSteeredConditions(run.db);
  ASSERT_EQ(choice.ranked.size(), 3u) << "the constant conditions are not candidates";
  auto store = ResultStore::Open(run.db, ResultStore::Access::kReadOnly);
  std::map<std::string, std::map<std::string, std::vector<double>>> costs;  // condition → context → episodes
  std::map<std::string, std::int64_t> goals;
  const QueryResult episodes = store->Query("SELECT episode_id, condition, context, outcome FROM v_episode");
  for (const auto& e : episodes.rows) {
    const QueryResult d = store->Query("SELECT c_m, c_s, c_e FROM decision WHERE episode_id = :e", {{":e", e[0]}});
    double sum = 0.0;
    for (const auto& r : d.rows) sum += std::get<double>(r[0]) + std::get<double>(r[1]) + std::get<double>(r[2]);
    const std::string condition = std::get<std::string>(e[1]);
    costs[condition][std::get<std::string>(e[2])].push_back(sum / 3.0 / static_cast<double>(d.rows.size()));
    goals[condition] += std::get<std::string>(e[3]) == "goal";
  }
  double previous = -1.0;
  for (const SteeredCandidate& c : choice.ranked) {
    double over_contexts = 0.0;
    for (const auto& [context, values] : costs.at(c.condition)) {
      double mean = 0.0;
      for (double v : values) mean += v / static_cast<double>(values.size());
      over_contexts += mean / static_cast<double>(costs.at(c.condition).size());
    }
    EXPECT_NEAR(c.mean_balanced_cost, over_contexts, 1e-12) << c.condition;
    EXPECT_EQ(c.goals, goals.at(c.condition));
    EXPECT_EQ(c.episodes, 2);
    EXPECT_EQ(c.command["swing_height_m"], 0.08);
    EXPECT_FALSE(c.command.contains("omega_z_radps")) << "ω_z is steered, not a constant";
    // Same goal rate here (the joint-PD robot stands): ordered by cost.
    EXPECT_EQ(c.goals, choice.ranked.front().goals);
    EXPECT_GE(c.mean_balanced_cost, previous);
    previous = c.mean_balanced_cost;
  }
  WriteSteeredCommand(choice, run.db, dir / "steered.json");
  std::ifstream in(dir / "steered.json");
  EXPECT_EQ(nlohmann::json::parse(in), choice.ranked.front().command);
  EXPECT_THROW(WriteSteeredCommand(choice, run.db, run.db), InputError) << "the database is never overwritten";

  RunOptions plain = run;
  plain.db = dir / "constant.sqlite";
  RunSweep(LoadSpec(spec_file, {}, registry), registry, plain);
  try {
    RankSteeredConditions(plain.db);
    ADD_FAILURE() << "a sweep without steered conditions was ranked";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("constant.sqlite: experiment 'report_tiny' has no episode of a `steered` "
                                         "condition"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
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

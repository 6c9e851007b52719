// Named per-decision signals a plugin emits (Layer::EmitSignal) reach the
// database through worker processes: one `decision_signal` row per
// (decision, layer, name) with the last value emitted, readable through
// `v_decision_signal`; an invalid name fails the episode, naming the layer.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

TEST(DecisionSignalsTest, EmittedSignalsAreStoredPerDecisionAndABadNameFailsTheEpisode) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_signals_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string plugin = std::string(FIXTURE_PLUGIN_DIR) + "/tracer_signal_strategy.so";
  const std::string text = R"({
    "name": "signals", "seed": 3, "robot": ")" + std::string(TRACER_SOURCE_DIR) + R"(/experiments/robots/go2.urdf",
    "task": {"goal_distance_m": 1.0, "timeout_s": 1.0},
    "execution": {"plugin": "joint_pd"},
    "contexts": [{"name": "flat", "terrain": {"type": "flat"}}],
    "condition_defaults": {"objective": {"plugin": "anchor"}, "interaction": {"plugin": "none"}},
    "conditions": [
      {"name": "ok", "strategy": {"plugin": "signal_strategy", "path": ")" + plugin + R"("}},
      {"name": "bad", "strategy": {"plugin": "signal_strategy", "path": ")" + plugin + R"(",
                                   "params": {"bad_name": true}}}]})";
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec = LoadSpecText(text, dir / "signals.json", {}, registry);
  RunOptions o;
  o.db = dir / "signals.sqlite";
  o.jobs = 2;  // through the worker processes' record codec
  RunSweep(spec, registry, o);

  auto store = ResultStore::Open(o.db, ResultStore::Access::kReadOnly);
  const QueryResult ok = store->Query(
      "SELECT s.step, s.layer, s.name, s.value, d.goal_distance_m, s.experiment, s.context FROM v_decision_signal s "
      "LEFT JOIN decision d ON d.episode_id = s.episode_id AND d.step = s.step - 1 WHERE s.condition = 'ok' "
      "ORDER BY s.step, s.name");
  const QueryResult decisions = store->Query("SELECT count(*) FROM v_decision WHERE condition = 'ok'");
  const auto n = std::get<std::int64_t>(decisions.rows[0][0]);
  ASSERT_EQ(n, 5);  // 1 s of 0.2 s decisions
  ASSERT_EQ(ok.rows.size(), static_cast<std::size_t>(2 * n));
  for (std::size_t i = 0; i < ok.rows.size(); ++i) {
    const auto& r = ok.rows[i];
    const auto step = std::get<std::int64_t>(r[0]);
    EXPECT_EQ(std::get<std::string>(r[1]), "strategy");
    EXPECT_EQ(std::get<std::string>(r[5]), "signals");
    EXPECT_EQ(std::get<std::string>(r[6]), "flat");
    const std::string name = std::get<std::string>(r[2]);
    const double value = std::get<double>(r[3]);
    if (name == "decision_index") {
      EXPECT_EQ(value, static_cast<double>(step));  // the last value emitted, not the first (-1)
    } else {
      ASSERT_EQ(name, "goal_distance_m");
      // What the Strategy observed: the goal distance at the end of the
      // previous decision (1 m before the first).
      EXPECT_NEAR(value, step == 0 ? 1.0 : std::get<double>(r[4]), 1e-9) << "step " << step;
    }
  }
  const QueryResult bad = store->Query(
      "SELECT status, failure_reason FROM v_episode WHERE condition = 'bad'");
  ASSERT_EQ(bad.rows.size(), 1u);
  EXPECT_EQ(std::get<std::string>(bad.rows[0][0]), "failed");
  const std::string why = std::get<std::string>(bad.rows[0][1]);
  EXPECT_NE(why.find("strategy layer"), std::string::npos) << why;
  EXPECT_NE(why.find("signal name 'Bad Name'"), std::string::npos) << why;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

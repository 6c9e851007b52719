// `tracer baseline fixed` averages the Balanced command over the training
// contexts, and the `constant` Strategy replays it from the file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common/json_params.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

TEST(FixedBaselineTest, AveragesBalancedCommandAndConstantReplaysIt) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_baseline_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string src = TRACER_SOURCE_DIR;
  const std::string cmd = std::string(TRACER_BINARY_DIR) + "/bin/tracer baseline fixed --spec " + src +
                          "/tests/fixtures/specs/train_tiny.json --policy " + src +
                          "/tests/fixtures/policies/tiny_policy.json --out " + (dir / "fixed.json").string() +
                          " --db " + (dir / "b.sqlite").string() + " -j 2 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "fixed.json"));
  // Two training contexts, 0.6 s episodes at 0.2 s decisions: 6 decisions.
  EXPECT_EQ(j["provenance"]["n_episodes"], 2);
  EXPECT_EQ(j["provenance"]["n_decisions"], 6);
  EXPECT_EQ(j["provenance"]["policy_sha256"].get<std::string>().size(), 64u);
  // The mean of the logged commands, recomputed from the rows directly.
  auto store = ResultStore::Open(dir / "b.sqlite", ResultStore::Access::kReadOnly);
  const auto rows = store->Query("SELECT v_x_mps, body_height_m FROM decision").rows;
  double vx = 0, h = 0;
  for (const auto& r : rows) {
    vx += std::get<double>(r[0]) / rows.size();
    h += std::get<double>(r[1]) / rows.size();
  }
  EXPECT_NEAR(j["v_x_mps"].get<double>(), vx, 1e-12);
  EXPECT_NEAR(j["body_height_m"].get<double>(), h, 1e-12);

  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  registry.Resolve("constant", LayerKind::kStrategy);
  auto s = registry.CreateAs<StrategyLayer>("constant");
  const nlohmann::json params = {{"file", (dir / "fixed.json").string()}};
  std::vector<ValidationIssue> issues;
  JsonParamReader reader(&params, "", "", &issues);
  s->VisitParams(reader);
  ASSERT_TRUE(issues.empty());
  s->Configure(LayerConfig{});
  const StrategyAction a = s->Act({}, {}, Conditioning::Balanced(), {});
  EXPECT_EQ(a.v_x_mps, j["v_x_mps"].get<double>());
  EXPECT_EQ(a.omega_z_radps, j["omega_z_radps"].get<double>());
  EXPECT_EQ(a.body_height_m, j["body_height_m"].get<double>());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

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

// The Balanced rollouts are cached in the baseline's database: a retrained
// policy at the same path must get its own rollouts, not resume (or average
// in) the old policy's.
TEST(FixedBaselineTest, CacheIsKeyedOnThePolicysContents) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_baseline_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string src = TRACER_SOURCE_DIR;
  fs::copy_file(src + "/tests/fixtures/policies/tiny_policy.json", dir / "policy.json");
  const std::string cmd = std::string(TRACER_BINARY_DIR) + "/bin/tracer baseline fixed --spec " + src +
                          "/tests/fixtures/specs/train_tiny.json --policy " + (dir / "policy.json").string() +
                          " --out " + (dir / "fixed.json").string() + " --db " + (dir / "b.sqlite").string() +
                          " -j 2 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const nlohmann::json first = nlohmann::json::parse(std::ifstream(dir / "fixed.json"));
  // "Retrain": the same path, other contents.
  nlohmann::json policy = nlohmann::json::parse(std::ifstream(dir / "policy.json"));
  policy["metadata"]["iterations_done"] = 99;
  std::ofstream(dir / "policy.json", std::ios::trunc) << policy.dump(1);
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const nlohmann::json second = nlohmann::json::parse(std::ifstream(dir / "fixed.json"));
  EXPECT_NE(first["provenance"]["policy_sha256"], second["provenance"]["policy_sha256"]);
  EXPECT_NE(first["provenance"]["rollout_spec_hash"], second["provenance"]["rollout_spec_hash"]);
  EXPECT_EQ(second["provenance"]["n_episodes"], 2) << "only the new policy's rollouts are averaged";
  auto store = ResultStore::Open(dir / "b.sqlite", ResultStore::Access::kReadOnly);
  EXPECT_EQ(std::get<std::int64_t>(store->Query("SELECT count(*) FROM experiment").rows[0][0]), 2);
  EXPECT_EQ(std::get<std::int64_t>(store->Query("SELECT count(*) FROM episode").rows[0][0]), 4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

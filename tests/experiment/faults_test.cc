// Crash isolation: a plugin that segfaults, aborts, throws, hangs or returns
// NaN fails only its own episode, which is stored with the reason; the sweep
// completes.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

TEST(FaultIsolationTest, EachFaultFailsOnlyItsEpisodeWithItsReason) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_faults_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<std::string> sets;
  for (int i = 0; i < 6; ++i)
    sets.push_back("conditions." + std::to_string(i) + ".strategy.path=\"" + FIXTURE_PLUGIN_DIR +
                   "/tracer_faulty_strategy.so\"");
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec = LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/faults.json", sets, registry);
  RunOptions o;
  o.db = dir / "faults.sqlite";
  o.jobs = 2;
  o.episode_budget_s = 1.5;
  const RunSummary s = RunSweep(spec, registry, o);
  EXPECT_EQ(s.ran, 6);
  EXPECT_EQ(s.failed, 5);

  auto store = ResultStore::Open(o.db, ResultStore::Access::kReadOnly);
  const QueryResult r = store->Query(
      "SELECT k.name, e.status, e.outcome, coalesce(e.failure_reason, '') FROM episode e JOIN condition k "
      "USING (condition_id) ORDER BY k.condition_id");
  ASSERT_EQ(r.rows.size(), 6u);
  auto row = [&](int i, int col) { return std::get<std::string>(r.rows[i][col]); };
  EXPECT_EQ(row(0, 0), "none");
  EXPECT_EQ(row(0, 1), "done");
  EXPECT_EQ(row(0, 2), "timeout");  // the task's time limit: the robot only stands

  EXPECT_EQ(row(1, 1), "failed");
  EXPECT_NE(row(1, 3).find("SIGSEGV"), std::string::npos) << row(1, 3);
  EXPECT_NE(row(1, 3).find("strategy layer"), std::string::npos) << row(1, 3);
  EXPECT_EQ(row(2, 1), "failed");
  EXPECT_NE(row(2, 3).find("SIGABRT"), std::string::npos) << row(2, 3);
  EXPECT_EQ(row(3, 1), "failed");
  EXPECT_NE(row(3, 3).find("strategy layer: fixture fault: policy weights corrupted"), std::string::npos) << row(3, 3);
  EXPECT_EQ(row(4, 1), "timeout");
  EXPECT_NE(row(4, 3).find("wall-clock budget"), std::string::npos) << row(4, 3);
  EXPECT_NE(row(4, 3).find("strategy layer"), std::string::npos) << row(4, 3);
  EXPECT_EQ(row(5, 1), "failed");
  EXPECT_NE(row(5, 3).find("non-finite action"), std::string::npos) << row(5, 3);
  const QueryResult check = store->Query("PRAGMA integrity_check");
  ASSERT_EQ(check.rows.size(), 1u);
  EXPECT_EQ(std::get<std::string>(check.rows[0][0]), "ok");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

// Shards (--task-index/--task-count) merged with `tracer merge` equal a
// single-process run in every table and column but the wall-clock ones (an
// nmpc sweep with a condition that fails on purpose); merging twice adds
// nothing; shards of another spec, or of other inputs, are refused.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/error.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

TEST(ShardMergeTest, MergedShardsEqualASingleRun) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_shards_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const fs::path file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/equality_nmpc.json";
  const std::string faulty =
      "conditions.1.strategy.path=\"" + std::string(FIXTURE_PLUGIN_DIR) + "/tracer_faulty_strategy.so\"";
  const ExperimentSpec spec = LoadSpec(file, {"repeats=2", faulty}, registry);
  auto run = [&](const fs::path& db, int index, int count) {
    RunOptions o;
    o.db = db;
    o.jobs = 1;
    o.task_index = index;
    o.task_count = count;
    return RunSweep(spec, registry, o);
  };
  run(dir / "single.sqlite", 0, 1);
  int ran = 0;
  for (int i = 0; i < 3; ++i) ran += run(dir / ("shard" + std::to_string(i) + ".sqlite"), i, 3).ran;
  EXPECT_EQ(ran, 8);

  auto merged = ResultStore::Open(dir / "merged.sqlite", ResultStore::Access::kReadWrite);
  int added = 0;
  for (int i = 0; i < 3; ++i) added += merged->MergeShard(dir / ("shard" + std::to_string(i) + ".sqlite"), "").second;
  EXPECT_EQ(added, 8);
  EXPECT_EQ(merged->MergeShard(dir / "shard1.sqlite", spec.hash).second, 0);  // idempotent
  merged.reset();

  for (const std::string& t : testing::ResultTables())
    EXPECT_EQ(testing::DumpTable(dir / "merged.sqlite", t), testing::DumpTable(dir / "single.sqlite", t)) << t;
  EXPECT_NE(testing::DumpTable(dir / "single.sqlite", "episode").find("failed"), std::string::npos);

  const ExperimentSpec other = LoadSpec(file, {"repeats=2", faulty, "seed=99"}, registry);
  RunOptions o;
  o.db = dir / "other.sqlite";
  o.jobs = 1;
  RunSweep(other, registry, o);
  auto again = ResultStore::Open(dir / "merged.sqlite", ResultStore::Access::kReadWrite);
  EXPECT_THROW(again->MergeShard(dir / "other.sqlite", spec.hash), StoreError);
  EXPECT_THROW(run(dir / "bad.sqlite", 3, 3), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

// Shards (--task-index/--task-count) merged with `tracer merge` equal a
// single-process run row for row; merging twice adds nothing; shards of
// another spec are refused.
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

using tracer::testing::DumpRows;

TEST(ShardMergeTest, MergedShardsEqualASingleRun) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_shards_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const fs::path file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/valid_minimal.json";
  const ExperimentSpec spec = LoadSpec(file, {"repeats=2"}, registry);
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

  using tracer::testing::kDecisionRowsSql;
  using tracer::testing::kEpisodeRowsSql;
  EXPECT_EQ(DumpRows(dir / "merged.sqlite", kEpisodeRowsSql), DumpRows(dir / "single.sqlite", kEpisodeRowsSql));
  EXPECT_EQ(DumpRows(dir / "merged.sqlite", kDecisionRowsSql), DumpRows(dir / "single.sqlite", kDecisionRowsSql));

  const ExperimentSpec other = LoadSpec(file, {"seed=99"}, registry);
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

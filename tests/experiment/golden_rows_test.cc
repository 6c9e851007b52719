// The episode engine gives the same rows as the engine that wrote
// tests/fixtures/golden/golden.sqlite (a small nmpc sweep of the five
// Table I conditions on two rough contexts, 3 s each): every column of the
// episode, decision, solver_stat and metric tables that the golden database
// has, wall-clock columns aside, bit for bit. A change to the episode loop,
// the costs, the controller or the simulator that moves any number fails
// here; if the change is meant, regenerate the golden database with
//   build/bin/tracer run tests/fixtures/golden/golden_sweep.json --db tests/fixtures/golden/golden.sqlite
// and say why in the commit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

TEST(GoldenRowsTest, SmallNmpcSweepGivesTheGoldenRows) {
  const fs::path golden_dir = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/golden";
  const fs::path dir = fs::temp_directory_path() / ("tracer_golden_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec = LoadSpec(golden_dir / "golden_sweep.json", {}, registry);
  RunOptions o;
  o.db = dir / "now.sqlite";
  o.jobs = 2;
  const RunSummary s = RunSweep(spec, registry, o);
  ASSERT_EQ(s.ran, 10);
  const fs::path golden = golden_dir / "golden.sqlite";
  // The tables the golden database was written with (later schema versions
  // add tables beside them; those are compared run-to-run elsewhere).
  for (const std::string table : {"episode", "decision", "solver_stat", "metric"}) {
    const std::vector<std::string> columns = testing::TableColumns(golden, table);
    ASSERT_FALSE(columns.empty()) << table;
    const std::string want = testing::DumpTable(golden, table, columns);
    EXPECT_FALSE(want.empty()) << table << " of the golden database is empty: the comparison would be vacuous";
    EXPECT_EQ(testing::DumpTable(o.db, table, columns), want) << "table " << table << " differs from the golden rows";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

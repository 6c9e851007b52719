#include "core/sim/sim_bench.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/error.h"

#include "core/common/check.h"
#include "tests/sim/sim_test_util.h"

namespace tracer {
namespace {

TEST(SimBenchTest, ReportsConsistentThroughputFigures) {
  const SimBenchResult r = RunStandingBench(test::Go2(), test::PerlinContext(0), 200);
  EXPECT_EQ(r.steps, 200);
  EXPECT_GT(r.us_per_step, 0.0);
  EXPECT_NEAR(r.realtime_factor, 0.002 * 1e6 / r.us_per_step, 1e-9 * r.realtime_factor);
}

TEST(SimBenchTest, RunsOnEveryFamilyAndWithPatches) {
  for (const std::string& name : BenchContextNames()) {
    const TerrainContext c = BenchContext(name, 3);
    EXPECT_NO_THROW(c.Validate()) << name;
    const SimBenchResult r = RunStandingBench(test::Go2(), c, 100);
    EXPECT_GT(r.realtime_factor, 0.0) << name;
    EXPECT_TRUE(std::isfinite(r.us_per_step)) << name;
    // On the features beyond the landing as well.
    EXPECT_GT(RunStandingBench(test::Go2(), c, 100, {}, Eigen::Vector2d(1.5, 0.0)).realtime_factor, 0.0) << name;
  }
  EXPECT_FALSE(BenchContext("stairs").patches.size());
  EXPECT_EQ(BenchContext("patches").patches.size(), 2u);
  EXPECT_THROW(BenchContext("gravel"), InputError);
}

TEST(SimBenchTest, RejectsNonPositiveStepCounts) {
  EXPECT_THROW(RunStandingBench(test::Go2(), test::FlatContext(), 0), InvariantError);
}

}  // namespace
}  // namespace tracer

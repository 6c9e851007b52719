#include "core/sim/sim_bench.h"

#include <gtest/gtest.h>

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

TEST(SimBenchTest, RejectsNonPositiveStepCounts) {
  EXPECT_THROW(RunStandingBench(test::Go2(), test::FlatContext(), 0), InvariantError);
}

}  // namespace
}  // namespace tracer

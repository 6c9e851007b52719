#include "plugins/execution/nmpc/gait.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "core/common/error.h"

namespace tracer::nmpc {
namespace {

constexpr int kFL = 0, kFR = 1, kRL = 2, kRR = 3;

TEST(GaitTest, TrotMovesDiagonalPairsTogetherAndInAntiphase) {
  GaitScheduler gait(GaitKind::kTrot);
  const GaitTiming timing = NominalTiming(GaitKind::kTrot);
  int double_support = 0;
  for (int i = 0; i < 500; ++i) {
    gait.Advance(0.002, timing);
    EXPECT_EQ(gait.InStance(kFL), gait.InStance(kRR));
    EXPECT_EQ(gait.InStance(kFR), gait.InStance(kRL));
    // With duty 0.6 each pair is down 60 % of the time: never both pairs up.
    EXPECT_TRUE(gait.InStance(kFL) || gait.InStance(kFR));
    double_support += gait.InStance(kFL) && gait.InStance(kFR);
  }
  // Four-leg support 2 × (duty − 0.5) = 20 % of the cycle.
  EXPECT_NEAR(double_support / 500.0, 0.2, 0.01);
}

TEST(GaitTest, PaceMovesSidesTogether) {
  GaitScheduler gait(GaitKind::kPace);
  for (int i = 0; i < 300; ++i) {
    gait.Advance(0.002, NominalTiming(GaitKind::kPace));
    EXPECT_EQ(gait.InStance(kFL), gait.InStance(kRL));
    EXPECT_EQ(gait.InStance(kFR), gait.InStance(kRR));
  }
}

TEST(GaitTest, CrawlLiftsOneLegAtATimeInLateralSequence) {
  GaitScheduler gait(GaitKind::kCrawl);
  const GaitTiming timing = NominalTiming(GaitKind::kCrawl);
  std::vector<int> liftoff_order;
  std::array<bool, kNumLegs> before{};
  for (int leg = 0; leg < kNumLegs; ++leg) before[leg] = gait.InStance(leg);
  for (int i = 0; i < 1000; ++i) {
    gait.Advance(0.002, timing);
    int swinging = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      swinging += !gait.InStance(leg);
      if (before[leg] && !gait.InStance(leg)) liftoff_order.push_back(leg);
      before[leg] = gait.InStance(leg);
    }
    EXPECT_LE(swinging, 1);
  }
  ASSERT_GE(liftoff_order.size(), 4u);
  // Lateral sequence: RL → FL → RR → FR (cyclically).
  const std::vector<int> cycle = {kRL, kFL, kRR, kFR};
  const auto start = std::find(cycle.begin(), cycle.end(), liftoff_order[0]) - cycle.begin();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(liftoff_order[i], cycle[(start + i) % 4]);
}

TEST(GaitTest, TimingQueriesAgreeWithThePredictedSchedule) {
  GaitScheduler gait(GaitKind::kTrot);
  gait.Reset(0.37);
  gait.Advance(0.0, {0.6, 0.65});
  const double dt = 0.01;
  const ContactSchedule s = gait.Predict(120, dt);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    // The first stage at which the leg changes state matches the timing query.
    const double expected = gait.InStance(leg) ? gait.TimeToLiftoff(leg) : gait.TimeToTouchdown(leg);
    int k = 0;
    while (k < 120 && s[k][leg] == s[0][leg]) ++k;
    EXPECT_NEAR(k * dt, expected, dt + 1e-9) << "leg " << leg;
  }
  EXPECT_NEAR(gait.stance_duration_s(), 0.39, 1e-12);
  EXPECT_NEAR(gait.swing_duration_s(), 0.21, 1e-12);
}

TEST(GaitTest, ChangingThePeriodKeepsThePhaseContinuous) {
  GaitScheduler gait(GaitKind::kTrot);
  gait.Advance(0.1, {0.5, 0.6});
  const double phase = gait.phase();
  gait.Advance(0.0, {0.8, 0.6});
  EXPECT_DOUBLE_EQ(gait.phase(), phase);
  gait.Advance(0.08, {0.8, 0.6});
  EXPECT_NEAR(gait.phase(), phase + 0.1, 1e-12);
}

TEST(GaitTest, RejectsDutyFactorOutsideTheOpenUnitInterval) {
  GaitScheduler gait(GaitKind::kTrot);
  EXPECT_THROW(gait.Advance(0.002, {0.5, 1.0}), InvariantError);
  EXPECT_THROW(ParseGaitKind("gallop"), InputError);
}

}  // namespace
}  // namespace tracer::nmpc

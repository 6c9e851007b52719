// The response r_t against hand-made trajectories, and the normalised
// prediction error against its definition (docs/interaction.md).
#include <gtest/gtest.h>

#include <cmath>

#include "core/layers/messages.h"
#include "core/trial/metrics.h"

namespace tracer {
namespace {

ResponseSample Step(double v, double yaw_rate, double height, double work_J) {
  ResponseSample s;
  s.v_forward_mps = v;
  s.yaw_rate_radps = yaw_rate;
  s.height_m = height;
  s.abs_work_J = work_J;
  return s;
}

TEST(ResponseMeterTest, MeansOverStepsAndStanceSamples) {
  ResponseMeter m;
  // Step 1: two feet in stance, slipping 0.1 and 0.3 m/s, sunk 1 and 3 cm.
  ResponseSample a = Step(0.2, 0.1, 0.27, 0.4);
  a.stance = {true, false, false, true};
  a.slip_mps = {0.1, 9.0, 9.0, 0.3};      // swing feet's values must not count
  a.sinkage_m = {0.01, 5.0, 5.0, 0.03};
  // Step 2: one foot in stance, no slip, 2 cm.
  ResponseSample b = Step(0.4, -0.1, 0.29, 0.6);
  b.stance = {false, true, false, false};
  b.sinkage_m = {0.0, 0.02, 0.0, 0.0};
  m.AddStep(a);
  m.AddStep(b);
  const Response r = m.Finish(/*elapsed_s=*/0.004);
  EXPECT_DOUBLE_EQ(r.values[0], 0.3);                      // mean forward velocity
  EXPECT_NEAR(r.values[1], 0.0, 1e-15);                    // mean yaw rate
  EXPECT_DOUBLE_EQ(r.values[2], 0.28);                     // mean height
  EXPECT_NEAR(r.values[3], (0.1 + 0.3 + 0.0) / 3, 1e-15);  // slip over 3 stance samples
  EXPECT_DOUBLE_EQ(r.values[4], 1.0 / 0.004);              // 1 J in 4 ms = 250 W
  EXPECT_NEAR(r.values[5], (0.01 + 0.03 + 0.02) / 3, 1e-15);
}

TEST(ResponseMeterTest, NoStanceGivesZeroSlipAndSinkageAndNoStepsGivesZeros) {
  ResponseMeter flight;
  ResponseSample s = Step(1.0, 0.0, 0.5, 0.0);
  s.slip_mps = {1, 1, 1, 1};
  s.sinkage_m = {1, 1, 1, 1};
  flight.AddStep(s);
  const Response r = flight.Finish(0.002);
  EXPECT_EQ(r.values[3], 0.0);
  EXPECT_EQ(r.values[5], 0.0);
  EXPECT_EQ(r.values[0], 1.0);
  for (double v : ResponseMeter().Finish(0.2).values) EXPECT_EQ(v, 0.0);
}

TEST(ResponseErrorTest, IsTheRmsOfTheNormalisedComponentErrors) {
  ResponsePrediction p;
  Response r;
  p.sigma = {0.1, 0.2, 0.01, 0.05, 10.0, 0.002};
  p.r_hat = {0.3, 0.0, 0.28, 0.0, 50.0, 0.0};
  r.values = {0.2, 0.2, 0.28, 0.05, 70.0, 0.004};
  // Normalised errors: 1, −1, 0, −1, −2, −2 → mean square 11/6.
  EXPECT_NEAR(ResponseError(p, r), std::sqrt(11.0 / 6.0), 1e-12);
  r.values = p.r_hat;
  EXPECT_EQ(ResponseError(p, r), 0.0);
}

}  // namespace
}  // namespace tracer

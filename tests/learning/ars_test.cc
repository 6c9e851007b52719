#include "core/learning/ars.h"

#include <gtest/gtest.h>

namespace tracer::learning {
namespace {

TEST(ArsTest, ClimbsAQuadraticToItsMaximum) {
  // R(θ) = −|θ − θ*|²: ARS must approach θ* from 0.
  const Eigen::VectorXd target = (Eigen::VectorXd(5) << 1.0, -2.0, 0.5, 0.0, 3.0).finished();
  auto reward = [&](const Eigen::VectorXd& th) { return -(th - target).squaredNorm(); };
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(5);
  const ArsOptions o{8, 4, 0.1, 0.05};
  SplitMix64 rng(42);
  const double start = reward(theta);
  for (int it = 0; it < 300; ++it) {
    const ArsBatch b = DrawBatch(5, o.directions, rng);
    std::vector<double> rp, rm;
    for (const auto& d : b.deltas) {
      rp.push_back(reward(theta + o.noise * d));
      rm.push_back(reward(theta - o.noise * d));
    }
    theta += ArsStep(b, rp, rm, o);
  }
  EXPECT_LT(-reward(theta), 1e-2 * -start);
}

TEST(ArsTest, EqualReturnsGiveNoStep) {
  SplitMix64 rng(1);
  const ArsBatch b = DrawBatch(3, 4, rng);
  const Eigen::VectorXd step = ArsStep(b, {1, 2, 3, 4}, {1, 2, 3, 4}, ArsOptions{4, 2, 0.1, 0.1});
  EXPECT_EQ(step.norm(), 0.0);
}

TEST(ArsTest, UsesOnlyTheTopDirections) {
  SplitMix64 rng(2);
  const ArsBatch b = DrawBatch(3, 3, rng);
  // Direction 1 is best by max(R+, R-); with b = 1 the step is along δ_1.
  const Eigen::VectorXd step = ArsStep(b, {0.0, 5.0, 0.0}, {0.0, 1.0, 0.1}, ArsOptions{3, 1, 1.0, 0.1});
  EXPECT_NEAR(std::abs(step.normalized().dot(b.deltas[1].normalized())), 1.0, 1e-12);
}

TEST(RunningStatsTest, MergeEqualsOnePass) {
  RunningStats all(2), a(2), b(2);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector2d x(i, i * i);
    all.Add(x);
    (i < 4 ? a : b).Add(x);
  }
  a.Merge(b);
  EXPECT_DOUBLE_EQ(a.count, 10);
  EXPECT_NEAR((a.mean - all.mean).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.m2 - all.m2).norm(), 0.0, 1e-9);
  EXPECT_NEAR(all.mean(0), 4.5, 1e-15);
  EXPECT_NEAR(all.Std()(0), std::sqrt(8.25), 1e-12);  // population std of 0..9
}

}  // namespace
}  // namespace tracer::learning

#include "analysis/common/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace tracer::analysis {
namespace {

// Exact two-sided sign-test p-value from integer binomial coefficients.
double ExactSignTest(int k, int n) {
  std::vector<std::uint64_t> c(n + 1, 1);
  for (int i = 1; i <= n; ++i) c[i] = c[i - 1] * static_cast<std::uint64_t>(n - i + 1) / static_cast<std::uint64_t>(i);
  const int tail = std::min(k, n - k);
  std::uint64_t sum = 0;
  for (int i = 0; i <= tail; ++i) sum += c[i];
  return std::min(1.0, 2.0 * static_cast<double>(sum) / std::ldexp(1.0, n));
}

TEST(SignTestTest, MatchesExactBinomialSumsForNUpTo20) {
  for (int n = 1; n <= 20; ++n)
    for (int k = 0; k <= n; ++k) EXPECT_NEAR(SignTestTwoSided(k, n), ExactSignTest(k, n), 1e-13) << k << "/" << n;
}

TEST(SignTestTest, IsCorrectlyRoundedForSmallN) {
  // Up to n = 20 the integer sums are exact in double: p must equal them, so
  // reports print 0.375, not 0.3749999999999999.
  for (int n = 1; n <= 20; ++n)
    for (int k = 0; k <= n; ++k) EXPECT_EQ(SignTestTwoSided(k, n), ExactSignTest(k, n)) << k << "/" << n;
  EXPECT_EQ(SignTestTwoSided(1, 5), 0.375);
  EXPECT_NEAR(SignTestTwoSided(31, 62), 1.0, 1e-15);
  EXPECT_NEAR(BinomialHalfCdf(31, 63), 0.5, 1e-13);  // the lgamma branch: odd n, symmetric
}

TEST(SignTestTest, ReproducesThePapersValues) {
  EXPECT_NEAR(SignTestTwoSided(9, 9), 0.00390625, 1e-15);
  EXPECT_NEAR(SignTestTwoSided(8, 9), 0.0390625, 1e-15);
  EXPECT_DOUBLE_EQ(SignTestTwoSided(0, 0), 1.0);
  EXPECT_GT(SignTestTwoSided(5, 5), 0.05);  // n <= 5 can never reach p < 0.05
}

TEST(PcaTest, RecoversKnownComponentsOfConstructedData) {
  // Points along u1 with spread 3, along u2 with spread 1, none along u3.
  const Eigen::Vector3d u1 = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Vector3d u2 = Eigen::Vector3d(-1, 1, 0).normalized();
  Eigen::MatrixXd data(4, 3);
  data.row(0) = (3 * u1).transpose();
  data.row(1) = (-3 * u1).transpose();
  data.row(2) = (1 * u2).transpose();
  data.row(3) = (-1 * u2).transpose();
  data.rowwise() += Eigen::RowVector3d(0.5, -0.2, 0.3);  // the mean must not matter
  const PcaResult r = Pca(data);
  EXPECT_NEAR(r.explained_ratio(0), 18.0 / 20.0, 1e-12);
  EXPECT_NEAR(r.explained_ratio(1), 2.0 / 20.0, 1e-12);
  EXPECT_NEAR(r.explained_ratio(2), 0.0, 1e-12);
  EXPECT_NEAR((r.components.col(0) - u1).norm(), 0.0, 1e-12);  // sign rule: first entry positive
  EXPECT_NEAR(std::abs(r.components.col(1).dot(u2)), 1.0, 1e-12);
  EXPECT_GT(r.components(0, 1), 0.0);
  EXPECT_NEAR(r.mean(1), -0.2, 1e-15);
}

TEST(CosineTest, MatchesHandComputedVectors) {
  EXPECT_NEAR(Cosine(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0)), 1 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(Cosine(Eigen::Vector3d(1, 2, 2), Eigen::Vector3d(-2, -4, -4)), -1.0, 1e-15);
  EXPECT_NEAR(Cosine(Eigen::Vector3d(3, 0, 4), Eigen::Vector3d(0, 5, 0)), 0.0, 1e-15);
  EXPECT_NEAR(Cosine(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, -5, 6)), 12.0 / (std::sqrt(14.0) * std::sqrt(77.0)),
              1e-15);
  EXPECT_EQ(Cosine(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)), 0.0);
}

}  // namespace
}  // namespace tracer::analysis

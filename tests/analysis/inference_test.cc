#include "analysis/common/inference.h"
#include "analysis/common/stats.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace tracer::analysis {
namespace {

// Frozen scipy 1.10.1 / numpy 1.24.2 / statsmodels 0.13.5 values, written by
// tests/fixtures/stats/make_scipy_reference.py.
const nlohmann::json& Reference() {
  static const nlohmann::json ref = [] {
    std::ifstream in(TRACER_SOURCE_DIR "/tests/fixtures/stats/scipy_reference.json");
    if (!in) throw std::runtime_error("cannot open scipy_reference.json");
    return nlohmann::json::parse(in);
  }();
  return ref;
}

// |a − b| <= max(rel · |b|, abs).
::testing::AssertionResult Close(double actual, double expected, double rel, double abs) {
  const double err = std::abs(actual - expected);
  if (err <= std::max(rel * std::abs(expected), abs)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "actual " << actual << " expected " << expected << " (error " << err
                                       << ")";
}

std::vector<double> Doubles(const nlohmann::json& j) { return j.get<std::vector<double>>(); }

double Mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

// ---------------------------------------------------------------- Wilcoxon

TEST(InferenceTest, WilcoxonMatchesScipyInExactMode) {
  int checked = 0;
  for (const auto& c : Reference()["wilcoxon"]) {
    if (c["mode"] != "exact") continue;
    SCOPED_TRACE(c["name"].get<std::string>());
    EXPECT_TRUE(Close(WilcoxonSignedRankP(Doubles(c["d"])), c["p"].get<double>(), 1e-12, 1e-14));
    ++checked;
  }
  EXPECT_GE(checked, 60);
}

TEST(InferenceTest, WilcoxonMatchesScipyInNormalApproximation) {
  int checked = 0;
  for (const auto& c : Reference()["wilcoxon"]) {
    if (c["mode"] != "approx") continue;
    SCOPED_TRACE(c["name"].get<std::string>());
    EXPECT_TRUE(Close(WilcoxonSignedRankP(Doubles(c["d"])), c["p"].get<double>(), 1e-12, 0.0));
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(InferenceTest, WilcoxonAllPositiveNineIsTwoOver512) {
  // Only the all-positive sign pattern reaches r_plus = 45: p = 2 · 2^-9.
  EXPECT_EQ(WilcoxonSignedRankP({1, 2, 3, 4, 5, 6, 7, 8, 9}), 0.00390625);
  EXPECT_EQ(WilcoxonSignedRankP({-0.1, -0.2, -0.3, -0.4, -0.5, -0.6, -0.7, -0.8, -0.9}), 0.00390625);
}

TEST(InferenceTest, WilcoxonTiesStayExactWithTruncatedRankSum) {
  // Ranks of |d| = 1.5, 1.5, 3, 4, r_plus = 8.5 → 8. Subsets of {1,2,3,4}
  // with sum >= 8: {1,3,4}, {2,3,4}, {1,2,3,4} → p = 2 · 3/16. (Rounding up
  // to 9 would give 0.25; the normal approximation 0.41.)
  EXPECT_EQ(WilcoxonSignedRankP({1.0, -1.0, 2.0, 3.0}), 0.375);
}

TEST(InferenceTest, WilcoxonCentreOfTheDistributionIsOne) {
  // n = 3, r_plus = 3 = floor(3·4/4).
  EXPECT_EQ(WilcoxonSignedRankP({1.0, 2.0, -3.0}), 1.0);
  // n = 1: r_plus = 0 is the centre; r_plus = 1 gives 2 · 1/2.
  EXPECT_EQ(WilcoxonSignedRankP({-5.0}), 1.0);
  EXPECT_EQ(WilcoxonSignedRankP({5.0}), 1.0);
}

TEST(InferenceTest, WilcoxonZerosAreDroppedAndForceTheNormalApproximation) {
  // {0, 1}: one nonzero, T = 0, mean 1/2, σ = √(6/24) = 1/2 → z = −1,
  // p = 2Φ(−1) = erfc(1/√2), although n = 2 would otherwise be exact (1.0).
  EXPECT_NEAR(WilcoxonSignedRankP({0.0, 1.0}), std::erfc(1.0 / std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(WilcoxonSignedRankP({-0.0, 1.0}), std::erfc(1.0 / std::sqrt(2.0)), 1e-15);
}

TEST(InferenceTest, WilcoxonApproximationUsesTieCorrectedVariance) {
  // 60 × (+1), 0 negatives: one tie group t = 60, T = 0, mean = 60·61/4,
  // σ² = (60·61·121 − ½·60·(60² − 1)) / 24.
  const std::vector<double> d(60, 1.0);
  const double sigma = std::sqrt((60.0 * 61 * 121 - 0.5 * 60 * (3600 - 1)) / 24);
  const double z = -(60.0 * 61 / 4) / sigma;
  EXPECT_TRUE(Close(WilcoxonSignedRankP(d), std::erfc(-z / std::sqrt(2.0)), 1e-12, 0.0));
}

TEST(InferenceTest, WilcoxonWithNoNonzeroDifferenceReturnsOne) {
  EXPECT_EQ(WilcoxonSignedRankP({}), 1.0);
  EXPECT_EQ(WilcoxonSignedRankP({0.0, 0.0, -0.0}), 1.0);
}

TEST(InferenceTest, WilcoxonPropagatesNaN) {
  EXPECT_TRUE(std::isnan(WilcoxonSignedRankP({1.0, std::numeric_limits<double>::quiet_NaN(), 2.0})));
}

// ---------------------------------------------------------------- Percentile

TEST(InferenceTest, PercentileMatchesNumpyDefault) {
  const auto& r = Reference()["percentile"];
  const std::vector<double> x = Doubles(r["x"]), q = Doubles(r["q"]), want = Doubles(r["value"]);
  for (std::size_t i = 0; i < q.size(); ++i)
    EXPECT_TRUE(Close(PercentileType7(x, q[i]), want[i], 1e-15, 1e-15)) << "q = " << q[i];
  const auto& ci = Reference()["percentile_ci"];
  EXPECT_TRUE(Close(PercentileType7(Doubles(ci["x"]), 2.5), ci["value"][0].get<double>(), 1e-15, 1e-15));
  EXPECT_TRUE(Close(PercentileType7(Doubles(ci["x"]), 97.5), ci["value"][1].get<double>(), 1e-15, 1e-15));
}

TEST(InferenceTest, PercentileInterpolatesLinearlyBetweenOrderStatistics) {
  // Sorted {1, 2, 4, 8}: h = 3q/100. q = 50 → h = 1.5 → 3; q = 0/100 → ends.
  const std::vector<double> x = {8, 1, 4, 2};
  EXPECT_EQ(PercentileType7(x, 50.0), 3.0);
  EXPECT_EQ(PercentileType7(x, 0.0), 1.0);
  EXPECT_EQ(PercentileType7(x, 100.0), 8.0);
  EXPECT_EQ(PercentileType7(x, 100.0 / 3.0), 2.0);
  EXPECT_TRUE(std::isnan(PercentileType7({}, 50.0)));
}

// ---------------------------------------------------------------- Bootstrap

TEST(InferenceTest, SplitMix64MatchesReferenceOutputs) {
  SplitMix64 rng(0);
  EXPECT_EQ(rng.Next(), 0xE220A8397B1DCDAFULL);  // splitmix64.c, seed 0
  SplitMix64 again(0);
  for (const auto& s : Reference()["splitmix64_seed0"]) EXPECT_EQ(again.Next(), std::stoull(s.get<std::string>()));
}

TEST(InferenceTest, BootstrapMatchesIndependentReimplementation) {
  // Same generator, index mapping and percentile rule re-implemented in
  // Python (make_scipy_reference.py): pins the documented algorithm.
  const auto& r = Reference()["bootstrap"];
  const auto ci = BootstrapMeanCi95(Doubles(r["x"]), r["seed"].get<std::uint64_t>(), r["resamples"].get<int>());
  EXPECT_TRUE(Close(ci[0], r["ci"][0].get<double>(), 1e-15, 1e-15));
  EXPECT_TRUE(Close(ci[1], r["ci"][1].get<double>(), 1e-15, 1e-15));
}

TEST(InferenceTest, BootstrapOfConstantValuesIsDegenerate) {
  const auto ci = BootstrapMeanCi95({0.1, 0.1, 0.1, 0.1, 0.1});
  EXPECT_EQ(ci[0], 0.1);
  EXPECT_EQ(ci[1], 0.1);
  const auto one = BootstrapMeanCi95({-2.5});
  EXPECT_EQ(one[0], -2.5);
  EXPECT_EQ(one[1], -2.5);
}

TEST(InferenceTest, BootstrapIntervalContainsTheSampleMean) {
  const std::vector<double> v = {0.3, -0.1, 0.8, 0.25, 0.4, 1.2, -0.6, 0.05, 0.9, 0.33};
  const auto ci = BootstrapMeanCi95(v);
  EXPECT_LT(ci[0], Mean(v));
  EXPECT_GT(ci[1], Mean(v));
}

TEST(InferenceTest, BootstrapBoundsLieWithinTheDataRange) {
  const std::vector<double> v = {5.0, 7.0, 6.5, 9.0, 5.5, 12.0};
  const auto ci = BootstrapMeanCi95(v, 7, 2000);
  EXPECT_GE(ci[0], 5.0);
  EXPECT_LE(ci[1], 12.0);
  EXPECT_LE(ci[0], ci[1]);
}

TEST(InferenceTest, BootstrapIsDeterministicForAFixedSeed) {
  const std::vector<double> v = {0.3, -0.1, 0.8, 0.25, 0.4, 1.2, -0.6};
  EXPECT_EQ(BootstrapMeanCi95(v, 42), BootstrapMeanCi95(v, 42));
  EXPECT_EQ(BootstrapMeanCi95(v), BootstrapMeanCi95(v, kBootstrapSeed, 10000));
  EXPECT_NE(BootstrapMeanCi95(v, 42), BootstrapMeanCi95(v, 43));
}

TEST(InferenceTest, BootstrapOfNothingIsNaN) {
  const auto ci = BootstrapMeanCi95({});
  EXPECT_TRUE(std::isnan(ci[0]) && std::isnan(ci[1]));
}

TEST(InferenceTest, GenericBootstrapOfTheMeanIsTheMeanBootstrap) {
  // The same draws summed left to right: exactly the Python reimplementation.
  const auto& r = Reference()["bootstrap"];
  const std::vector<double> x = Doubles(r["x"]);
  const auto ci = BootstrapCi95(
      x.size(),
      [&](const std::vector<std::size_t>& picked) {
        double sum = 0.0;
        for (std::size_t i : picked) sum += x[i];
        return sum / static_cast<double>(x.size());
      },
      r["seed"].get<std::uint64_t>(), r["resamples"].get<int>());
  EXPECT_TRUE(Close(ci[0], r["ci"][0].get<double>(), 1e-15, 1e-15));
  EXPECT_TRUE(Close(ci[1], r["ci"][1].get<double>(), 1e-15, 1e-15));
}

TEST(InferenceTest, GenericBootstrapLeavesOutUndefinedResamples) {
  // The statistic is undefined whenever cluster 0 is drawn; the interval is
  // then over the other resamples, whose values all lie in [1, 3].
  const auto ci = BootstrapCi95(3, [](const std::vector<std::size_t>& picked) {
    double sum = 0.0;
    for (std::size_t i : picked) {
      if (i == 0) return std::nan("");
      sum += static_cast<double>(i + 1);
    }
    return sum / static_cast<double>(picked.size()) - 1.0;
  });
  EXPECT_GE(ci[0], 1.0);
  EXPECT_LE(ci[1], 2.0);
  const auto none = BootstrapCi95(3, [](const std::vector<std::size_t>&) { return std::nan(""); });
  EXPECT_TRUE(std::isnan(none[0]) && std::isnan(none[1]));
  const auto empty = BootstrapCi95(0, [](const std::vector<std::size_t>&) { return 1.0; });
  EXPECT_TRUE(std::isnan(empty[0]) && std::isnan(empty[1]));
}

TEST(InferenceTest, Pc1ShareIntervalHasClosedFormsForLinesAndSquares) {
  // Points on one line: PC1 explains everything in every resample.
  std::vector<Eigen::MatrixXd> line;
  for (int c = 0; c < 6; ++c) {
    Eigen::MatrixXd m(2, 3);
    m.row(0) << 0.1 * c, 0.2 * c, -0.3 * c;
    m.row(1) << 0.1 * c + 0.05, 0.2 * c + 0.1, -0.3 * c - 0.15;
    line.push_back(m);
  }
  const auto l = BootstrapPc1ShareCi95(line);
  EXPECT_NEAR(l[0], 1.0, 1e-12);
  EXPECT_NEAR(l[1], 1.0, 1e-12);
  // Each cluster the four corners of a square about the origin: any
  // resample has two equal principal variances in the plane, PC1 = 1/2.
  std::vector<Eigen::MatrixXd> squares;
  for (int c = 1; c <= 5; ++c) {
    Eigen::MatrixXd m(4, 2);
    m << c, c, c, -c, -c, c, -c, -c;
    squares.push_back(m);
  }
  const auto q = BootstrapPc1ShareCi95(squares);
  EXPECT_NEAR(q[0], 0.5, 1e-12);
  EXPECT_NEAR(q[1], 0.5, 1e-12);
  const auto one = BootstrapPc1ShareCi95({squares[0]});
  EXPECT_TRUE(std::isnan(one[0]) && std::isnan(one[1]));
}

// ---------------------------------------------------------------- Holm

TEST(InferenceTest, HolmMatchesHandComputation) {
  // Sorted: 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06, 0.04·1 = 0.04 →
  // running max 0.06. Back in input order:
  const auto a = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[0], 0.03);
  EXPECT_DOUBLE_EQ(a[1], 0.06);
  EXPECT_DOUBLE_EQ(a[2], 0.06);
  EXPECT_DOUBLE_EQ(a[3], 0.02);
}

TEST(InferenceTest, HolmCapsAtOne) {
  // 0.4·3 = 1.2 → 1, 0.5·2 = 1, 0.6 → running max 1.
  EXPECT_EQ(HolmAdjust({0.6, 0.4, 0.5}), (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(HolmAdjust({0.7}), (std::vector<double>{0.7}));
  EXPECT_TRUE(HolmAdjust({}).empty());
}

TEST(InferenceTest, HolmMatchesStatsmodels) {
  const auto& r = Reference()["holm"];
  const auto a = HolmAdjust(Doubles(r["p"]));
  const auto want = Doubles(r["adjusted"]);
  ASSERT_EQ(a.size(), want.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(Close(a[i], want[i], 1e-15, 0.0)) << i;
}

TEST(InferenceTest, ApplyHolmAdjustsTheRowsWilcoxonP) {
  PairedComparison a, b, c;
  a.wilcoxon_p = 0.01;
  b.wilcoxon_p = 0.04;
  c.wilcoxon_p = 0.03;
  ApplyHolm({&a, &b, &c});
  EXPECT_DOUBLE_EQ(a.holm_p, 0.03);  // 0.01 · 3
  EXPECT_DOUBLE_EQ(c.holm_p, 0.06);  // 0.03 · 2
  EXPECT_DOUBLE_EQ(b.holm_p, 0.06);  // max(0.04 · 1, 0.06)
}

// ---------------------------------------------------------------- Clopper–Pearson

TEST(InferenceTest, ClopperPearsonMatchesScipyBetaPpf) {
  for (const auto& c : Reference()["clopper_pearson"]) {
    const int k = c["k"], n = c["n"];
    SCOPED_TRACE(std::to_string(k) + "/" + std::to_string(n));
    const auto ci = ClopperPearson95(k, n);
    EXPECT_TRUE(Close(ci[0], c["lo"].get<double>(), 1e-12, 1e-300));
    EXPECT_TRUE(Close(ci[1], c["hi"].get<double>(), 1e-12, 1e-300));
  }
}

TEST(InferenceTest, ClopperPearsonHasClosedFormsAtTheEnds) {
  // k = 0: P(X <= 0 | p) = (1 − p)^n = 0.025; k = n: p^n = 0.025.
  for (int n : {1, 9, 16, 1000}) {
    EXPECT_TRUE(Close(ClopperPearson95(0, n)[1], 1.0 - std::pow(0.025, 1.0 / n), 1e-13, 0.0)) << n;
    EXPECT_TRUE(Close(ClopperPearson95(n, n)[0], std::pow(0.025, 1.0 / n), 1e-13, 0.0)) << n;
    EXPECT_EQ(ClopperPearson95(0, n)[0], 0.0);
    EXPECT_EQ(ClopperPearson95(n, n)[1], 1.0);
  }
}

// ---------------------------------------------------------------- McNemar

TEST(InferenceTest, McNemarMatchesScipyBinomtest) {
  for (const auto& c : Reference()["mcnemar"]) {
    const int b = c["b"], d = c["c"];
    // Up to 62 discordant pairs the sign test sums integers (exact); beyond,
    // stats.cc uses lgamma terms (relative error ~1e-13).
    const double rel = b + d <= 62 ? 1e-15 : 1e-11;
    EXPECT_TRUE(Close(McNemarExactP(b, d), c["p"].get<double>(), rel, 0.0)) << b << ", " << d;
  }
}

TEST(InferenceTest, McNemarWithoutDiscordantPairsIsOne) {
  EXPECT_EQ(McNemarExactP(0, 0), 1.0);
  EXPECT_EQ(McNemarExactP(9, 0), 2.0 / 512);  // 2 · 2^-9
}

// ---------------------------------------------------------------- Effect size

TEST(InferenceTest, EffectSizeIsMeanOverSampleSd) {
  EXPECT_DOUBLE_EQ(EffectSize({1.0, 2.0, 3.0}), 2.0);             // mean 2, sd 1
  EXPECT_DOUBLE_EQ(EffectSize({1.0, 3.0}), 2.0 / std::sqrt(2.0));  // sd √2
  EXPECT_DOUBLE_EQ(EffectSize({-1.0, -2.0, -3.0}), -2.0);
}

TEST(InferenceTest, EffectSizeOfZeroSpread) {
  EXPECT_EQ(EffectSize({0.0, 0.0, 0.0}), 0.0);
  EXPECT_EQ(EffectSize({0.1, 0.1, 0.1}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(EffectSize({-0.1, -0.1}), -std::numeric_limits<double>::infinity());
}

TEST(InferenceTest, EffectSizeNeedsTwoValues) {
  EXPECT_TRUE(std::isnan(EffectSize({})));
  EXPECT_TRUE(std::isnan(EffectSize({1.0})));
}

// ---------------------------------------------------------------- ComparePaired

TEST(InferenceTest, ComparePairedSeparatesSignTestTiesFromWilcoxonZeros) {
  // Nine clear wins, one exact zero and one 0.01 within the 0.05 tolerance.
  const std::vector<double> d = {1, 2, 3, 4, 5, 6, 7, 8, 9, 0.0, 0.01};
  const PairedComparison r = ComparePaired(d, 0.05);
  EXPECT_EQ(r.n, 11);
  EXPECT_EQ(r.better, 9);
  EXPECT_EQ(r.worse, 0);
  EXPECT_EQ(r.ties, 2);
  EXPECT_EQ(r.sign_p, 2.0 / 512);  // 9 of 9 non-tied
  // Wilcoxon: the zero is dropped (→ approximation), 0.01 is ranked 1 of
  // 10: T = 0, mean 27.5, σ² = 10·11·21/24 → p = erfc(|z|/√2).
  const double z = 27.5 / std::sqrt(10.0 * 11 * 21 / 24);
  EXPECT_TRUE(Close(r.wilcoxon_p, std::erfc(z / std::sqrt(2.0)), 1e-12, 0.0));
  EXPECT_EQ(r.holm_p, r.wilcoxon_p);  // a family of one until ApplyHolm
  EXPECT_DOUBLE_EQ(r.mean_difference, 45.01 / 11);
}

TEST(InferenceTest, ComparePairedFillsIntervalAndEffectSize) {
  const std::vector<double> d = {0.3, -0.1, 0.8, 0.25, 0.4, 1.2, -0.6, 0.05, 0.9, 0.33};
  const PairedComparison r = ComparePaired(d, 0.0);
  EXPECT_LT(r.ci95[0], Mean(d));
  EXPECT_GT(r.ci95[1], Mean(d));
  double ss = 0.0;
  for (double x : d) ss += (x - Mean(d)) * (x - Mean(d));
  EXPECT_NEAR(r.effect_size, Mean(d) / std::sqrt(ss / 9), 1e-12);
  EXPECT_EQ(r.better, 8);
  EXPECT_EQ(r.worse, 2);
  EXPECT_EQ(r.ties, 0);
}

}  // namespace
}  // namespace tracer::analysis

#pragma once
// Paired-comparison statistics (IV-C, IV-E): the Wilcoxon signed-rank test as
// scipy 1.10.1 computes it, the cluster bootstrap of a mean, Holm's
// step-down adjustment, the Clopper–Pearson interval, the exact McNemar test
// and a standardised effect size, plus ComparePaired, which bundles them for
// one row of a comparison table. Checked against frozen scipy / numpy /
// statsmodels values in tests/fixtures/stats/scipy_reference.json (made by
// make_scipy_reference.py next to it) and against closed forms in
// tests/analysis/inference_test.cc.
//
// Sign convention: a difference is d = first − second, oriented by the
// caller so that d > 0 means "first is better".

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace tracer::analysis {

/// Two-sided p of the Wilcoxon signed-rank test of "d is symmetric about 0",
/// identical to scipy.stats.wilcoxon(d).pvalue with all defaults in scipy
/// 1.10.1 (zero_method="wilcox", correction=False, method="auto"):
///  - Exact zeros (including −0.0) are dropped. If any zero is present scipy
///    switches to the normal approximation, whatever n is; so does this.
///  - No zeros and n <= 50: exact null distribution of r_plus (sum of ranks
///    of the positive d). Ties (equal |d|) get average ranks and are NOT a
///    reason to leave exact mode; scipy then truncates r_plus towards zero
///    (int(8.5) = 8) and reads the untied exact distribution. p = 1 when the
///    truncated r_plus is the centre floor(n(n+1)/4), else
///    p = min(1, 2 × min(P(R <= r_plus), P(R >= r_plus))) (both tails include
///    r_plus). Counted in integers, so p is exactly scipy's (a multiple of 2^-n).
///  - Otherwise (n > 50, or zeros): z = (T − n(n+1)/4) / σ with
///    T = min(r_plus, r_minus), n the nonzero count and
///    σ² = [n(n+1)(2n+1) − ½ Σ t(t²−1)] / 24 over groups of t tied |d|;
///    no continuity correction; p = 2 Φ(−|z|). scipy only warns when n < 10.
/// Edge cases: no nonzero difference left (empty input, or all zeros)
/// returns 1 — "no evidence of a difference" — where scipy returns NaN for an
/// empty input and raises ValueError when all d are zero. A NaN anywhere in
/// `differences` returns NaN, as scipy's default nan_policy="propagate".
double WilcoxonSignedRankP(const std::vector<double>& differences);

/// SplitMix64 (Steele, Lea & Flood 2014; the reference splitmix64.c): the
/// portable generator behind BootstrapMeanCi95, so intervals are identical
/// on every platform and standard library. Seed 0 gives 0xE220A8397B1DCDAF
/// first.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  /// Next 64-bit output.
  std::uint64_t Next();

  /// Uniform index in [0, n), n >= 1, without modulo bias: draws below
  /// 2^64 mod n are rejected and the accepted draw x maps to x mod n (the
  /// surviving range [2^64 mod n, 2^64) holds an exact multiple of n values).
  std::uint64_t UniformBelow(std::uint64_t n);

 private:
  std::uint64_t state_;
};

/// Default seed of BootstrapMeanCi95: the ASCII bytes "tracer\0\0".
inline constexpr std::uint64_t kBootstrapSeed = 0x7472616365720000ULL;

/// q-th percentile (q in [0, 100]) of `values` by numpy's default
/// np.percentile rule (method="linear", Hyndman & Fan type 7): sort, then
/// h = (n − 1) q / 100, and interpolate between x[floor h] and x[floor h + 1]
/// with weight g = h − floor h, as numpy evaluates it: a + (b − a) g for
/// g < 0.5, b − (b − a)(1 − g) otherwise. h >= n − 1 gives the maximum.
/// Empty `values` returns NaN.
double PercentileType7(std::vector<double> values, double q_percent);

/// Percentile-bootstrap 95 % interval [2.5th, 97.5th percentile] of the mean
/// of `per_context_values` (one value per context, repeats already averaged
/// inside a context, so this resamples clusters). Each of `resamples`
/// resamples draws n indices with SplitMix64(seed).UniformBelow(n), one
/// generator for the whole run, and sums the picked values left to right
/// before dividing by n; percentiles by PercentileType7. Deterministic for a
/// given (values, seed, resamples). One value, or all equal, returns [v, v]
/// exactly; an empty input returns [NaN, NaN]. `resamples` >= 1.
std::array<double, 2> BootstrapMeanCi95(const std::vector<double>& per_context_values,
                                        std::uint64_t seed = kBootstrapSeed,
                                        int resamples = 10000);

/// Percentile-bootstrap 95 % interval of any statistic of `n_clusters`
/// clusters (contexts): each resample draws n_clusters indices with
/// replacement exactly as BootstrapMeanCi95 does (one SplitMix64(seed) for
/// the run, UniformBelow(n) per draw) and evaluates `statistic` on them; the
/// interval is the 2.5th and 97.5th PercentileType7 of the finite values
/// (a resample on which the statistic is undefined, e.g. a PCA of identical
/// points, is left out). For the mean of per-cluster values this is
/// BootstrapMeanCi95 up to the rounding of the sum. n_clusters = 0, or no
/// finite value, returns [NaN, NaN].
std::array<double, 2> BootstrapCi95(std::size_t n_clusters,
                                    const std::function<double(const std::vector<std::size_t>&)>& statistic,
                                    std::uint64_t seed = kBootstrapSeed, int resamples = 10000);

/// Holm step-down adjusted p-values, returned in the input order: with the
/// p sorted ascending (ties keep input order), p_(k) × (m − k + 1) for
/// k = 1..m, made non-decreasing by a running maximum, capped at 1. Same as
/// statsmodels multipletests(p, method="holm")[1]. Each p must lie in [0, 1].
std::vector<double> HolmAdjust(const std::vector<double>& p);

/// Exact (Clopper–Pearson) two-sided 95 % interval of a binomial proportion
/// with `successes` of `trials` (0 <= successes <= trials, trials >= 1):
/// [beta.ppf(0.025, k, n−k+1), beta.ppf(0.975, k+1, n−k)] as in scipy, i.e.
/// the p solving P(X >= k | p) = 0.025 and P(X <= k | p) = 0.025; the lower
/// bound is 0 at k = 0 and the upper bound 1 at k = n. Found by bisection on
/// the binomial tails to full double precision (relative error ~1e-14).
std::array<double, 2> ClopperPearson95(int successes, int trials);

/// Exact McNemar test: the exact two-sided sign test (SignTestTwoSided) on
/// the discordant pairs, `only_first` won by the first method only and
/// `only_second` by the second only; concordant pairs carry no information.
/// Equals scipy.stats.binomtest(b, b + c, 0.5).pvalue; b = c = 0 gives 1.
double McNemarExactP(int only_first, int only_second);

/// Standardised mean difference mean(d) / sd(d), sd with the n − 1
/// denominator (Cohen's d_z of paired data). All d equal (sd exactly 0):
/// 0 if they are 0, else ±infinity with the sign of the mean (the effect is
/// unbounded in sd units, and sorts as the strongest). n < 2 returns NaN
/// (no sample sd).
double EffectSize(const std::vector<double>& differences);

/// One row of a paired comparison of two methods over n contexts.
struct PairedComparison {
  int n = 0;                      ///< number of differences (contexts)
  double mean_difference = 0.0;   ///< mean of d, units of d (NaN when n = 0)
  std::array<double, 2> ci95{};   ///< BootstrapMeanCi95(d) with the default seed
  double sign_p = 1.0;            ///< exact two-sided sign test, ties dropped
  double wilcoxon_p = 1.0;        ///< WilcoxonSignedRankP(d)
  double holm_p = 1.0;            ///< Holm-adjusted wilcoxon_p, set by ApplyHolm
  double effect_size = 0.0;       ///< EffectSize(d)
  int better = 0;                 ///< d > tie_tolerance
  int worse = 0;                  ///< d < −tie_tolerance
  int ties = 0;                   ///< |d| <= tie_tolerance
};

/// Fills every field but holm_p (left equal to wilcoxon_p until ApplyHolm).
/// Ties are treated differently by the two tests, on purpose: the sign test
/// counts |d| <= tie_tolerance (>= 0, units of d) as ties and drops them,
/// n_sign = better + worse; the Wilcoxon test drops exact zeros only, as
/// scipy does, and ranks every nonzero d, however small. A NaN difference
/// fails a TRACER_CHECK (it would silently count as a sign-test tie).
PairedComparison ComparePaired(const std::vector<double>& differences, double tie_tolerance);

/// Sets each row's holm_p to the Holm adjustment of the family formed by the
/// rows' wilcoxon_p (all rows are one family). Rows must not be null.
void ApplyHolm(const std::vector<PairedComparison*>& rows);

}  // namespace tracer::analysis

#include "analysis/common/inference.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>

#include "analysis/common/stats.h"
#include "core/common/check.h"

namespace tracer::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSqrtHalf = 0.70710678118654752440;  // 1/√2, cephes' NPY_SQRT1_2

// Φ(x) evaluated the way scipy's special.ndtr (cephes ndtr.c) does: erf near
// 0, where 0.5 + 0.5 erf is accurate, erfc in the tails, where it keeps the
// relative precision of tiny p-values (2 Φ(−8) ~ 1e-15).
double NormalCdf(double a) {
  const double x = a * kSqrtHalf;
  const double z = std::abs(x);
  if (z < kSqrtHalf) return 0.5 + 0.5 * std::erf(x);
  const double y = 0.5 * std::erfc(z);
  return x > 0 ? 1.0 - y : y;
}

// Exact two-sided p of the untied signed-rank statistic, scipy's way.
// count[s] = number of subsets of {1..n} with sum s; n <= 50 keeps every
// count and tail sum below 2^50, so integers are exact, and so is the one
// scaling by 2^-n. scipy's pmf (repeated halving) and its np.sum of it are
// exact too (multiples of 2^-n below 2), hence bit-equal results.
double ExactSignedRankP(int n, long r_plus) {
  const long total = static_cast<long>(n) * (n + 1) / 2;
  // scipy: r_plus == (len(pmf) - 1) // 2 → 1.0, without summing.
  if (r_plus == total / 2) return 1.0;
  std::vector<std::uint64_t> count(static_cast<std::size_t>(total) + 1, 0);
  count[0] = 1;
  for (long r = 1; r <= n; ++r)
    for (long s = r * (r + 1) / 2; s >= r; --s) count[s] += count[s - r];
  std::uint64_t less = 0, greater = 0;
  for (long s = 0; s <= r_plus; ++s) less += count[s];
  for (long s = r_plus; s <= total; ++s) greater += count[s];
  return std::min(1.0, std::ldexp(2.0 * static_cast<double>(std::min(less, greater)), -n));
}

// Percentile of already sorted values; see PercentileType7.
double PercentileOfSorted(const std::vector<double>& x, double q_percent) {
  TRACER_CHECK_MSG(q_percent >= 0.0 && q_percent <= 100.0, "percentile " << q_percent << " outside [0, 100]");
  if (x.empty()) return kNaN;
  const std::size_t n = x.size();
  // Same operations as numpy 1.24: quantile = q / 100, then (n − 1) · quantile.
  const double h = static_cast<double>(n - 1) * (q_percent / 100.0);
  if (h >= static_cast<double>(n - 1)) return x.back();
  const double lo = std::floor(h);
  const double g = h - lo;
  const double a = x[static_cast<std::size_t>(lo)];
  const double b = x[static_cast<std::size_t>(lo) + 1];
  const double diff = b - a;
  // numpy's _lerp: interpolating from the nearer end keeps the result
  // monotone in q and exact at the endpoints.
  return g >= 0.5 ? b - diff * (1.0 - g) : a + diff * g;
}

// P(X >= k) (upper) or P(X <= k) for X ~ Binomial(n, p), 0 < p < 1. Terms
// are built from the mode outwards by the ratio C(n,i+1)/C(n,i) · p/q and
// normalised by their total: no lgamma (whose absolute error at n ~ 1000 is
// ~1e-12) and no underflow of p^k q^(n−k); relative error ~ (steps) · ulp.
double BinomialTail(int k, int n, double p, bool upper) {
  const double q = 1.0 - p;
  const double odds = p / q;
  const int mode = std::clamp(static_cast<int>(std::floor((n + 1) * p)), 0, n);
  const auto in_tail = [&](int i) { return upper ? i >= k : i <= k; };
  // Terms decrease monotonically away from the mode; stop once they no
  // longer change the sums.
  constexpr double kNegligible = 1e-30;
  double total = 1.0, tail = in_tail(mode) ? 1.0 : 0.0;
  double w = 1.0;
  for (int i = mode; i < n; ++i) {
    w *= static_cast<double>(n - i) / (i + 1) * odds;
    total += w;
    if (in_tail(i + 1)) tail += w;
    if (w < kNegligible * total) break;
  }
  w = 1.0;
  for (int i = mode; i > 0; --i) {
    w *= static_cast<double>(i) / (n - i + 1) / odds;
    total += w;
    if (in_tail(i - 1)) tail += w;
    if (w < kNegligible * total) break;
  }
  return tail / total;
}

// Root in (0, 1) of tail(p) = target, for tail increasing (or decreasing)
// in p, by bisection down to adjacent doubles: ~60 + log2(1/root) steps.
template <typename Tail>
double BisectTail(Tail tail, double target, bool increasing) {
  double lo = 0.0, hi = 1.0;
  for (int iter = 0; iter < 2200; ++iter) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const bool below = tail(mid) < target;
    if (below == increasing) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double WilcoxonSignedRankP(const std::vector<double>& differences) {
  std::vector<double> d;
  d.reserve(differences.size());
  bool had_zero = false;
  for (double v : differences) {
    if (std::isnan(v)) return kNaN;
    if (v == 0.0) had_zero = true;  // −0.0 too, as numpy's d == 0
    else d.push_back(v);
  }
  if (d.empty()) return 1.0;
  const int n = static_cast<int>(d.size());

  // Average ranks of |d| (scipy's rankdata "average"): a block of equal
  // magnitudes at sorted positions [i, j) gets (i + 1 + j) / 2, a half-integer,
  // so every rank sum below is exact in double.
  std::vector<int> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(d[a]) < std::abs(d[b]); });
  double r_plus = 0.0, r_minus = 0.0, tie_term = 0.0;
  for (int i = 0; i < n;) {
    int j = i + 1;
    while (j < n && std::abs(d[order[j]]) == std::abs(d[order[i]])) ++j;
    const double rank = 0.5 * (i + 1 + j);
    for (int t = i; t < j; ++t) (d[order[t]] > 0 ? r_plus : r_minus) += rank;
    const double tied = j - i;
    if (j - i > 1) tie_term += tied * (tied * tied - 1.0);
    i = j;
  }

  // scipy 1.10.1 "auto": exact iff len(d) <= 50 counting zeros, but any zero
  // forces the approximation; so exact iff no zeros and n <= 50. Ties do not
  // leave exact mode: r_plus is truncated like scipy's int(r_plus).
  if (!had_zero && n <= 50) return ExactSignedRankP(n, static_cast<long>(r_plus));

  const double nn = n;
  const double mean = nn * (nn + 1.0) * 0.25;
  double se = nn * (nn + 1.0) * (2.0 * nn + 1.0);
  se -= 0.5 * tie_term;
  se = std::sqrt(se / 24.0);
  const double z = (std::min(r_plus, r_minus) - mean) / se;
  return 2.0 * NormalCdf(-std::abs(z));
}

std::uint64_t SplitMix64::Next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t SplitMix64::UniformBelow(std::uint64_t n) {
  TRACER_CHECK(n >= 1);
  // 2^64 mod n, computed in 64 bits as (2^64 − n) mod n.
  const std::uint64_t threshold = (0 - n) % n;
  std::uint64_t x = Next();
  while (x < threshold) x = Next();
  return x % n;
}

double PercentileType7(std::vector<double> values, double q_percent) {
  std::sort(values.begin(), values.end());
  return PercentileOfSorted(values, q_percent);
}

std::array<double, 2> BootstrapMeanCi95(const std::vector<double>& per_context_values, std::uint64_t seed,
                                        int resamples) {
  TRACER_CHECK(resamples >= 1);
  const std::vector<double>& v = per_context_values;
  if (v.empty()) return {kNaN, kNaN};
  // Every resample mean of equal values is that value up to rounding of the
  // sum; return it exactly instead of a rounding-wide interval around it.
  if (std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) return {v.front(), v.front()};
  const std::size_t n = v.size();
  SplitMix64 rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += v[rng.UniformBelow(n)];
    m = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  return {PercentileOfSorted(means, 2.5), PercentileOfSorted(means, 97.5)};
}

std::array<double, 2> BootstrapCi95(std::size_t n_clusters,
                                    const std::function<double(const std::vector<std::size_t>&)>& statistic,
                                    std::uint64_t seed, int resamples) {
  TRACER_CHECK(resamples >= 1);
  if (n_clusters == 0) return {kNaN, kNaN};
  SplitMix64 rng(seed);
  std::vector<std::size_t> picked(n_clusters);
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t& i : picked) i = rng.UniformBelow(n_clusters);
    const double v = statistic(picked);
    if (std::isfinite(v)) values.push_back(v);
  }
  if (values.empty()) return {kNaN, kNaN};
  std::sort(values.begin(), values.end());
  return {PercentileOfSorted(values, 2.5), PercentileOfSorted(values, 97.5)};
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  for (double v : p) TRACER_CHECK_MSG(v >= 0.0 && v <= 1.0, "p-value " << v << " outside [0, 1]");
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  // Tied p may come in any order: the running maximum gives them the same
  // adjusted value (that of the first of them).
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(m);
  double running = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, p[order[k]] * static_cast<double>(m - k));
    adjusted[order[k]] = std::min(1.0, running);
  }
  return adjusted;
}

std::array<double, 2> ClopperPearson95(int successes, int trials) {
  const int k = successes, n = trials;
  TRACER_CHECK_MSG(n >= 1 && k >= 0 && k <= n, k << " successes of " << n << " trials");
  constexpr double kAlphaHalf = 0.025;
  // Lower bound: P(X >= k | p) rises with p; upper: P(X <= k | p) falls.
  const double lo = k == 0 ? 0.0
                           : BisectTail([&](double p) { return BinomialTail(k, n, p, true); }, kAlphaHalf, true);
  const double hi = k == n ? 1.0
                           : BisectTail([&](double p) { return BinomialTail(k, n, p, false); }, kAlphaHalf, false);
  return {lo, hi};
}

double McNemarExactP(int only_first, int only_second) {
  TRACER_CHECK(only_first >= 0 && only_second >= 0);
  return SignTestTwoSided(only_first, only_first + only_second);
}

double EffectSize(const std::vector<double>& differences) {
  const std::size_t n = differences.size();
  if (n < 2) return kNaN;
  const double mean = std::accumulate(differences.begin(), differences.end(), 0.0) / static_cast<double>(n);
  // Equal values: the two-pass sd would be a rounding residue of the mean,
  // not 0, and mean / residue a meaningless huge number.
  const bool all_equal = std::all_of(differences.begin(), differences.end(),
                                     [&](double x) { return x == differences.front(); });
  double sd = 0.0;
  if (!all_equal) {
    double ss = 0.0;
    for (double x : differences) ss += (x - mean) * (x - mean);
    sd = std::sqrt(ss / static_cast<double>(n - 1));
  }
  if (sd == 0.0) return mean == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), mean);
  return mean / sd;
}

PairedComparison ComparePaired(const std::vector<double>& differences, double tie_tolerance) {
  TRACER_CHECK(tie_tolerance >= 0.0);
  // A NaN would silently count as a tie in the sign test; it means a failed
  // run was not handled upstream.
  for (double d : differences) TRACER_CHECK_MSG(!std::isnan(d), "NaN paired difference");
  PairedComparison r;
  r.n = static_cast<int>(differences.size());
  r.mean_difference = r.n == 0 ? kNaN
                               : std::accumulate(differences.begin(), differences.end(), 0.0) / r.n;
  r.ci95 = BootstrapMeanCi95(differences);
  for (double d : differences) {
    if (d > tie_tolerance) ++r.better;
    else if (d < -tie_tolerance) ++r.worse;
    else ++r.ties;
  }
  r.sign_p = SignTestTwoSided(r.better, r.better + r.worse);
  r.wilcoxon_p = WilcoxonSignedRankP(differences);
  r.holm_p = r.wilcoxon_p;  // a family of one; ApplyHolm adjusts
  r.effect_size = EffectSize(differences);
  return r;
}

void ApplyHolm(const std::vector<PairedComparison*>& rows) {
  std::vector<double> p;
  p.reserve(rows.size());
  for (const PairedComparison* row : rows) {
    TRACER_CHECK(row != nullptr);
    p.push_back(row->wilcoxon_p);
  }
  const std::vector<double> adjusted = HolmAdjust(p);
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i]->holm_p = adjusted[i];
}

}  // namespace tracer::analysis

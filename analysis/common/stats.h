#pragma once
// Statistics of the paper's analysis (IV-C, IV-E): the exact two-sided sign
// test, PCA of mean actions, cosines between directions. Checked against
// closed forms in tests/analysis/.

#include <array>
#include <vector>

#include <Eigen/Core>

namespace tracer::analysis {

/// P(X <= k) for X ~ Binomial(n, 1/2): summed in integers up to n = 62
/// (one rounding), from lgamma beyond (relative error ~1e-15).
double BinomialHalfCdf(int k, int n);

/// Exact two-sided sign test with ties already dropped: `better` of `n`
/// non-tied pairs favour one side. p = min(1, 2 × smaller tail), as R's
/// binom.test. n = 0 gives p = 1.
double SignTestTwoSided(int better, int n);

struct PcaResult {
  Eigen::VectorXd mean;                 ///< column means of the data
  Eigen::VectorXd explained_ratio;      ///< variance share of each PC, decreasing, sums to 1
  Eigen::MatrixXd components;           ///< column k = PC k (unit length)
};

/// PCA by SVD of the centred rows of `data` (one observation per row).
/// Sign rule: each component is flipped so that its first entry is positive
/// (for [v_x, ω_z, h_body], PC1 points towards faster walking); a zero first
/// entry falls back to the largest-magnitude entry being positive.
PcaResult Pca(const Eigen::MatrixXd& data);

/// Percentile-bootstrap 95 % interval of PC1's explained share over
/// clusters: `rows_by_cluster[c]` holds cluster c's observations (one per
/// row, the same number of columns in every cluster); whole clusters are
/// resampled (BootstrapCi95, default seed and 10 000 resamples) and the PCA
/// refitted on their stacked rows. With contexts as clusters this is the
/// interval of the paper's PC1 share over the contexts a study could have
/// drawn. Fewer than two clusters returns [NaN, NaN].
std::array<double, 2> BootstrapPc1ShareCi95(const std::vector<Eigen::MatrixXd>& rows_by_cluster);

/// cos ∠(a, b); 0 when either vector is zero.
double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace tracer::analysis

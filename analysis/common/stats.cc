#include "analysis/common/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/SVD>

#include "analysis/common/inference.h"
#include "core/common/check.h"

namespace tracer::analysis {

double BinomialHalfCdf(int k, int n) {
  TRACER_CHECK(n >= 0);
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (n <= 62) {
    // Σ_{i<=k} C(n,i) in integers (C(62,31) < 2^59, so neither a term, its
    // next product nor the sum overflows), then one division by 2^n: the
    // correctly rounded p, so 9/9 prints as 0.00390625.
    std::uint64_t c = 1, sum = 1;
    for (int i = 1; i <= k; ++i) {
      c = c * static_cast<std::uint64_t>(n - i + 1) / static_cast<std::uint64_t>(i);
      sum += c;
    }
    return std::ldexp(static_cast<double>(sum), -n);
  }
  // Larger n: each term C(n,i) 2^-n from lgamma, relative error ~1e-15, far
  // below what a p-value needs, and no overflow.
  double sum = 0.0;
  for (int i = 0; i <= k; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, sum);
}

double SignTestTwoSided(int better, int n) {
  TRACER_CHECK(n >= 0 && better >= 0 && better <= n);
  if (n == 0) return 1.0;
  const int tail = std::min(better, n - better);
  return std::min(1.0, 2.0 * BinomialHalfCdf(tail, n));
}

PcaResult Pca(const Eigen::MatrixXd& data) {
  TRACER_CHECK_MSG(data.rows() >= 2, "PCA needs at least two observations");
  PcaResult r;
  r.mean = data.colwise().mean().transpose();
  const Eigen::MatrixXd centred = data.rowwise() - r.mean.transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);
  const Eigen::VectorXd s2 = svd.singularValues().array().square();
  const double total = s2.sum();
  r.explained_ratio = Eigen::VectorXd::Zero(data.cols());
  for (Eigen::Index k = 0; k < s2.size(); ++k) r.explained_ratio(k) = total > 0 ? s2(k) / total : 0.0;
  r.components = svd.matrixV();
  for (Eigen::Index k = 0; k < r.components.cols(); ++k) {
    Eigen::Index pivot = 0;
    if (std::abs(r.components(0, k)) < 1e-12) r.components.col(k).cwiseAbs().maxCoeff(&pivot);
    if (r.components(pivot, k) < 0) r.components.col(k) *= -1.0;
  }
  return r;
}

double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double na = a.norm(), nb = b.norm();
  if (na == 0.0 || nb == 0.0) return 0.0;
  return a.dot(b) / (na * nb);
}

std::array<double, 2> BootstrapPc1ShareCi95(const std::vector<Eigen::MatrixXd>& rows_by_cluster) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (rows_by_cluster.size() < 2) return {nan, nan};
  const Eigen::Index cols = rows_by_cluster.front().cols();
  for (const Eigen::MatrixXd& m : rows_by_cluster) TRACER_CHECK(m.cols() == cols);
  return BootstrapCi95(rows_by_cluster.size(), [&](const std::vector<std::size_t>& picked) {
    Eigen::Index rows = 0;
    for (std::size_t c : picked) rows += rows_by_cluster[c].rows();
    if (rows < 2) return nan;
    Eigen::MatrixXd data(rows, cols);
    Eigen::Index at = 0;
    for (std::size_t c : picked) {
      data.middleRows(at, rows_by_cluster[c].rows()) = rows_by_cluster[c];
      at += rows_by_cluster[c].rows();
    }
    const Eigen::VectorXd ratio = Pca(data).explained_ratio;
    return ratio.size() > 0 && ratio.sum() > 0 ? ratio(0) : nan;  // no variance: no PC1
  });
}

}  // namespace tracer::analysis

#include "core/learning/ars.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/check.h"

namespace tracer::learning {

ArsBatch DrawBatch(int num_parameters, int directions, SplitMix64& rng) {
  ArsBatch b;
  for (int k = 0; k < directions; ++k) {
    Eigen::VectorXd d(num_parameters);
    for (int i = 0; i < num_parameters; ++i) d(i) = rng.Normal();
    b.deltas.push_back(std::move(d));
  }
  return b;
}

Eigen::VectorXd ArsStep(const ArsBatch& batch, const std::vector<double>& r_plus, const std::vector<double>& r_minus,
                        const ArsOptions& o) {
  const int n = static_cast<int>(batch.deltas.size());
  TRACER_CHECK(n > 0 && static_cast<int>(r_plus.size()) == n && static_cast<int>(r_minus.size()) == n);
  const int b = std::clamp(o.top_directions, 1, n);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Stable sort: ties keep direction order, so the step is deterministic.
  std::stable_sort(order.begin(), order.end(), [&](int a, int c) {
    return std::max(r_plus[a], r_minus[a]) > std::max(r_plus[c], r_minus[c]);
  });
  std::vector<double> used;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(batch.deltas[0].size());
  for (int i = 0; i < b; ++i) {
    const int k = order[i];
    g += (r_plus[k] - r_minus[k]) * batch.deltas[k];
    used.push_back(r_plus[k]);
    used.push_back(r_minus[k]);
  }
  const double mean = std::accumulate(used.begin(), used.end(), 0.0) / used.size();
  double var = 0.0;
  for (double r : used) var += (r - mean) * (r - mean);
  const double sigma = std::sqrt(var / used.size());
  return (o.step_size / (b * (sigma > 1e-12 ? sigma : 1.0))) * g;
}

void RunningStats::Add(const Eigen::VectorXd& x) {
  if (mean.size() == 0) {
    mean = Eigen::VectorXd::Zero(x.size());
    m2 = Eigen::VectorXd::Zero(x.size());
  }
  count += 1.0;
  const Eigen::VectorXd d = x - mean;
  mean += d / count;
  m2 += d.cwiseProduct(x - mean);
}

void RunningStats::Merge(const RunningStats& o) {
  if (o.count == 0) return;
  if (count == 0) {
    *this = o;
    return;
  }
  const double n = count + o.count;
  const Eigen::VectorXd d = o.mean - mean;
  mean += d * (o.count / n);
  m2 += o.m2 + d.cwiseProduct(d) * (count * o.count / n);
  count = n;
}

Eigen::VectorXd RunningStats::Std(double floor) const {
  if (count < 2) return Eigen::VectorXd::Ones(mean.size());
  return (m2 / count).cwiseSqrt().cwiseMax(floor);
}

}  // namespace tracer::learning

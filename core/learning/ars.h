#pragma once
// Augmented Random Search (Mania, Guy & Recht 2018, "ARS V2-t"): a
// derivative-free policy search that estimates an ascent direction from
// antithetic parameter perturbations, keeps the top-b directions and scales
// the step by the spread of their returns. Chosen for π_HL because every
// return is one NMPC-in-the-loop episode (docs/training.md).

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/model/portable_random.h"

namespace tracer::learning {

struct ArsOptions {
  int directions = 8;       ///< N antithetic pairs per iteration
  int top_directions = 4;   ///< b ≤ N used in the update
  double step_size = 0.02;  ///< α
  double noise = 0.03;      ///< ν, perturbation scale
};

/// One iteration's perturbations, drawn from a seeded portable generator.
struct ArsBatch {
  std::vector<Eigen::VectorXd> deltas;  ///< N unit-variance Gaussian directions
};

ArsBatch DrawBatch(int num_parameters, int directions, SplitMix64& rng);

/// θ + α/(b σ_R) Σ_{top b} (R⁺_k − R⁻_k) δ_k, with the top b directions
/// ranked by max(R⁺_k, R⁻_k) and σ_R the standard deviation of their 2b
/// returns (1 when all equal). Returns the step taken.
Eigen::VectorXd ArsStep(const ArsBatch& batch, const std::vector<double>& r_plus, const std::vector<double>& r_minus,
                        const ArsOptions& options);

/// Running mean and variance of observation features (Welford, merged
/// across workers), frozen during an iteration as ARS V2 prescribes.
struct RunningStats {
  double count = 0.0;
  Eigen::VectorXd mean, m2;
  explicit RunningStats(int n = 0) : mean(Eigen::VectorXd::Zero(n)), m2(Eigen::VectorXd::Zero(n)) {}
  void Add(const Eigen::VectorXd& x);
  void Merge(const RunningStats& other);
  /// Standard deviation with a floor, so constant features do not divide by 0.
  Eigen::VectorXd Std(double floor = 1e-2) const;
};

}  // namespace tracer::learning

#pragma once
// The context-conditioned regret model R̂(c, β; η) of the paper's section
// V-A over a finite candidate set B of conditionings (docs/calibration.md).
// It predicts the normalised outcome Ĵ(c, β) of every candidate from the
// context descriptor φ(c); since Ω_η is linear in Ĵ, one model serves every
// η: R̂(c, β; η) = η·Ĵ̂(c, β) − min_β' η·Ĵ̂(c, β'), and the calibrated β* is
// its argmin (ties: the first candidate).
//
// Model classes:
//   "mean"   Ĵ̂(c, β) = the mean of Ĵ(c', β) over training contexts (one β
//            per η whatever the context: the context-free calibration)
//   "ridge"  per candidate, Ĵ̂ = W_β^T [1, standardised φ(c)], ridge λ
//   "knn"    the mean over the k training contexts nearest in standardised φ
//
// The feasible set B(c) of Eq. (2): with `min_success` > 0 only candidates
// that reached the goal in at least that share of the training contexts
// are offered (one set for every context: the sweeps are too small to learn
// where each β fails).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/calibration/outcome.h"

namespace tracer::calibration {

/// One conditioning of B.
struct Candidate {
  std::string name;
  std::array<double, 3> beta{};
};

/// One split's calibration sweep: every context under every candidate.
struct CalibrationTable {
  std::string experiment, identity_hash;  ///< provenance, when read from a database
  std::vector<std::string> contexts;
  std::vector<std::vector<double>> features;          ///< [context] φ(c)
  std::vector<Candidate> candidates;
  std::vector<std::vector<NormalisedOutcome>> outcome;  ///< [context][candidate] Ĵ
  std::vector<PhysicalOutcome> reference;             ///< [context] J_ref that Ĵ divides by

  /// Ω_η of candidate b in context c minus the best candidate's there.
  double Regret(std::size_t c, std::size_t b, const std::array<double, 3>& eta) const;
  /// The per-context oracle: argmin_b Ω_η (ties: the first).
  std::size_t Oracle(std::size_t c, const std::array<double, 3>& eta) const;
};

/// The "format" of a regret model file.
inline constexpr const char* kRegretModelFormat = "tracer-regret-model-1";
/// Largest k of a knn regret model (a fit spec's candidates, a model file).
inline constexpr int kMaxNeighbours = 100000;

struct RegretModelChoice {
  std::string model_class = "ridge";
  double ridge_lambda = 1.0;  ///< ridge
  int neighbours = 3;         ///< knn
  double min_success = 0.0;   ///< share of training contexts a candidate must reach the goal in
  /// "ridge λ=1", "knn k=3", "mean", with ", B ≥ 85 %" when min_success > 0.
  std::string Label() const;
};

class RegretModel {
 public:
  RegretModelChoice choice;
  std::vector<Candidate> candidates;
  std::vector<std::string> feature_names;
  Eigen::VectorXd feature_mean, feature_scale;
  std::vector<Eigen::MatrixXd> weights;  ///< ridge: per candidate, (1 + features) × 3
  Eigen::MatrixXd train_features;        ///< mean, knn: standardised φ, one row per training context
  std::vector<std::vector<NormalisedOutcome>> train_outcome;  ///< mean, knn: [context][candidate]
  std::vector<bool> feasible;  ///< per candidate: in B (see min_success)

  /// Ĵ̂(c, β_b).
  NormalisedOutcome Predict(const std::vector<double>& features, std::size_t b) const;
  /// R̂(c, β_b; η) for every candidate b (+∞ outside the feasible set).
  std::vector<double> Regrets(const std::vector<double>& features, const std::array<double, 3>& eta) const;
  /// β* = argmin_b R̂ (ties: the first candidate).
  std::size_t Select(const std::vector<double>& features, const std::array<double, 3>& eta) const;
};

/// Fits `choice` on `train` (deterministic). Throws InputError when the
/// table has no contexts, no candidates, or a class it does not know.
RegretModel FitRegretModel(const CalibrationTable& train, const RegretModelChoice& choice);

/// The model file: the model and its provenance (the sweeps, the choice, the
/// validation figures). Errors name the file and the JSON pointer.
struct RegretModelFile {
  RegretModel model;
  nlohmann::json provenance = nlohmann::json::object();
  std::string sha256;  ///< of the file's bytes, set by Load
};
RegretModelFile LoadRegretModel(const std::filesystem::path& file);
void SaveRegretModel(const RegretModelFile& m, const std::filesystem::path& file);

}  // namespace tracer::calibration

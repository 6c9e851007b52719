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
//   "joint"  one model over (context, β): β is an input, so the candidates
//            inform each other and predictions vary smoothly over the
//            simplex. Features ψ(c, β) = [1, φ, b(β), φ ⊗ b(β)] with b the
//            monomials of (β_M, β_S) up to `beta_degree`. With
//            feasibility_lambda > 0 it is two models: a logistic regression
//            of the probability p(c, β) of reaching the goal (ridge
//            feasibility_lambda) and a ridge regression of Ĵ over the
//            goal-reaching episodes (ridge_lambda), combined into the
//            expected Ĵ = p Ĵ_goal + (1 − p) kFailedComponent; with 0, one
//            ridge regression of the mean Ĵ, failures included.
//
// The feasible set B(c) of Eq. (2): with `min_success` > 0 only candidates
// that reached the goal in at least that share of the training contexts
// are offered (one set for every context: the sweeps are too small to learn
// where each β fails).

#include <array>
#include <filesystem>
#include <optional>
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
  std::string role;  ///< the sweep condition's role ("balanced", "anchor:motion", …), when read from a database
};

/// Where two candidate sets first differ in β (to 1e-9), in order: nothing
/// when they are the same; the shorter length when one is a prefix of the
/// other.
std::optional<std::size_t> FirstCandidateDifference(const std::vector<Candidate>& a, const std::vector<Candidate>& b);

/// One split's calibration sweep: every context under every candidate,
/// each cell the mean over its repeats.
struct CalibrationTable {
  std::string experiment, identity_hash;  ///< provenance, when read from a database
  std::vector<std::string> contexts;
  std::vector<std::vector<double>> features;          ///< [context] φ(c)
  std::vector<Candidate> candidates;
  /// [context][candidate] Ĵ, the mean over the cell's repeats (a failed
  /// repeat counts kFailedComponent): the expected outcome Ω_η is linear in.
  std::vector<std::vector<NormalisedOutcome>> outcome;
  std::vector<PhysicalOutcome> reference;             ///< [context] J_ref that Ĵ divides by
  int repeats = 1;                                    ///< episodes per cell
  /// [context][candidate] the share of the cell's repeats that reached the
  /// goal, and the mean Ĵ over those (NaN when none did). Empty: read off
  /// `outcome` (one repeat per cell).
  std::vector<std::vector<double>> goal_share;
  std::vector<std::vector<NormalisedOutcome>> goal_outcome;

  double GoalShare(std::size_t c, std::size_t b) const;
  NormalisedOutcome GoalOutcome(std::size_t c, std::size_t b) const;
  /// The two tables' contexts after one another (names prefixed "<prefix>/");
  /// the candidates must be the same (InputError otherwise).
  static CalibrationTable Pool(const CalibrationTable& a, const std::string& a_prefix, const CalibrationTable& b,
                               const std::string& b_prefix);
  /// The table without context `c` (leave-one-context-out), or only context `c`.
  CalibrationTable Without(std::size_t c) const;
  CalibrationTable Only(std::size_t c) const;

  /// Ω_η of candidate b in context c minus the best candidate's there.
  double Regret(std::size_t c, std::size_t b, const std::array<double, 3>& eta) const;
  /// The per-context oracle: argmin_b Ω_η (ties: the first).
  std::size_t Oracle(std::size_t c, const std::array<double, 3>& eta) const;
};

/// ψ(c, β) of the joint class from standardised φ: [1, φ, b(β), φ ⊗ b(β)].
Eigen::VectorXd JointFeatures(const Eigen::VectorXd& standardised_phi, const std::array<double, 3>& beta, int beta_degree);

/// The "format" of a regret model file.
inline constexpr const char* kRegretModelFormat = "tracer-regret-model-1";
/// Largest k of a knn regret model (a fit spec's candidates, a model file).
inline constexpr int kMaxNeighbours = 100000;
/// Largest degree of the joint class's β monomials.
inline constexpr int kMaxBetaDegree = 4;

struct RegretModelChoice {
  std::string model_class = "ridge";
  double ridge_lambda = 1.0;  ///< ridge
  int neighbours = 3;         ///< knn
  double min_success = 0.0;   ///< share of training contexts a candidate must reach the goal in
  int beta_degree = 2;              ///< joint: degree of b(β)
  double feasibility_lambda = 0.0;  ///< joint: ridge of the goal model; 0 = no separate goal model
  /// "ridge λ=1", "knn k=3", "mean", "joint b²  λ=1 p-λ=1", with ", B ≥ 85 %"
  /// when min_success > 0.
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
  Eigen::MatrixXd joint_outcome;      ///< joint: ψ → Ĵ (goal-reaching Ĵ when joint_feasibility is set), dim ψ × 3
  Eigen::VectorXd joint_feasibility;  ///< joint: ψ → logit p(goal); empty without a goal model

  /// Ĵ̂(c, β_b): the expected normalised outcome.
  NormalisedOutcome Predict(const std::vector<double>& features, std::size_t b) const;
  /// The predicted probability that β_b reaches the goal in c: the goal
  /// model of the joint class; NaN for a class without one.
  double GoalProbability(const std::vector<double>& features, std::size_t b) const;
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

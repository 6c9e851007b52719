#pragma once
// `tracer fit objective FIT_SPEC`: the regret model of the calibrated
// Objective, fitted on the training split's calibration sweep and chosen by
// its mean regret on the validation split's sweep; the baselines — β = η
// (the anchor), a direct context → β regression, the context-free "mean"
// calibration — are measured the same way, the per-context oracle is the
// bound (regret 0). docs/calibration.md.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/calibration/regret_model.h"
#include "core/common/json_file.h"
#include "core/fit/fit_spec.h"

namespace tracer::calibration {

/// A calibration sweep read back from its database (one experiment whose
/// conditions each hold β fixed: each condition is a candidate, the β its
/// Objective chose in the stored decisions, named as the condition). Ĵ per
/// context uses ContextReference with the condition whose role is
/// `balanced` as the Balanced episode. Contexts where no episode reached the
/// goal are left out (they carry no information). Throws InputError naming
/// the database for anything else.
CalibrationTable LoadCalibrationTable(const std::filesystem::path& db);

/// The fit spec (JSON; errors name the file and the JSON pointer):
///   {"name", "description", "train_db", "validation_db", "output",
///    "preferences": [[η_M, η_S, η_E], ...]   the η the choice is scored on
///    "candidates": {"model_class": [...], "ridge_lambda": [...], "neighbours": [...]}}
/// Paths are relative to the spec's folder.
struct ObjectiveFitSpec : FitSpecPaths {
  std::vector<std::array<double, 3>> preferences;
  std::vector<RegretModelChoice> candidates;
};
ObjectiveFitSpec LoadObjectiveFitSpec(const std::filesystem::path& file);

/// A way of picking β per (context, η) and its regret: the mean over
/// contexts and preferences, and the mean per preference.
struct MethodRegret {
  std::string method;
  double mean = 0.0;
  std::vector<double> per_preference;
};

/// β = η, or the candidate nearest to η when η is not one.
std::size_t AnchorPick(const CalibrationTable& table, const std::array<double, 3>& eta);

/// The direct context → β baseline: for each η, ridge regression from
/// standardised φ(c) to the training oracle's β, the prediction clipped to
/// the simplex and snapped to the nearest candidate.
class DirectBetaRegression {
 public:
  DirectBetaRegression(const CalibrationTable& train, const std::vector<std::array<double, 3>>& preferences,
                       double ridge_lambda);
  std::size_t Pick(const std::vector<double>& features, std::size_t preference) const;

 private:
  std::vector<Candidate> candidates_;
  RegretModel standardiser_;  // its feature mean and scale
  std::vector<Eigen::MatrixXd> weights_;  // per preference: (1 + features) × 3
};

struct ObjectiveFitSummary {
  std::vector<std::pair<RegretModelChoice, MethodRegret>> validation;  ///< per candidate model
  std::size_t chosen = 0;
  MethodRegret anchor, direct, oracle;  ///< on validation (direct: its λ chosen there too)
  double direct_lambda = 0.0;
  std::size_t train_contexts = 0, validation_contexts = 0, n_candidates = 0;
  std::filesystem::path output;
};

/// Loads both sweeps, fits every candidate model, keeps the best on
/// validation and writes it to the spec's output with provenance.
ObjectiveFitSummary FitObjective(const ObjectiveFitSpec& spec);

/// What `tracer fit objective` prints: every candidate's and baseline's
/// validation regret (mean and per preference), the chosen one marked.
std::string FormatObjectiveFit(const ObjectiveFitSummary& s);

}  // namespace tracer::calibration

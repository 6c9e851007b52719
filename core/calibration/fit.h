#pragma once
// `tracer fit objective FIT_SPEC`: the regret model of the calibrated
// Objective, fitted on the training split's calibration sweep and chosen by
// its mean regret on the validation split's sweep; the baselines — β = η
// (the anchor), a direct context → β regression, the context-free "mean"
// calibration — are measured the same way, the per-context oracle is the
// bound (regret 0). docs/calibration.md.

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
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
///    "selection": "validation"   (default) fit on train_db, choose by the
///                 mean regret on validation_db;
///                 "leave_one_context_out": pool both sweeps, choose by the
///                 mean regret over the pool with each context predicted by
///                 the model fitted without it, fit the choice on the pool.
inline constexpr const char* kSelectValidation = "validation";
inline constexpr const char* kSelectLeaveOneContextOut = "leave_one_context_out";

struct ObjectiveFitSpec : FitSpecPaths {
  std::vector<std::array<double, 3>> preferences;
  std::vector<RegretModelChoice> candidates;
  std::string selection = kSelectValidation;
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

/// The winner's curse of a model's picks: its own Ω_η of the β it picked
/// against the realised Ω_η of that β, over out-of-sample (context, η)
/// pairs. An argmin over noisy predictions is optimistic: mean_predicted <
/// mean_realised.
struct PickCalibration {
  int n = 0;
  double mean_predicted = std::numeric_limits<double>::quiet_NaN();
  double mean_realised = std::numeric_limits<double>::quiet_NaN();
  double pearson_r = std::numeric_limits<double>::quiet_NaN();
};

/// The winner's curse of paired (predicted, realised) Ω_η: their means and
/// Pearson r (NaN when either side is constant or there are none).
PickCalibration CalibrationOfPicks(const std::vector<double>& predicted, const std::vector<double>& realised);

/// A rule's mean regret out of sample with the winner's curse of its picks.
struct OutOfSampleScore {
  MethodRegret regret;
  PickCalibration curse;
};

/// Every context of `pool` predicted by the model `choice` fitted on the
/// others (leave one context out): the mean regret over contexts and
/// preferences, and the model's predicted Ω_η of each pick against the
/// realised one.
OutOfSampleScore LeaveOneContextOut(const RegretModelChoice& choice, const CalibrationTable& pool,
                                    const std::vector<std::array<double, 3>>& preferences);

struct ObjectiveFitSummary {
  std::string selection = kSelectValidation;
  /// Per candidate model, its mean regret by the selection criterion.
  std::vector<std::pair<RegretModelChoice, MethodRegret>> validation;
  std::vector<PickCalibration> curse;  ///< per candidate model, the same picks
  std::size_t chosen = 0;
  /// The best candidate of class "mean" (the context-free calibration), if any.
  std::optional<std::size_t> context_free;
  MethodRegret anchor, direct, oracle;  ///< by the same criterion (direct: its λ chosen there too)
  double direct_lambda = 0.0;
  std::size_t train_contexts = 0, validation_contexts = 0, n_candidates = 0;
  std::filesystem::path output;
};

/// Loads both sweeps, scores every candidate model by the spec's selection,
/// keeps the best and writes it to the spec's output with provenance.
ObjectiveFitSummary FitObjective(const ObjectiveFitSpec& spec);

/// What `tracer fit objective` prints: every candidate's and baseline's
/// validation regret (mean and per preference), the chosen one marked.
std::string FormatObjectiveFit(const ObjectiveFitSummary& s);

}  // namespace tracer::calibration

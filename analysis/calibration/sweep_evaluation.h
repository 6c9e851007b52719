#pragma once
// `tracer report calibration-sweep --db TEST_SWEEP --fit-spec FIT_SPEC`: the
// calibrated Objective and every baseline scored on a calibration sweep of
// contexts none of them was fitted or chosen on (docs/calibration.md,
// "Sampled contexts"). The sweep holds every candidate β in every context,
// so each method's pick is read off it: its regret, and its physical outcome
// against Balanced's, with no episode run for the method itself. The
// methods:
//   calibrated     the fit spec's model file (the chosen (context, β) model)
//   context-free   the best "mean" model of the same selection, refitted as
//                  the choice saw it (one β per η whatever the context)
//   direct         context → β ridge regression, its λ from the choice
//   β = η          the candidate equal to η (the sweep's lattice holds every
//                  η of the fit spec, else the nearest)
//   Table I anchor the paper's conditioning for a corner η (the sweep's
//                  condition of role anchor:<objective>), β = η otherwise
//   oracle         the per-context best candidate (regret 0: the bound)
// Every difference is paired over contexts: mean, 95 % cluster-bootstrap
// interval, sign counts, Wilcoxon p and Holm over the report's tests.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/common/inference.h"
#include "core/calibration/fit.h"

namespace tracer::analysis {

struct SweepEvaluation {
  std::string test_experiment, model_file, model_label, model_sha256;
  std::vector<std::string> contexts;
  std::vector<std::string> candidates;  ///< the sweep's condition names, in order
  std::vector<std::array<double, 3>> preferences;
  int repeats = 1;
  struct Method {
    std::string name, description;
    std::vector<std::vector<std::size_t>> picks;   ///< [preference][context]
    std::vector<std::vector<double>> regret;       ///< [preference][context]
    std::vector<double> mean_regret;               ///< [preference]
    std::vector<std::array<double, 2>> regret_ci95;  ///< [preference], cluster bootstrap over contexts
    double mean = 0.0;                             ///< over contexts and preferences
    std::array<double, 2> ci95{};
  };
  std::vector<Method> methods;  ///< calibrated first, oracle last
  /// Calibrated against a baseline for one preference (or, with preference
  /// = −1, the mean over preferences per context): d = baseline's regret −
  /// calibrated's, so d > 0 is the calibrated pick doing better.
  struct Comparison {
    std::string baseline;
    int preference = -1;
    std::vector<double> differences;
    PairedComparison stats;
  };
  std::vector<Comparison> comparisons;
  /// For each corner η, the component it asks for (time, attitude, energy):
  /// in the contexts where a method's pick and Balanced reached the goal in
  /// every repeat, how often the pick's mean is lower than Balanced's.
  struct Physical {
    std::string method, component;
    int preference = 0;
    int compared = 0, lower = 0;
  };
  std::vector<Physical> physical;
  calibration::PickCalibration curse;  ///< the calibrated model's predicted vs realised Ω on the test sweep
  /// Realised − predicted Ω_η, averaged over the preferences per context:
  /// its mean and 95 % cluster-bootstrap interval over contexts.
  double curse_gap = 0.0;
  std::array<double, 2> curse_gap_ci95{};
  calibration::PickCalibration selection_curse;  ///< the same, out of sample on the pool (from the model file)
};

/// Throws InputError naming the file for a model that is not the fit spec's
/// leave-one-context-out output, or whose candidates or descriptor differ
/// from the test sweep's, and for a test sweep that is one of the fit's own.
SweepEvaluation EvaluateOnSweep(const std::filesystem::path& test_db, const std::filesystem::path& fit_spec);

std::string RenderSweepEvaluationMarkdown(const SweepEvaluation& e);
std::string RenderSweepEvaluationJson(const SweepEvaluation& e);

}  // namespace tracer::analysis

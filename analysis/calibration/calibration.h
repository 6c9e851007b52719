#pragma once
// The calibration study's report (docs/calibration.md): for every condition
// of a study, its physical outcome against Balanced per context (episodes
// that reached the goal only) and its regret against the per-context oracle
// of a calibration sweep over the same contexts:
//   regret(c) = Ω_η(J_condition(c) / J_ref(c)) − min_{β ∈ B} Ω_η(Ĵ_sweep(c, β))
// with η the condition's preference and J_ref the sweep's reference of the
// context (docs/metrics.md, "Ω_η"). Beside the conditions, β = η read off
// the sweep (the candidate nearest to η) for each η the study uses. Every
// comparison carries its mean difference, 95 % cluster-bootstrap interval
// over contexts, sign and Wilcoxon p, and the Holm adjustment over all the
// report's Wilcoxon tests (analysis/common/inference.h).

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/common/cells.h"
#include "core/calibration/outcome.h"
#include "analysis/common/inference.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// A cell's physical outcome as Ω_η reads it: reached the goal when every
/// episode did, J the means over the goal-reaching episodes.
calibration::PhysicalOutcome PhysicalOutcomeOf(const CellMeans& cell);

/// "(0.70, 0.15, 0.15)": a preference, a conditioning or Ĵ in tables.
std::string FormatTriple(const std::array<double, 3>& w);

struct CalibrationReport {
  ExperimentSummary experiment;
  std::string oracle_experiment;
  std::vector<std::string> contexts;  ///< the study's, in spec order
  struct Condition {
    std::string name, objective_plugin;
    std::array<double, 3> eta{};
    int goals = 0, episodes = 0;  ///< over every context
    /// Contexts where both this condition and Balanced reached the goal in
    /// every episode, and how many of them this one was lower in.
    int compared = 0, time_lower = 0, attitude_lower = 0, energy_lower = 0;
    std::array<double, 2> goal_ci95{};  ///< Clopper–Pearson over the stored episodes
    /// Over the compared contexts, this condition's value minus Balanced's
    /// (negative: lower than Balanced) for completion time, attitude RMS and
    /// episode energy, with their statistics; empty for Balanced itself.
    std::vector<PairedComparison> physical_vs_balanced;
    std::map<std::string, double> regret;                ///< by context (in the sweep)
    std::map<std::string, std::array<double, 3>> beta;   ///< mean chosen β, by context
    double mean_regret = 0.0;
    std::array<double, 2> regret_ci95{};  ///< cluster bootstrap of mean_regret over contexts
  };
  std::vector<Condition> conditions;  ///< spec order
  /// β = η read off the sweep, per distinct η of the conditions.
  struct SweepPick {
    std::array<double, 3> eta{};
    std::string candidate;  ///< the sweep condition nearest to η
    std::map<std::string, double> regret;  ///< by context
    double mean_regret = 0.0;
  };
  std::vector<SweepPick> beta_equals_eta;
  /// Regret of a condition against each reference with the same η: every
  /// other condition of the study with that η (e.g. the Table I anchor a
  /// calibrated condition replaces) and β = η read off the sweep. Paired
  /// over the contexts both have a regret in; difference candidate −
  /// reference (negative: the candidate's regret is lower). Only conditions
  /// whose Objective is not a fixed β are candidates.
  struct RegretComparison {
    std::string candidate, reference;
    std::vector<double> differences;
    PairedComparison stats;
  };
  std::vector<RegretComparison> regret_comparisons;
  /// Physical names in the order of Condition::physical_vs_balanced.
  static constexpr std::array<const char*, 3> kPhysical = {"completion_time_s", "attitude_rms_rad", "energy_J"};
  std::size_t oracle_contexts = 0;
};

/// Throws InputError when the study has no `balanced` condition or shares no
/// context with the sweep (LoadCalibrationTable's errors for the sweep).
CalibrationReport ComputeCalibrationReport(ResultStore& store, const Study& study,
                                           const std::filesystem::path& oracle_db);

std::string RenderCalibrationMarkdown(const CalibrationReport& r);
std::string RenderCalibrationJson(const CalibrationReport& r);

}  // namespace tracer::analysis

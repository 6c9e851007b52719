#pragma once
// The calibration study's report (docs/calibration.md): for every condition
// of a study, its physical outcome against Balanced per context (episodes
// that reached the goal only) and its regret against the per-context oracle
// of a calibration sweep over the same contexts:
//   regret(c) = Ω_η(J_condition(c) / J_ref(c)) − min_{β ∈ B} Ω_η(Ĵ_sweep(c, β))
// with η the condition's preference and J_ref the sweep's reference of the
// context (docs/metrics.md, "Ω_η"). Beside the conditions, β = η read off
// the sweep (the candidate nearest to η) for each η the study uses.

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/common/cells.h"
#include "core/calibration/outcome.h"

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
    std::map<std::string, double> regret;                ///< by context (in the sweep)
    std::map<std::string, std::array<double, 3>> beta;   ///< mean chosen β, by context
    double mean_regret = 0.0;
  };
  std::vector<Condition> conditions;  ///< spec order
  /// β = η read off the sweep, per distinct η of the conditions.
  struct SweepPick {
    std::array<double, 3> eta{};
    std::string candidate;  ///< the sweep condition nearest to η
    double mean_regret = 0.0;
  };
  std::vector<SweepPick> beta_equals_eta;
  std::size_t oracle_contexts = 0;
};

/// Throws InputError when the study has no `balanced` condition or shares no
/// context with the sweep (LoadCalibrationTable's errors for the sweep).
CalibrationReport ComputeCalibrationReport(ResultStore& store, const Study& study,
                                           const std::filesystem::path& oracle_db);

std::string RenderCalibrationMarkdown(const CalibrationReport& r);
std::string RenderCalibrationJson(const CalibrationReport& r);

}  // namespace tracer::analysis

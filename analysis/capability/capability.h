#pragma once
// Capability: how each condition copes as one difficulty rises, per terrain
// family. Each context's (family, difficulty) comes from its stored spec
// (context_spec.h); per family, condition and difficulty value the report
// gives the success rate (goal reached) with its exact 95 % interval and the
// mean rollout costs.

#include <map>
#include <string>
#include <vector>

#include "analysis/common/palette.h"
#include "analysis/common/cells.h"
#include "analysis/common/context_spec.h"

namespace tracer::analysis {

/// One (family, condition, difficulty): the contexts at that difficulty
/// pooled.
struct CapabilityPoint {
  double difficulty = 0;
  std::vector<std::string> contexts;
  int n_stored = 0;  ///< every stored episode (failed ones did not reach the goal either)
  int n_done = 0;    ///< completed episodes: the C̄ means are over these
  int n_goal = 0;
  double success_rate = 0;  ///< n_goal / n_stored
  /// Clopper–Pearson 95 % interval of the success rate over the stored
  /// episodes ([NaN, NaN] with none).
  std::array<double, 2> success_ci95{};
  double cbar_m = 0, cbar_s = 0, cbar_e = 0;  ///< means over completed episodes (NaN: none)
};
struct CapabilityCurve {
  std::string condition;
  std::vector<CapabilityPoint> points;  ///< by increasing difficulty value
};
struct CapabilityFamily {
  std::string family, parameter, unit;
  int n_difficulties = 0;  ///< distinct difficulty values
  std::vector<CapabilityCurve> curves;  ///< in condition order
};
struct CapabilityReport {
  ExperimentSummary experiment;
  std::vector<std::string> conditions;
  ConditionPalette palette;  ///< how each condition is drawn
  std::vector<std::string> contexts;
  std::map<std::string, ContextDifficulty> difficulty;  ///< by context
  /// Families with a difficulty, in order of first appearance; "mixed",
  /// "unknown" and "flat" contexts are listed in `difficulty` only.
  std::vector<CapabilityFamily> families;
  /// True when some family has two or more difficulty values: a sweep.
  bool IsSweep() const;
};

CapabilityReport ComputeCapability(const Study& study);

std::string RenderCapabilityMarkdown(const CapabilityReport& r);
std::string RenderCapabilityJson(const CapabilityReport& r);

}  // namespace tracer::analysis

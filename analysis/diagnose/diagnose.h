#pragma once
// Where a preference is lost (the paper's section V-D): for every
// (context, condition) whose physical outcome does not follow the
// condition's preference relative to Balanced, the interface the mismatch
// belongs to, with the evidence rows (the decisions of
// analysis/strategy/sql/strategy_actions.sql, the solves of diagnose_conditions.sql).
// Rules and thresholds:
// docs/analysis.md, "Where a preference is lost".
//
// A condition's target preference τ is its η when η is not Balanced (the
// calibration study), else the corner of its largest mean β component (the
// Table I anchors: η is left Balanced, β carries the objective); a
// condition whose η and β are both Balanced is the reference or a baseline
// and is not examined. The outcome is preserved when both cells reached the
// goal in every episode and Ω_τ(J / J_Balanced) < 1 (docs/metrics.md), i.e.
// the τ-weighted outcome is better than Balanced's; it is lost when it is
// not, or when the condition did not reach the goal and Balanced did.
// Contexts where Balanced did not reach the goal give no reference.
//
// The first rule that holds names the interface:
//   execution    an episode fell, or the NMPC failed on more than
//                `solver_failure_share` of its solves
//   strategy     Θ did not move from Balanced's (`theta_shift` below its
//                threshold: RMS over the commanded components of the mean
//                difference, each over its bound range), or sat at its
//                bounds (a component within 2 % of its range from a bound on
//                more than `at_bound_share` of the decisions)
//   execution    the realised forward velocity missed the commanded one by
//                more than `tracking_error_mps` on average
//   interaction  the Interaction layer's mean normalised prediction error
//                is above `response_error`
//   objective    otherwise: Θ moved as β asked, the layers below did what Θ
//                said, and J still did not follow — β was the wrong
//                conditioning for η here

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/common/cells.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// Chosen on the injected faults of the widened validation contexts
/// (`tracer report diagnose-thresholds --choose`, docs/analysis.md "Where a
/// preference is lost"): 42 of their 50 cases labelled correctly, against
/// 20 under the values first set from test-split figures (0.05, 0.05, 0.5,
/// 0.10, 0.5).
struct DiagnosisThresholds {
  double solver_failure_share = 0.05;
  double theta_shift = 0.002;
  double at_bound_share = 0.7;
  double tracking_error_mps = 0.05;
  double response_error = 3.0;
};

/// What the rules read for one (context, condition), beside Balanced's.
struct DiagnosisEvidence {
  std::array<double, 3> target{};     ///< τ
  std::array<double, 3> beta{};       ///< mean β over the decisions
  std::optional<std::array<double, 3>> normalised;  ///< J / J_Balanced, when the condition reached the goal
  double omega = 0.0;                 ///< Ω_τ(J / J_Balanced); kFailedComponent when it did not reach the goal
  bool reached_goal = false;
  int n_fall = 0;
  double solver_failure_share = 0.0;  ///< (not converged + fallbacks) / solves
  double theta_shift = 0.0;
  double at_bound_share = 0.0;
  double tracking_error_mps = 0.0;
  std::optional<double> response_error;  ///< absent without a predictor
};

struct DiagnosisEntry {
  std::string context, objective;  ///< objective: the condition's name
  std::string interface;           ///< objective | interaction | strategy | execution
  std::string reason;              ///< the rule that fired, in words with its figure
  DiagnosisEvidence evidence;
};

struct Diagnosis {
  ExperimentSummary experiment;
  DiagnosisThresholds thresholds;
  int examined = 0, preserved = 0;
  /// (context, condition) pairs not examined and why (no Balanced reference,
  /// or no completed episode of the condition).
  std::vector<std::string> skipped;
  std::vector<DiagnosisEntry> entries;  ///< the lost ones, by condition then context
};

/// The rule list's (interface, reason) for one entry's evidence: the first
/// rule of docs/analysis.md's table that holds under `t`.
std::pair<std::string, std::string> AttributeRuleList(const DiagnosisEvidence& e, const DiagnosisThresholds& t);

/// Throws InputError when the experiment has no `balanced` condition or no
/// condition with a target preference.
Diagnosis ComputeDiagnosis(ResultStore& store, const Study& study, const DiagnosisThresholds& thresholds = {});

std::string RenderDiagnosisMarkdown(const Diagnosis& d);
/// {"experiment", "thresholds", "examined", "preserved", "skipped",
///  "entries": [{"context", "objective", "interface", "reason", "evidence": {...}}]}
std::string RenderDiagnosisJson(const Diagnosis& d);

}  // namespace tracer::analysis

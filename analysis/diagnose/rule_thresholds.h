#pragma once
// The rule list's thresholds (`tracer report diagnose`, DiagnosisThresholds)
// judged on cases whose failing layer is known: the injected-fault cases of
// an interventional diagnosis (`tracer diagnose --format json` of a fault
// study: the entries with "injected_status": "lost"). Evaluated for one set
// of thresholds, or chosen over a stated grid — on a validation fault study
// only; the choice and its figure are in docs/analysis.md.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "analysis/diagnose/diagnose.h"

namespace tracer::analysis {

/// A (condition, context) whose preference an injected fault lost.
struct LabelledCase {
  std::string condition, context, injected;
};

/// The labelled cases of an interventional diagnosis's JSON; InputError
/// naming the file when it is not one, or holds no labelled case.
std::vector<LabelledCase> ReadLabelledCases(const std::filesystem::path& file);

struct RuleListScore {
  DiagnosisThresholds thresholds;
  int correct = 0, total = 0;
  /// injected layer -> rule-list label ("not listed" when the rule list
  /// keeps the case: its Ω criterion has no tie tolerance) -> cases.
  std::map<std::string, std::map<std::string, int>> confusion;
  int CorrectOf(const std::string& layer) const;
  int TotalOf(const std::string& layer) const;
};

/// The rule list's labels, under `t`, of the labelled cases of `evidence`
/// (a ComputeDiagnosis of the fault study: its entries carry the evidence,
/// which does not depend on the thresholds).
RuleListScore ScoreRuleList(const Diagnosis& evidence, const std::vector<LabelledCase>& cases,
                            const DiagnosisThresholds& t);

/// The grid ChooseRuleThresholds searches, per threshold.
struct ThresholdGrid {
  std::vector<double> solver_failure_share = {0.01, 0.02, 0.05, 0.10, 0.20};
  std::vector<double> theta_shift = {0.0, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.08};
  std::vector<double> at_bound_share = {0.3, 0.5, 0.7, 0.9, 1.0};
  std::vector<double> tracking_error_mps = {0.03, 0.05, 0.10, 0.15, 0.20, 0.30};
  std::vector<double> response_error = {0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0, 6.0};
};

/// Every point of the grid scored; the best first: most cases correct, then
/// the highest lowest per-layer share correct, then the fewest thresholds
/// changed from the defaults, then grid order.
std::vector<RuleListScore> ChooseRuleThresholds(const Diagnosis& evidence, const std::vector<LabelledCase>& cases,
                                                const ThresholdGrid& grid = {});

std::string RenderRuleListScore(const RuleListScore& s, const std::string& title);

}  // namespace tracer::analysis

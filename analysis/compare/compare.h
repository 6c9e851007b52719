#pragma once
// Paired comparisons of two conditions over an experiment's contexts, with
// the exact sign test: the one piece of code behind Table I, Balanced vs
// Fixed, and `tracer report compare` for any condition sets.
//
// A reward-side quantity (C̄_i) compares every context where both conditions
// have completed episodes, whatever their outcome. A physical quantity
// (completion time, RMS attitude, slip, energy) compares only contexts where
// every stored episode of both conditions reached the goal: a context where
// either side has a fall, timeout or failed episode is excluded and counted,
// so a fall never counts as a shorter completion time.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/common/constants.h"
#include "analysis/common/cells.h"
#include "analysis/common/inference.h"

namespace tracer::analysis {

/// A paired comparison over contexts: how often `candidate` is lower than
/// `reference`, ties dropped, with the exact two-sided sign test.
struct Comparison {
  std::string candidate, reference, quantity;
  double tie_band = 0.0;  ///< |difference| below this is a tie (0: only exact equality)
  int better = 0, worse = 0, ties = 0, n_contexts = 0;  ///< n_contexts: compared
  double p_value = 1.0;   ///< over the better + worse non-tied contexts
  std::vector<std::string> better_contexts;
  /// Physical quantities: contexts left out because a side has an episode
  /// that did not reach the goal, and how many contexts have a fall, a
  /// timeout or a failed episode on either side (a context may have several).
  int excluded = 0, excluded_fall = 0, excluded_timeout = 0, excluded_failed = 0;
  /// Physical quantities, failure-aware: excluded contexts where the
  /// candidate itself has an episode that did not reach the goal. Counted
  /// as "not improved", they give better / (n_contexts + candidate_failed).
  int candidate_failed = 0;
  std::vector<std::string> excluded_contexts;
  /// The per-context differences candidate − reference (units of the
  /// quantity; negative: the candidate's is lower), in context order, and
  /// their statistics (analysis/common/inference.h): mean difference, 95 %
  /// cluster-bootstrap interval over contexts, Wilcoxon signed-rank p, its
  /// Holm adjustment over the comparisons of one table, effect size. The
  /// unit is the context: repeats are averaged within a context first.
  std::vector<double> differences;
  /// Its better/worse/ties follow inference.h (d > 0 counts as "better"),
  /// the opposite of this struct's: the reported counts are the ones above.
  PairedComparison stats;
};

/// Holm-adjusts the Wilcoxon p of every comparison given, as one family
/// (the comparisons of one table).
void AdjustHolm(const std::vector<Comparison*>& family);

/// Compares `quantity` (a Quantities() name) of two conditions over the
/// study's contexts; the tie band is one decision step for completion time, 0
/// otherwise. Throws InputError for an unknown quantity.
Comparison Compare(const Study& study, const std::string& candidate, const std::string& reference,
                   const std::string& quantity);

/// "better/n_contexts" of a comparison.
std::string Fraction(const Comparison& c);
/// "better/(n_contexts + candidate_failed)": a physical comparison in which
/// a failure on the candidate's side counts as not improved.
std::string FailureAwareFraction(const Comparison& c);

/// A condition's goal rate over its stored episodes, with the exact
/// (Clopper–Pearson) 95 % interval.
struct GoalRate {
  std::string condition;
  int goals = 0, episodes = 0;
  double rate = 0.0;              ///< goals / episodes (NaN with none)
  std::array<double, 2> ci95{};
};
GoalRate GoalRateOf(const Study& study, const std::string& condition);

/// Goal reached or not, candidate against reference, over the episodes both
/// have for one (context, repeat): the exact McNemar test on the discordant
/// pairs.
struct GoalComparison {
  GoalRate candidate, reference;
  int pairs = 0, only_candidate = 0, only_reference = 0;
  double mcnemar_p = 1.0;
};
GoalComparison CompareGoals(const Study& study, const std::string& candidate, const std::string& reference);
nlohmann::json GoalRateJson(const GoalRate& g);
nlohmann::json GoalComparisonJson(const GoalComparison& g);
/// One Markdown row per comparison: | candidate | reference | its goals |
/// the reference's | only candidate / only reference | McNemar p |.
std::string GoalRateRows(const std::vector<GoalComparison>& goals);
/// "goals/episodes (rate %, 95 % CI [lo, hi] %)".
std::string FormatGoalRate(const GoalRate& g);

/// "mean [lo, hi]" of a comparison's statistics, "—" with no context.
std::string FormatInterval(const PairedComparison& s);
/// "wilcoxon p | holm p | effect size" as three Markdown cells.
std::string FormatTests(const PairedComparison& s);

/// A PairedComparison's statistics as JSON, the keys every report uses:
/// n_contexts, mean_difference, ci95, sign_p, wilcoxon_p, holm_p,
/// effect_size (a non-finite number as null).
nlohmann::json PairedComparisonJson(const PairedComparison& s);

/// Every field of a comparison as JSON (the table1.json and compare JSON rows).
nlohmann::json ComparisonJson(const Comparison& c);

/// "excluded: 3 contexts (fall 1, timeout 0, failed 2)", or "" when none was.
std::string ExclusionNote(const Comparison& c);

/// The quantities `tracer report compare` compares when none are named.
inline const std::vector<std::string> kDefaultCompareQuantities = {
    "cbar_m", "cbar_s", "cbar_e", "completion_time_s", "attitude_rms_rad", "slip_m", "energy_J"};

/// Every candidate against one reference on every quantity.
struct CompareRequest {
  std::vector<std::string> candidates;
  std::string reference;
  std::vector<std::string> quantities;  ///< empty: kDefaultCompareQuantities
};
struct CompareReport {
  ExperimentSummary experiment;
  std::vector<std::string> contexts;
  double dt_decision_s = kDefaultDtDecision_s;
  std::vector<Comparison> rows;  ///< candidate-major, in the request's order
  std::vector<GoalComparison> goals;  ///< each candidate's goal rate against the reference's
  /// Set for a comparison across two experiments (JoinStudies): which
  /// contexts matched by content, by their names in each, and which did not.
  struct Join {
    std::string first, second;
    std::vector<std::pair<std::string, std::string>> matched;
    std::vector<std::string> only_first, only_second;
  };
  std::optional<Join> join;
};

/// Throws InputError naming the experiment's conditions when a candidate or
/// the reference is not one of them (or a candidate is the reference), and
/// for an unknown quantity.
CompareReport ComputeComparisons(const Study& study, const CompareRequest& request);

std::string RenderCompareMarkdown(const CompareReport& r);
std::string RenderCompareCsv(const CompareReport& r);
std::string RenderCompareJson(const CompareReport& r);

}  // namespace tracer::analysis

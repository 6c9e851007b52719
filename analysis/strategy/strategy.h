#pragma once
// Strategy authority over every component of Θ the Strategy commands: the
// paper's PCA (IV-E) extended from [v_x, ω_z, h_body] to the gait variables
// of Eq. (1) when the decisions carry them, and how often each component sits
// at its bound (a saturated Strategy cannot follow β further). The PCA is the
// pooled one of analysis/pca.h: per (context, anchor) mean actions, each
// component normalised to [−1, 1] over the gait action space's bounds
// (policy::ActionSpace::Gait, docs/training.md), every point about the grand
// mean.

#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/common/cells.h"
#include "analysis/common/inference.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

struct StrategyAuthority {
  ExperimentSummary experiment;
  /// Θ fields every anchor decision carries, in Θ's order (3 or 6).
  std::vector<std::string> components;
  std::vector<double> lower, upper;  ///< normalisation bounds of each component
  int n_points = 0;                  ///< (context, anchor) cells in the fit
  Eigen::VectorXd explained_ratio, pc1;
  /// 95 % cluster-bootstrap interval of PC1's share, contexts resampled
  /// whole (BootstrapPc1ShareCi95).
  std::array<double, 2> pc1_share_ci95{};
  /// d_i = mean over contexts of the normalised mean action under β^(i)
  /// minus under β_bal, for motion, stability and energy.
  std::map<std::string, Eigen::VectorXd> directions;
  /// Per objective and component: the per-context differences behind
  /// d_i(component) and their statistics (mean difference = d_i(component),
  /// cluster-bootstrap interval over contexts, Wilcoxon p, effect size),
  /// Holm-adjusted over every (objective, component) of the table.
  std::map<std::string, std::vector<PairedComparison>> direction_stats;
  double cos_m_s = 0, cos_m_e = 0, cos_s_e = 0;
  /// Per condition (spec order): decisions, mean commanded value of each
  /// component, and the share of decisions within 2 % of the component's
  /// range from either bound.
  struct ConditionUse {
    std::string condition;
    long n_decisions = 0;
    std::vector<double> mean, at_bound;
  };
  std::vector<ConditionUse> use;
  /// Like-for-like views of the same points: PC1's share and the
  /// participation ratio PR = 1 / Σ_k r_k² (r: explained ratios; PR = 1 when
  /// one direction holds everything, = dimension when all are equal) over
  /// every component or only [v_x, ω_z, h_body], the points centred on the
  /// grand mean ("pooled") or on each context's own mean ("per context":
  /// what remains is how β moves Θ within a context, not how contexts
  /// differ). Comparing studies or policies is fair only within one row.
  struct PcaView {
    std::string components;  ///< "all" or "v_x, ω_z, h_body"
    std::string centring;    ///< "pooled" or "per context"
    int dimension = 0;
    double pc1_share = 0.0, participation_ratio = 0.0;
  };
  std::vector<PcaView> views;
};

/// PR = 1 / Σ_k r_k² of explained ratios r that sum to 1.
double ParticipationRatio(const Eigen::VectorXd& explained_ratio);

/// A commanded value within 2 % of its range [lower, upper] from either
/// bound: where a bound, not β, sets the command (the at-bound share here
/// and the diagnosis's saturation rule).
bool AtBound(double value, double lower, double upper);

/// Reads analysis/strategy/sql/strategy_actions.sql. Throws InputError when no anchor
/// condition has a completed episode or fewer than two cells enter the fit.
StrategyAuthority ComputeStrategyAuthority(ResultStore& store, const Study& study);

std::string RenderStrategyMarkdown(const StrategyAuthority& s);
std::string RenderStrategyJson(const StrategyAuthority& s);

}  // namespace tracer::analysis

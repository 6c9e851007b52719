#pragma once
// Table I of the paper (IV-C, IV-D) computed from a result database. All
// inputs come from analysis/common/sql/context_condition_means.sql, run through the
// store, so every number can be reproduced in sqlite3.

#include <map>
#include <string>
#include <vector>

#include "analysis/common/cells.h"
#include "analysis/compare/compare.h"
#include "analysis/common/experiment.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

struct ObjectiveRow {
  std::string objective;      ///< motion | stability | energy
  std::string condition;      ///< the condition whose role is this objective's anchor
  std::string cost;           ///< cbar_m | cbar_s | cbar_e
  Comparison reward_side;     ///< C̄_i(β^(i)) < C̄_i(β_bal)
  int argmin_count = 0;       ///< contexts where β^(i) gives the lowest C̄_i of the four anchors
  int argmin_n = 0;
  /// Table I physical outcomes for this objective: only contexts where every
  /// episode of both sides reached the goal (see compare.h).
  std::vector<Comparison> physical;
};

/// A baseline the policy is reported against: a condition without a role
/// (e.g. a steered constant command), compared with each anchor on goals and
/// with each objective's anchor on its own cost.
struct BaselineRow {
  std::string condition;
  std::vector<GoalComparison> goals;  ///< Balanced, motion, stability, energy vs this baseline
  std::vector<Comparison> costs;      ///< C̄_i(β^(i)) vs the baseline's C̄_i; Holm over these three
};

struct Table1 {
  std::string experiment;                    ///< its name
  std::int64_t experiment_id = 0;
  std::vector<std::string> contexts;
  CellMap cells;                             ///< [context][condition]
  std::string fixed, balanced;               ///< the conditions with those roles
  /// The bounds the Balanced condition's Strategy commands Θ within, by
  /// component (empty when unknown): the PCA normalises by them.
  std::map<std::string, std::array<double, 2>> theta_bounds;
  std::vector<ObjectiveRow> rows;            ///< motion, stability, energy
  std::vector<Comparison> balanced_vs_fixed; ///< on cbar_m, cbar_s, cbar_e
  /// Goal rates: each anchor against Balanced, then Balanced against Fixed.
  std::vector<GoalComparison> goals;
  /// Every condition without a role, in spec order (none: the paper's five).
  std::vector<BaselineRow> baselines;
  std::vector<std::string> missing;          ///< "context/condition" cells with no completed episode
};

/// Computes Table I of the selected experiment: the conditions are found by
/// role (fixed, balanced, the three objective anchors), whatever their
/// names. Throws InputError when the selection is not one experiment, it has
/// no finished episode, or a role is absent.
Table1 ComputeTable1(ResultStore& store, const ExperimentSelector& selector);
Table1 ComputeTable1(const Study& study);
/// The experiment, contexts, cells and missing list of a Table1, without the
/// counts: for an experiment without the Table I conditions.
Table1 Table1Cells(const Study& study);

/// Renderings. Markdown is also what the terminal shows.
std::string RenderTable1Markdown(const Table1& t);
std::string RenderTable1Csv(const Table1& t);
std::string RenderTable1Json(const Table1& t);

}  // namespace tracer::analysis

#pragma once
// Table I of the paper (IV-C, IV-D) computed from a result database. All
// inputs come from analysis/sql/context_condition_means.sql, run through the
// store, so every number can be reproduced in sqlite3.

#include <map>
#include <string>
#include <vector>

#include "analysis/cells.h"
#include "analysis/experiment.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// Names the Table I spec must use for its five conditions.
inline const std::vector<std::string> kAnchorConditions = {"balanced", "motion", "stability", "energy"};
inline const char* kFixedCondition = "fixed";

/// A paired comparison over contexts: how often `candidate` is lower than
/// `reference`, ties dropped, with the exact two-sided sign test.
struct Comparison {
  std::string candidate, reference, quantity;
  double tie_band = 0.0;  ///< |difference| below this is a tie (0: only exact equality)
  int better = 0, worse = 0, ties = 0, n_contexts = 0;
  double p_value = 1.0;   ///< over the better + worse non-tied contexts
  std::vector<std::string> better_contexts;
};

struct ObjectiveRow {
  std::string objective;      ///< motion | stability | energy
  std::string cost;           ///< cbar_m | cbar_s | cbar_e
  Comparison reward_side;     ///< C̄_i(β^(i)) < C̄_i(β_bal)
  int argmin_count = 0;       ///< contexts where β^(i) gives the lowest C̄_i of the four anchors
  int argmin_n = 0;
  std::vector<Comparison> physical;  ///< Table I physical outcomes for this objective
};

struct Table1 {
  std::string experiment;                    ///< its name
  std::int64_t experiment_id = 0;
  std::vector<std::string> contexts;
  CellMap cells;                             ///< [context][condition]
  std::vector<ObjectiveRow> rows;            ///< motion, stability, energy
  std::vector<Comparison> balanced_vs_fixed; ///< on cbar_m, cbar_s, cbar_e
  std::vector<std::string> missing;          ///< "context/condition" cells with no completed episode
};

/// Computes Table I of the selected experiment. Throws InputError when the
/// selection is not one experiment, it has no finished episode, or a
/// required condition is absent.
Table1 ComputeTable1(ResultStore& store, const ExperimentSelector& selector);
Table1 ComputeTable1(const Study& study);

/// A paired comparison of `quantity` (a CellMeans field name) over
/// `contexts`; the tie band is one decision step for completion time, 0
/// otherwise.
Comparison Compare(const Study& study, const std::string& candidate, const std::string& reference,
                   const std::string& quantity);

/// "better/n_contexts" of a comparison.
std::string Fraction(const Comparison& c);

/// Renderings. Markdown is also what the terminal shows.
std::string RenderTable1Markdown(const Table1& t);
std::string RenderTable1Csv(const Table1& t);
std::string RenderTable1Json(const Table1& t);

}  // namespace tracer::analysis

#pragma once
// The per-(context, condition) cells every count of the report compares,
// read from analysis/common/sql/context_condition_means.sql, and the quantities a
// cell holds: one table of names, labels and sides, so every rendering and
// every comparison reads a quantity the same way.

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/common/constants.h"
#include "analysis/common/experiment.h"
#include "core/records/role.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// One (context, condition) cell: means over repeats of episode values
/// (analysis/common/sql/context_condition_means.sql). NaN where no episode
/// contributes.
struct CellMeans {
  int n_episodes = 0;  ///< completed episodes (status 'done'): the reward side's
  int n_goal = 0, n_fall = 0, n_timeout = 0;  ///< completed episodes by outcome
  int n_failed = 0;    ///< every other stored episode (a layer failed, wall-clock budget)
  /// Reward side: means over the completed episodes of their rollout means
  /// C̄_i; posture and traction are the two parts of C_S.
  double cbar_m = 0, cbar_s = 0, cbar_e = 0, cbar_posture = 0, cbar_traction = 0;
  /// Physical outcomes: means over the episodes that reached the goal.
  double completion_time_s = 0, roll_rms_rad = 0, pitch_rms_rad = 0, attitude_rms_rad = 0, slip_m = 0,
         energy_J = 0;
  Eigen::Vector3d mean_action = Eigen::Vector3d::Zero();  ///< [v_x, ω_z, h_body] over completed episodes

  int n_stored() const { return n_goal + n_fall + n_timeout + n_failed; }
  /// Every stored episode reached the goal: the cell's physical outcomes
  /// can be compared.
  bool AllReachedGoal() const { return n_goal > 0 && n_goal == n_stored(); }
};

/// [context][condition].
using CellMap = std::map<std::string, std::map<std::string, CellMeans>>;

/// A quantity a cell holds.
struct Quantity {
  /// Reward side: over every completed episode. Physical: over episodes that
  /// reached the goal, compared only where both sides always did.
  enum class Side { kReward, kPhysical };
  std::string_view name;       ///< the cell's column, e.g. "cbar_m", "energy_J"
  Side side;
  double CellMeans::*member;
  std::string_view label;      ///< reader's name without subscript, e.g. "C̄", "episode energy"
  std::string_view subscript;  ///< e.g. "M"; empty for none
  /// Completion times differing by less than one decision step are ties;
  /// every other quantity ties only when equal.
  bool ties_within_decision_step = false;
  int decimals = 4;  ///< in tables
};

/// Every quantity, in the order cells.csv lists them.
const std::vector<Quantity>& Quantities();

/// "2 goal, 1 fall": the cell's stored episodes by outcome ("failed": not
/// completed).
std::string OutcomeSummary(const CellMeans& cell);

/// Whether simplex weights (η or β) are the Balanced (1/3, 1/3, 1/3),
/// within 1e-6 (a spec writes the thirds to 16 digits).
bool IsBalanced(const std::array<double, 3>& w);

/// The quantity of that name; throws InputError naming the known ones.
const Quantity& FindQuantity(std::string_view name);

/// The cell's value of `quantity`; throws InputError for an unknown name.
double QuantityValue(const CellMeans& cell, std::string_view quantity);

/// The reader's name of a quantity ("completion time", "C̄_M", ...), shared by
/// every rendering; the letter of C̄_i is written between `subscript_open` and
/// `subscript_close` (markdown "_" "", SVG "_{" "}", HTML "<sub>" "</sub>").
/// An unknown quantity is returned as it is.
std::string QuantityLabel(const std::string& quantity, const std::string& subscript_open = "_",
                          const std::string& subscript_close = "");

/// Means per cell from SQL.
CellMap LoadCellMeans(ResultStore& store, std::int64_t experiment_id);

/// The cell of (context, condition) when it has a completed episode, else
/// null: what every reward-side number, the PCA and the figures read.
const CellMeans* FindCell(const CellMap& cells, const std::string& context, const std::string& condition);
/// The cell of (context, condition) when any episode of it is stored.
const CellMeans* FindStoredCell(const CellMap& cells, const std::string& context, const std::string& condition);

/// What every comparison of one experiment reads: its contexts and
/// conditions in spec order, what each condition stands for, the cells, and
/// the decision interval (the completion-time tie band).
struct Study {
  ExperimentSummary experiment;
  std::vector<std::string> contexts, conditions;
  std::map<std::string, std::string> context_json;  ///< context.spec_json by context
  std::map<std::string, Role> role_of;               ///< by condition (kNone when it has none)
  std::map<std::string, std::array<double, 3>> eta;  ///< η by condition
  /// The bounds each condition's Strategy commands Θ within, by condition
  /// and component (empty when the Strategy could not say).
  std::map<std::string, std::map<std::string, std::array<double, 2>>> theta_bounds;
  CellMap cells;
  /// Whether each stored episode reached the goal, by condition, then
  /// (context, repeat): the goal rates and their paired comparisons.
  std::map<std::string, std::map<std::pair<std::string, int>, bool>> reached;
  double dt_decision_s = kDefaultDtDecision_s;

  /// The condition with `role`, or nullptr when none has it.
  const std::string* ConditionWith(Role role) const;
  /// ConditionWith, or InputError "experiment 'x' has no condition with role
  /// 'balanced' (set "role" in the spec's conditions): <why it is needed>".
  const std::string& RequireRole(Role role, const std::string& needed_for) const;
  /// The condition's role (kNone when it has none or is unknown).
  Role RoleOf(const std::string& condition) const;
  /// The bounds `condition`'s Strategy commands `component` of Θ within
  /// (stored with the condition), else the range every Execution accepts.
  std::array<double, 2> BoundsOf(const std::string& condition, const std::string& component) const;
};

/// Loads the study of `experiment`. Throws InputError when it has no
/// finished (status 'done') episode: there is nothing to report.
Study LoadStudy(ResultStore& store, const ExperimentSummary& experiment);

}  // namespace tracer::analysis

#pragma once
// Table I of the paper (IV-C, IV-D) computed from a result database. All
// inputs come from analysis/sql/context_condition_means.sql, run through the
// store, so every number can be reproduced in sqlite3.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// Names the Table I spec must use for its five conditions.
inline const std::vector<std::string> kAnchorConditions = {"balanced", "motion", "stability", "energy"};
inline const char* kFixedCondition = "fixed";

/// One (context, condition) cell: means over repeats of episode values.
struct CellMeans {
  int n_episodes = 0;
  double cbar_m = 0, cbar_s = 0, cbar_e = 0;
  double completion_time_s = 0, roll_rms_rad = 0, pitch_rms_rad = 0, energy_J = 0;
  Eigen::Vector3d mean_action = Eigen::Vector3d::Zero();  ///< [v_x, ω_z, h_body]
};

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
  std::string experiment;
  std::vector<std::string> contexts;
  std::map<std::string, std::map<std::string, CellMeans>> cells;  ///< [context][condition]
  std::vector<ObjectiveRow> rows;            ///< motion, stability, energy
  std::vector<Comparison> balanced_vs_fixed; ///< on cbar_m, cbar_s, cbar_e
  std::vector<std::string> missing;          ///< "context/condition" cells with no completed episode
};

/// The most recent experiment's name when `experiment` is empty. Throws
/// InputError if the database has no experiment of that name.
std::string ResolveExperiment(ResultStore& store, const std::string& experiment);

/// Means per cell from SQL.
std::map<std::string, std::map<std::string, CellMeans>> LoadCellMeans(ResultStore& store,
                                                                       const std::string& experiment);

/// Computes Table I. Throws InputError when a required condition is absent.
Table1 ComputeTable1(ResultStore& store, const std::string& experiment);

/// A paired comparison of `quantity` (a CellMeans field name) over contexts.
Comparison Compare(const Table1& t, const std::string& candidate, const std::string& reference,
                   const std::string& quantity, double tie_band);

/// The reader's name of a quantity ("completion time", "C̄_M", ...), shared by
/// every rendering; the letter of C̄_i is written between `subscript_open` and
/// `subscript_close` (markdown "_" "", SVG "_{" "}", HTML "<sub>" "</sub>").
/// An unknown quantity is returned as it is.
std::string QuantityLabel(const std::string& quantity, const std::string& subscript_open = "_",
                          const std::string& subscript_close = "");

/// "better/n_contexts" of a comparison.
std::string Fraction(const Comparison& c);

/// Renderings. Markdown is also what the terminal shows.
std::string RenderTable1Markdown(const Table1& t);
std::string RenderTable1Csv(const Table1& t);
std::string RenderTable1Json(const Table1& t);

/// PCA of the mean normalised actions (paper IV-E).
struct ActionBounds {
  Eigen::Vector3d lower{0.0, -0.5, 0.22};   ///< [v_x, ω_z, h_body] documented policy bounds
  Eigen::Vector3d upper{0.5, 0.5, 0.32};
};
struct PcaReport {
  std::vector<std::string> conditions;      ///< which conditions entered the PCA
  int n_points = 0;
  Eigen::Vector3d explained_ratio = Eigen::Vector3d::Zero();
  Eigen::Vector3d pc1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d components = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  /// Objective-induced directions d_i = mean over contexts of
  /// (normalised mean action under β^(i) − under β_bal), and their cosines.
  std::map<std::string, Eigen::Vector3d> directions;
  double cos_m_s = 0, cos_m_e = 0, cos_s_e = 0;
  /// Per (context, condition) normalised mean action and its PC scores.
  struct Point { std::string context, condition; Eigen::Vector3d action, scores; };
  std::vector<Point> points;
};
/// Normalises each action component to [−1, 1] over `bounds`.
Eigen::Vector3d NormalizeAction(const Eigen::Vector3d& a, const ActionBounds& bounds);
PcaReport ComputePca(const Table1& t, const ActionBounds& bounds = {});
std::string RenderPcaMarkdown(const PcaReport& p);
std::string RenderPcaJson(const PcaReport& p);

}  // namespace tracer::analysis

#pragma once
// `tracer report all`: one self-contained offline HTML page (inline CSS and
// SVG, no scripts, fonts or styles from anywhere else) plus the Markdown,
// CSV, JSON and SVG files behind it. Everything is read from the database
// through ResultStore::Query, with the SQL in analysis/*/sql/, and the numbers
// come from ComputeTable1 / ComputePcaAnalysis / ComputeComparisons /
// ComputeCapability, so the page, the other `tracer report` commands and
// sqlite3 agree.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/capability/capability.h"
#include "analysis/common/palette.h"
#include "analysis/interaction/interaction.h"
#include "analysis/compare/compare.h"
#include "analysis/diagnose/diagnose.h"
#include "analysis/pca/pca.h"
#include "analysis/strategy/strategy.h"
#include "analysis/table1/table1.h"
#include "core/model/terrain.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// One episode's base path in the world frame W, from
/// analysis/report/sql/trajectories.sql (the `decision` rows' base_x_m, base_y_m:
/// the pose at the end of each decision).
struct Trajectory {
  std::string context, condition, outcome;
  std::int64_t episode_id = 0;
  int repeat_index = 0;
  std::vector<double> t_s;                 ///< start time of each decision
  std::vector<Eigen::Vector2d> p_W_base_m; ///< base (x, y) at the end of each decision
};

/// Start and goal of the point-goal task (the `param` rows with scope `task`).
struct TaskGeometry {
  /// The episode loop resets the base to the world origin
  /// (core/trial/episode.cc), so every path starts here.
  Eigen::Vector2d p_W_start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_W_goal_m = Eigen::Vector2d(3.0, 0.0);
  double success_radius_m = 0.25;
};

/// A replay page of one episode (analysis/replay/replay_episode.h) the
/// report links.
struct ReplayLink {
  std::string condition, context, outcome;
  std::int64_t episode_id = 0;
  std::filesystem::path page;  ///< relative to the report folder: replay/<condition>_<context>/index.html
  std::string missing;         ///< non-empty: no page was written, and why
};

/// Everything the report shows, loaded once from the database.
struct ReportData {
  ExperimentSummary meta;                ///< the experiment, shown at the top of the page
  /// Without the Table I conditions, only its cells, contexts and missing
  /// list, and table1_note says why.
  Table1 table1;
  std::string table1_note;
  /// Every objective against Balanced on kDefaultCompareQuantities (absent
  /// without the Table I conditions).
  std::optional<CompareReport> outcomes;
  std::optional<PcaAnalysis> pca;        ///< absent when it cannot be computed (see pca_note)
  std::string pca_note;
  CapabilityReport capability;
  /// When some condition's Interaction layer predicts the response.
  std::optional<InteractionReport> interaction;
  /// When the anchors' Strategy commands gait components (analysis/strategy.h).
  std::optional<StrategyAuthority> strategy;
  /// Where a preference is lost, when a `balanced` condition and a condition
  /// with another preference exist (analysis/diagnose.h).
  std::optional<Diagnosis> diagnosis;
  /// Replay pages written beside the report, or why there are none.
  std::vector<ReplayLink> replays;
  std::string replays_note;
  std::vector<std::string> conditions;   ///< every condition, in spec order
  ConditionPalette palette;              ///< how each condition is drawn (by its role)
  std::map<std::string, std::vector<Trajectory>> trajectories;  ///< by context
  std::map<std::string, TerrainContext> context_specs;          ///< by context, parsed from context.spec_json
  std::map<std::string, TerrainMap> terrains;                   ///< by context, TerrainMap::FromContext
  std::map<std::string, std::string> terrain_notes;             ///< by context, when a map could not be rebuilt
  TaskGeometry task;
};

/// Loads the report of the selected experiment. Throws InputError like
/// ComputeTable1 (no single experiment selected, no finished episode,
/// missing condition).
ReportData LoadReportData(ResultStore& store, const ExperimentSelector& selector);

/// The per-context cells behind every count: one CSV row per
/// (context, condition) with the episode counts by outcome, every quantity
/// of Quantities() and the mean action.
std::string RenderCellsCsv(const Table1& t);

/// One figure: its id (also the SVG root id), file name, heading, caption
/// and the SVG document.
struct Figure {
  std::string id, file, title, caption, svg;
};

/// (a) Table I as grouped bars; (b) the PCA scatter, pooled and (when it
/// exists) centred per context (a and b only with the Table I conditions); (c) per-context C̄ bars; the capability
/// figure when the experiment is a sweep (CapabilityReport::IsSweep);
/// (d) one trajectory plot per context, in context order.
std::vector<Figure> BuildFigures(const ReportData& data);

/// Success rate and C̄_M, C̄_S, C̄_E against difficulty: one row of panels per
/// family, one line per condition.
Figure BuildCapabilityFigure(const CapabilityReport& report);

/// The HTML page; `database_label` names the database in the header.
std::string RenderReportHtml(const ReportData& data, const std::vector<Figure>& figures,
                             const std::string& database_label);

/// A self-contained page with the capability section alone.
std::string RenderCapabilityHtml(const CapabilityReport& report, const std::string& database_label);

/// Writes report.html, table1.md, table1.csv, table1.json and compare.md
/// (every objective vs Balanced; these four with the Table I conditions),
/// cells.csv, pca.md, pca.json (when the PCA exists), capability.md,
/// capability.json and every figure's SVG into `out_dir` (created). Returns
/// the files written, report.html first.
std::vector<std::filesystem::path> WriteReport(const ReportData& data, const std::filesystem::path& out_dir,
                                               const std::string& database_label);

/// Default output folder: results/report_<experiment>.
std::filesystem::path DefaultReportDir(const std::string& experiment);

}  // namespace tracer::analysis

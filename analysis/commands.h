#pragma once
// The `tracer report` subcommands as library calls: each takes the open
// database, the experiment selector and its options, and returns what the
// command prints (or writes with --out), so the CLI only parses and prints.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/compare/compare.h"
#include "analysis/common/experiment.h"
#include "analysis/report/report.h"

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

/// A command's output: the file it is written to with --out, and its text.
struct ReportText {
  std::string file_name, text;
};

/// `tracer report table1`: format md | csv | json | html (html: the page of
/// `report all`, labelled with `database_label`).
ReportText Table1Report(ResultStore& store, const ExperimentSelector& selector, const std::string& format,
                        const std::string& database_label);

/// `tracer report pca`: format md | json.
ReportText PcaReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format);

/// `tracer report compare`: every candidate against the reference on each
/// quantity; format md | csv | json.
/// With `against`, the candidates come from the selected experiment and the
/// reference from `against`'s (in the same or another database), over the
/// contexts the two share by content (analysis/compare/join.h).
struct CompareAgainst {
  ResultStore* store = nullptr;
  ExperimentSelector selector;
};
ReportText CompareReportText(ResultStore& store, const ExperimentSelector& selector, const CompareRequest& request,
                             const std::string& format, const std::optional<CompareAgainst>& against = std::nullopt);

/// `tracer report capability`: format md | json | html | svg.
ReportText CapabilityReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format,
                                const std::string& database_label);

/// `tracer report interaction`: format md | json | svg (the boundary figure).
ReportText InteractionReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format);

/// `tracer report strategy`: PCA over every commanded component of Θ and
/// the components' use per condition; format md | json.
ReportText StrategyReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format);

/// `tracer report diagnose`: where each lost preference belongs; format md |
/// json | html.
/// The rule list's labels on the injected-fault cases of an interventional
/// diagnosis's JSON (`labels`), under the shipped thresholds and, with
/// `choose`, the best of a grid (docs/analysis.md, "Where a preference is lost").
ReportText RuleThresholdsReportText(ResultStore& store, const ExperimentSelector& selector,
                                    const std::string& labels, bool choose);
ReportText DiagnoseReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format,
                              const std::string& database_label);

/// `tracer report calibration`: outcomes against Balanced and regret against
/// the oracle of the calibration sweep in `oracle_db`; format md | json.
ReportText CalibrationReportText(ResultStore& store, const ExperimentSelector& selector,
                                 const std::filesystem::path& oracle_db, const std::string& format);

/// `tracer report calibration-sweep`: the calibrated Objective and every
/// baseline on a fresh calibration sweep (analysis/calibration/sweep_evaluation.h).
ReportText CalibrationSweepReportText(const std::filesystem::path& test_db, const std::filesystem::path& fit_spec,
                                      const std::string& format);

/// `tracer report all`: writes the page and every file behind it into
/// `out_dir` (empty: DefaultReportDir of the experiment's name).
struct WrittenReport {
  std::filesystem::path dir;
  std::vector<std::filesystem::path> files;  ///< report.html first
};
WrittenReport WriteFullReport(ResultStore& store, const ExperimentSelector& selector,
                              const std::filesystem::path& out_dir, const std::string& database_label,
                              const std::vector<ReplayLink>& replays = {}, const std::string& replays_note = "");

}  // namespace tracer::analysis

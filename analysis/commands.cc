#include "analysis/commands.h"

#include <algorithm>

#include <fmt/core.h>

#include "analysis/calibration/calibration.h"
#include "analysis/calibration/sweep_evaluation.h"
#include "analysis/capability/capability.h"
#include "analysis/compare/join.h"
#include "analysis/diagnose/diagnose.h"
#include "analysis/diagnose/rule_thresholds.h"
#include "analysis/common/html_kit.h"
#include "analysis/interaction/interaction.h"
#include "analysis/pca/pca.h"
#include "analysis/report/report.h"
#include "analysis/strategy/strategy.h"
#include "analysis/table1/table1.h"
#include "core/common/error.h"

namespace tracer::analysis {

ReportText Table1Report(ResultStore& store, const ExperimentSelector& selector, const std::string& format,
                        const std::string& database_label) {
  if (format == "html") {
    // The self-contained page of `report all` (Table I with its figures).
    const ReportData data = LoadReportData(store, selector);
    if (!data.table1_note.empty()) throw InputError(data.table1_note);
    return {"table1.html", RenderReportHtml(data, BuildFigures(data), database_label)};
  }
  const Table1 t = ComputeTable1(store, selector);
  if (format == "csv") return {"table1.csv", RenderTable1Csv(t)};
  if (format == "json") return {"table1.json", RenderTable1Json(t) + "\n"};
  return {"table1.md", RenderTable1Markdown(t)};
}

ReportText PcaReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format) {
  const PcaAnalysis p = ComputePcaAnalysis(ComputeTable1(store, selector));
  if (format == "json") return {"pca.json", RenderPcaJson(p) + "\n"};
  return {"pca.md", RenderPcaMarkdown(p)};
}

ReportText CompareReportText(ResultStore& store, const ExperimentSelector& selector, const CompareRequest& request,
                             const std::string& format, const std::optional<CompareAgainst>& against) {
  const Study first = LoadStudy(store, SelectExperiment(store, selector));
  CompareReport r;
  if (against) {
    const Study second = LoadStudy(*against->store, SelectExperiment(*against->store, against->selector));
    const JoinedStudy joined = JoinStudies(first, second);
    CompareRequest across = request;
    across.reference = joined.second_prefix + request.reference;
    for (const std::string& k : request.candidates)
      if (std::find(first.conditions.begin(), first.conditions.end(), k) == first.conditions.end())
        throw InputError(fmt::format("experiment '{}' (the candidates' side) has no condition named '{}'",
                                     first.experiment.name, k));
    if (std::find(second.conditions.begin(), second.conditions.end(), request.reference) == second.conditions.end())
      throw InputError(fmt::format("experiment '{}' (the reference's side) has no condition named '{}'",
                                   second.experiment.name, request.reference));
    r = ComputeComparisons(joined.study, across);
    r.join = CompareReport::Join{first.experiment.name, second.experiment.name, joined.matched, joined.only_first,
                                 joined.only_second};
  } else {
    r = ComputeComparisons(first, request);
  }
  if (format == "csv") return {"compare.csv", RenderCompareCsv(r)};
  if (format == "json") return {"compare.json", RenderCompareJson(r) + "\n"};
  return {"compare.md", RenderCompareMarkdown(r)};
}

ReportText CapabilityReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format,
                                const std::string& database_label) {
  const CapabilityReport r = ComputeCapability(LoadStudy(store, SelectExperiment(store, selector)));
  if (format == "json") return {"capability.json", RenderCapabilityJson(r) + "\n"};
  if (format == "html") return {"capability.html", RenderCapabilityHtml(r, database_label)};
  if (format == "svg")
    return {"fig_capability.svg", "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + BuildCapabilityFigure(r).svg};
  return {"capability.md", RenderCapabilityMarkdown(r)};
}

ReportText InteractionReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format) {
  const InteractionReport r = ComputeInteraction(store, LoadStudy(store, SelectExperiment(store, selector)));
  if (format == "json") return {"interaction.json", RenderInteractionJson(r) + "\n"};
  if (format == "svg") return {"fig_interaction_boundaries.svg", RenderBoundaryFigure(r)};
  return {"interaction.md", RenderInteractionMarkdown(r)};
}

ReportText StrategyReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format) {
  const StrategyAuthority s = ComputeStrategyAuthority(store, LoadStudy(store, SelectExperiment(store, selector)));
  if (format == "json") return {"strategy.json", RenderStrategyJson(s) + "\n"};
  return {"strategy.md", RenderStrategyMarkdown(s)};
}

ReportText RuleThresholdsReportText(ResultStore& store, const ExperimentSelector& selector,
                                    const std::string& labels, bool choose) {
  const std::vector<LabelledCase> cases = ReadLabelledCases(labels);
  const Study study = LoadStudy(store, SelectExperiment(store, selector));
  const auto has = [](const std::vector<std::string>& names, const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  for (const LabelledCase& c : cases)
    if (!has(study.conditions, c.condition) || !has(study.contexts, c.context))
      throw InputError(fmt::format("{}: labels case ({}, {}), which experiment '{}' does not have: the labels "
                                   "must be `tracer diagnose --format json` of this fault study",
                                   labels, c.condition, c.context, study.experiment.name));
  const Diagnosis evidence = ComputeDiagnosis(store, study);
  std::string o = "# The rule list on cases of a known layer: " + evidence.experiment.name + "\n\n";
  o += fmt::format("{} cases from {} (injected faults that lost a preference their healthy counterpart kept).\n\n",
                   cases.size(), labels);
  o += RenderRuleListScore(ScoreRuleList(evidence, cases, {}), "Shipped thresholds") + "\n";
  if (choose) {
    const std::vector<RuleListScore> all = ChooseRuleThresholds(evidence, cases);
    o += fmt::format("Grid of {} threshold sets (analysis/diagnose/rule_thresholds.h), best first:\n\n", all.size());
    o += RenderRuleListScore(all.front(), "Best") + "\n";
    int ties = 0;
    for (const RuleListScore& s : all) ties += s.correct == all.front().correct;
    o += fmt::format("{} of the {} sets reach {} correct; the best also has the highest lowest per-layer share, "
                     "then the fewest thresholds changed from the shipped ones.\n",
                     ties, all.size(), all.front().correct);
  }
  return {"diagnose_thresholds.md", o};
}

ReportText DiagnoseReportText(ResultStore& store, const ExperimentSelector& selector, const std::string& format,
                              const std::string& database_label) {
  const Diagnosis d = ComputeDiagnosis(store, LoadStudy(store, SelectExperiment(store, selector)));
  if (format == "json") return {"diagnose.json", RenderDiagnosisJson(d) + "\n"};
  if (format == "html") {
    std::string o = html::PageStart("TRACER diagnosis: " + d.experiment.name);
    html::DiagnoseSection(o, d);
    return {"diagnose.html", o + html::PageEnd(d.experiment.tracer_version, database_label)};
  }
  return {"diagnose.md", RenderDiagnosisMarkdown(d)};
}

ReportText CalibrationReportText(ResultStore& store, const ExperimentSelector& selector,
                                 const std::filesystem::path& oracle_db, const std::string& format) {
  const CalibrationReport r =
      ComputeCalibrationReport(store, LoadStudy(store, SelectExperiment(store, selector)), oracle_db);
  if (format == "json") return {"calibration.json", RenderCalibrationJson(r) + "\n"};
  return {"calibration.md", RenderCalibrationMarkdown(r)};
}

ReportText CalibrationSweepReportText(const std::filesystem::path& test_db, const std::filesystem::path& fit_spec,
                                      const std::string& format) {
  const SweepEvaluation e = EvaluateOnSweep(test_db, fit_spec);
  if (format == "json") return {"calibration_sweep.json", RenderSweepEvaluationJson(e) + "\n"};
  return {"calibration_sweep.md", RenderSweepEvaluationMarkdown(e)};
}

WrittenReport WriteFullReport(ResultStore& store, const ExperimentSelector& selector,
                              const std::filesystem::path& out_dir, const std::string& database_label,
                              const std::vector<ReplayLink>& replays, const std::string& replays_note) {
  ReportData data = LoadReportData(store, selector);
  data.replays = replays;
  data.replays_note = replays_note;
  WrittenReport w;
  w.dir = out_dir.empty() ? DefaultReportDir(data.meta.name) : out_dir;
  w.files = WriteReport(data, w.dir, database_label);
  return w;
}

}  // namespace tracer::analysis

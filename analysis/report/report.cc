// `tracer report all`: the files behind the page, written into one folder.

#include "analysis/report/report.h"

#include <fmt/core.h>

#include <cmath>
#include <fstream>

#include "analysis/common/svg.h"
#include "analysis/common/text.h"
#include "core/common/error.h"
#include "core/common/output_file.h"

namespace tracer::analysis {

std::string RenderCellsCsv(const Table1& t) {
  std::string out = "context,condition,n_episodes,n_goal,n_fall,n_timeout,n_failed";
  for (const Quantity& q : Quantities()) out += "," + std::string(q.name);
  out += ",mean_v_x_mps,mean_omega_z_radps,mean_body_height_m\n";
  for (const std::string& ctx : t.contexts) {
    const auto it = t.cells.find(ctx);
    if (it == t.cells.end()) continue;
    for (const auto& [k, c] : it->second) {
      out += fmt::format("{},{},{},{},{},{},{}", CsvField(ctx), CsvField(k), c.n_episodes, c.n_goal, c.n_fall,
                         c.n_timeout, c.n_failed);
      for (const Quantity& q : Quantities()) out += "," + CsvNumber(c.*(q.member));
      for (int i = 0; i < 3; ++i) out += "," + CsvNumber(c.mean_action(i));
      out += "\n";
    }
  }
  return out;
}

std::vector<std::filesystem::path> WriteReport(const ReportData& data, const std::filesystem::path& out_dir,
                                               const std::string& database_label) {
  std::vector<std::filesystem::path> written;
  auto put = [&](const std::string& name, const std::string& text) {
    WriteFileUnder(out_dir, name, text, "the report");
    written.push_back(out_dir / name);
  };
  const std::vector<Figure> figs = BuildFigures(data);
  put("report.html", RenderReportHtml(data, figs, database_label));
  if (data.table1_note.empty()) {
    put("table1.md", RenderTable1Markdown(data.table1));
    put("table1.csv", RenderTable1Csv(data.table1));
    put("table1.json", RenderTable1Json(data.table1) + "\n");
  }
  put("cells.csv", RenderCellsCsv(data.table1));
  if (data.outcomes) put("compare.md", RenderCompareMarkdown(*data.outcomes));
  if (data.pca) {
    put("pca.md", RenderPcaMarkdown(*data.pca));
    put("pca.json", RenderPcaJson(*data.pca) + "\n");
  }
  put("capability.md", RenderCapabilityMarkdown(data.capability));
  put("capability.json", RenderCapabilityJson(data.capability) + "\n");
  if (data.interaction) {
    put("interaction.md", RenderInteractionMarkdown(*data.interaction));
    put("interaction.json", RenderInteractionJson(*data.interaction) + "\n");
    put("fig_interaction_boundaries.svg", RenderBoundaryFigure(*data.interaction));
  }
  if (data.strategy) {
    put("strategy.md", RenderStrategyMarkdown(*data.strategy));
    put("strategy.json", RenderStrategyJson(*data.strategy) + "\n");
  }
  if (data.diagnosis) {
    put("diagnose.md", RenderDiagnosisMarkdown(*data.diagnosis));
    put("diagnose.json", RenderDiagnosisJson(*data.diagnosis) + "\n");
  }
  for (const Figure& f : figs) put(f.file, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + f.svg);
  return written;
}

std::filesystem::path DefaultReportDir(const std::string& experiment) {
  return std::filesystem::path("results") / ("report_" + svg::SafeId(experiment));
}

}  // namespace tracer::analysis

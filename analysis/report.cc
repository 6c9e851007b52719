// `tracer report all`: the files behind the page, written into one folder.

#include "analysis/report.h"

#include <fmt/core.h>

#include <cmath>
#include <fstream>

#include "analysis/svg.h"
#include "analysis/text.h"
#include "core/common/error.h"

namespace tracer::analysis {

std::string RenderCellsCsv(const Table1& t) {
  std::string out = "context,condition,n_episodes";
  for (const Quantity& q : Quantities()) out += "," + std::string(q.name);
  out += ",mean_v_x_mps,mean_omega_z_radps,mean_body_height_m\n";
  for (const std::string& ctx : t.contexts) {
    const auto it = t.cells.find(ctx);
    if (it == t.cells.end()) continue;
    for (const auto& [k, c] : it->second) {
      out += CsvField(ctx) + "," + CsvField(k) + "," + std::to_string(c.n_episodes);
      for (const Quantity& q : Quantities()) out += "," + CsvNumber(c.*(q.member));
      for (int i = 0; i < 3; ++i) out += "," + CsvNumber(c.mean_action(i));
      out += "\n";
    }
  }
  return out;
}

std::vector<std::filesystem::path> WriteReport(const ReportData& data, const std::filesystem::path& out_dir,
                                               const std::string& database_label) {
  std::filesystem::create_directories(out_dir);
  std::vector<std::filesystem::path> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const auto path = out_dir / name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw InputError("cannot write " + path.string());
    written.push_back(path);
  };
  const std::vector<Figure> figs = BuildFigures(data);
  put("report.html", RenderReportHtml(data, figs, database_label));
  put("table1.md", RenderTable1Markdown(data.table1));
  put("table1.csv", RenderTable1Csv(data.table1));
  put("table1.json", RenderTable1Json(data.table1) + "\n");
  put("cells.csv", RenderCellsCsv(data.table1));
  if (data.pca) {
    put("pca.md", RenderPcaMarkdown(*data.pca));
    put("pca.json", RenderPcaJson(*data.pca) + "\n");
  }
  for (const Figure& f : figs) put(f.file, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + f.svg);
  return written;
}

std::filesystem::path DefaultReportDir(const std::string& experiment) {
  return std::filesystem::path("results") / ("report_" + svg::SafeId(experiment));
}

}  // namespace tracer::analysis

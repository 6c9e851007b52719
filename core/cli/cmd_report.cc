#include <fmt/core.h>

#include <filesystem>
#include <fstream>

#include "analysis/report.h"
#include "analysis/pca.h"
#include "analysis/table1.h"
#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/store/result_store.h"

namespace tracer::cli {

namespace {

struct ReportArgs {
  std::string db, experiment, format = "md", out;
};

void Emit(const ReportArgs& a, const std::string& name, const std::string& text) {
  if (a.out.empty()) {
    fmt::print("{}", text);
    return;
  }
  std::filesystem::create_directories(a.out);
  const auto path = std::filesystem::path(a.out) / name;
  std::ofstream(path) << text;
  fmt::print("wrote {}\n", path.string());
}

void AddCommon(CLI::App* cmd, const std::shared_ptr<ReportArgs>& a, const std::vector<std::string>& formats) {
  cmd->add_option("--db", a->db, "Result database")->required();
  cmd->add_option("--experiment", a->experiment, "Experiment name (default: the most recent)");
  cmd->add_option("--format", a->format, "Output format")->check(CLI::IsMember(formats));
  cmd->add_option("--out", a->out, "Write files into this folder instead of printing");
}

}  // namespace

void AddReportCommand(CLI::App& app, Action& action) {
  auto* report = app.add_subcommand("report", "Regenerate the paper's analysis from a result database");
  report->require_subcommand(1);

  auto* t1 = report->add_subcommand("table1", "Table I: interface-level comparison, sign tests, per-context values");
  auto a = std::make_shared<ReportArgs>();
  AddCommon(t1, a, {"md", "html", "csv", "json"});
  t1->callback([&action, a] {
    action = [a]() -> int {
      auto store = ResultStore::Open(a->db, ResultStore::Access::kReadOnly);
      const analysis::Table1 t = analysis::ComputeTable1(*store, a->experiment);
      if (a->format == "html") {
        // The self-contained page of `report all` (Table I with its figures).
        const analysis::ReportData data = analysis::LoadReportData(*store, a->experiment);
        Emit(*a, "table1.html", analysis::RenderReportHtml(data, analysis::BuildFigures(data), a->db));
      } else if (a->format == "csv") Emit(*a, "table1.csv", analysis::RenderTable1Csv(t));
      else if (a->format == "json") Emit(*a, "table1.json", analysis::RenderTable1Json(t) + "\n");
      else Emit(*a, "table1.md", analysis::RenderTable1Markdown(t));
      return 0;
    };
  });

  auto* pca = report->add_subcommand("pca", "PCA of mean normalised actions and objective-direction cosines");
  auto b = std::make_shared<ReportArgs>();
  AddCommon(pca, b, {"md", "json"});
  pca->callback([&action, b] {
    action = [b]() -> int {
      auto store = ResultStore::Open(b->db, ResultStore::Access::kReadOnly);
      const analysis::Table1 t = analysis::ComputeTable1(*store, b->experiment);
      const analysis::PcaReport p = analysis::ComputePca(t);
      if (b->format == "json") Emit(*b, "pca.json", analysis::RenderPcaJson(p) + "\n");
      else Emit(*b, "pca.md", analysis::RenderPcaMarkdown(p));
      return 0;
    };
  });

  auto* all = report->add_subcommand(
      "all", "Everything: one self-contained offline HTML page with SVG figures, plus Markdown, CSV, JSON and SVG files");
  auto c = std::make_shared<ReportArgs>();
  all->add_option("--db", c->db, "Result database")->required();
  all->add_option("--experiment", c->experiment, "Experiment name (default: the most recent)");
  all->add_option("--out", c->out, "Output folder (default: results/report_<experiment>)");
  all->callback([&action, c] {
    action = [c]() -> int {
      auto store = ResultStore::Open(c->db, ResultStore::Access::kReadOnly);
      const analysis::ReportData data = analysis::LoadReportData(*store, c->experiment);
      const std::filesystem::path out =
          c->out.empty() ? analysis::DefaultReportDir(data.meta.name) : std::filesystem::path(c->out);
      const auto files = analysis::WriteReport(data, out, c->db);
      fmt::print("wrote {} files into {}/\n", files.size(), out.string());
      for (std::size_t i = 1; i < files.size(); ++i) fmt::print("  {}\n", files[i].filename().string());
      fmt::print("HTML report: {}\n", files.front().string());
      return 0;
    };
  });
}

}  // namespace tracer::cli

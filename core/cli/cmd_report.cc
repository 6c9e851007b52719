#include <fmt/core.h>

#include <filesystem>
#include <fstream>

#include "analysis/commands.h"
#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/store/result_store.h"

namespace tracer::cli {

namespace {

struct ReportArgs {
  std::string db, format = "md", out;
  analysis::ExperimentSelector selector;
};

void Emit(const ReportArgs& a, const analysis::ReportText& r) {
  if (a.out.empty()) {
    fmt::print("{}", r.text);
    return;
  }
  std::filesystem::create_directories(a.out);
  const auto path = std::filesystem::path(a.out) / r.file_name;
  std::ofstream out(path, std::ios::binary);
  out << r.text;
  out.close();
  if (!out) throw InputError("cannot write " + path.string());
  fmt::print("wrote {}\n", path.string());
}

void AddSelector(CLI::App* cmd, const std::shared_ptr<ReportArgs>& a) {
  cmd->add_option("--db", a->db, "Result database")->required();
  cmd->add_option_function<std::int64_t>(
      "--experiment-id", [a](std::int64_t id) { a->selector.id = id; },
      "Experiment id (`tracer db info` lists them; needed when the database holds several)");
  cmd->add_option("--spec-hash", a->selector.spec_hash_prefix, "Experiment whose spec hash starts with this prefix");
  cmd->add_option("--experiment", a->selector.name,
                  "Experiment name (refused, with a listing, when two experiments share it)");
}

void AddFormat(CLI::App* cmd, const std::shared_ptr<ReportArgs>& a, const std::vector<std::string>& formats) {
  cmd->add_option("--format", a->format, "Output format")->check(CLI::IsMember(formats));
  cmd->add_option("--out", a->out, "Write the file into this folder instead of printing");
}

std::unique_ptr<ResultStore> Open(const ReportArgs& a) {
  return ResultStore::Open(a.db, ResultStore::Access::kReadOnly);
}

}  // namespace

void AddReportCommand(CLI::App& app, Action& action) {
  auto* report = app.add_subcommand("report", "Regenerate the paper's analysis from a result database");
  report->require_subcommand(1);

  auto* t1 = report->add_subcommand("table1", "Table I: interface-level comparison, sign tests, per-context values");
  auto a = std::make_shared<ReportArgs>();
  AddSelector(t1, a);
  AddFormat(t1, a, {"md", "html", "csv", "json"});
  t1->callback([&action, a] {
    action = [a]() -> int {
      Emit(*a, analysis::Table1Report(*Open(*a), a->selector, a->format, a->db));
      return 0;
    };
  });

  auto* pca = report->add_subcommand("pca", "PCA of mean normalised actions and objective-direction cosines");
  auto b = std::make_shared<ReportArgs>();
  AddSelector(pca, b);
  AddFormat(pca, b, {"md", "json"});
  pca->callback([&action, b] {
    action = [b]() -> int {
      Emit(*b, analysis::PcaReportText(*Open(*b), b->selector, b->format));
      return 0;
    };
  });

  auto* st = report->add_subcommand("strategy", "PCA over every commanded component of Theta, and each one's use");
  auto g = std::make_shared<ReportArgs>();
  AddSelector(st, g);
  AddFormat(st, g, {"md", "json"});
  st->callback([&action, g] {
    action = [g]() -> int {
      Emit(*g, analysis::StrategyReportText(*Open(*g), g->selector, g->format));
      return 0;
    };
  });

  auto* cmp = report->add_subcommand(
      "compare", "Any conditions against a reference: better/worse/ties, excluded contexts, exact sign test");
  auto e = std::make_shared<ReportArgs>();
  auto request = std::make_shared<analysis::CompareRequest>();
  AddSelector(cmp, e);
  cmp->add_option("--candidates", request->candidates, "Candidate conditions, comma-separated")
      ->required()
      ->delimiter(',');
  cmp->add_option("--reference", request->reference, "Reference condition")->required();
  cmp->add_option("--quantities", request->quantities,
                  "Quantities, comma-separated (default: cbar_m,cbar_s,cbar_e,completion_time_s,attitude_rms_rad,"
                  "slip_m,energy_J)")
      ->delimiter(',');
  AddFormat(cmp, e, {"md", "csv", "json"});
  cmp->callback([&action, e, request] {
    action = [e, request]() -> int {
      Emit(*e, analysis::CompareReportText(*Open(*e), e->selector, *request, e->format));
      return 0;
    };
  });

  auto* cap = report->add_subcommand(
      "capability", "Success rate and C̄ against each terrain family's difficulty, per condition");
  auto f = std::make_shared<ReportArgs>();
  AddSelector(cap, f);
  AddFormat(cap, f, {"md", "json", "html", "svg"});
  cap->callback([&action, f] {
    action = [f]() -> int {
      Emit(*f, analysis::CapabilityReportText(*Open(*f), f->selector, f->format, f->db));
      return 0;
    };
  });

  auto* inter = report->add_subcommand(
      "interaction", "Response-prediction error per condition and context, around patch boundaries, probe of z");
  auto in = std::make_shared<ReportArgs>();
  AddSelector(inter, in);
  AddFormat(inter, in, {"md", "json", "svg"});
  inter->callback([&action, in] {
    action = [in]() -> int {
      Emit(*in, analysis::InteractionReportText(*Open(*in), in->selector, in->format));
      return 0;
    };
  });

  auto* all = report->add_subcommand(
      "all", "Everything: one self-contained offline HTML page with SVG figures, plus Markdown, CSV, JSON and SVG files");
  auto c = std::make_shared<ReportArgs>();
  AddSelector(all, c);
  all->add_option("--out", c->out, "Output folder (default: results/report_<experiment>)");
  all->callback([&action, c] {
    action = [c]() -> int {
      const analysis::WrittenReport w = analysis::WriteFullReport(*Open(*c), c->selector, c->out, c->db);
      fmt::print("wrote {} files into {}/\n", w.files.size(), w.dir.string());
      for (std::size_t i = 1; i < w.files.size(); ++i) fmt::print("  {}\n", w.files[i].filename().string());
      fmt::print("HTML report: {}\n", w.files.front().string());
      return 0;
    };
  });
}

}  // namespace tracer::cli

#include <fmt/core.h>

#include <filesystem>
#include <functional>

#include <unistd.h>

#include "analysis/commands.h"
#include "analysis/diagnose/interventional.h"
#include "analysis/replay/replay_episode.h"
#include "analysis/replay/replay_page.h"
#include "analysis/strategy/seed_spread.h"
#include "analysis/strategy/training_curves.h"
#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/common/output_file.h"
#include "core/plugin/registry.h"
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
  const auto path = std::filesystem::path(a.out) / r.file_name;
  CheckOutputFile(path, {"the report", {a.db}, {}});
  WriteFileUnder(a.out, r.file_name, r.text, "the report");
  fmt::print("wrote {}\n", path.string());
}

void AddSelector(CLI::App* cmd, const std::shared_ptr<ReportArgs>& a) {
  cmd->add_option("--db", a->db, "Result database")->required();
  cmd->add_option_function<std::int64_t>(
      "--experiment-id", [a](std::int64_t id) { a->selector.id = id; },
      "Experiment id (`tracer db info` lists them; needed when the database holds several)")
      ->check(kInteger64);
  cmd->add_option("--spec-hash", a->selector.spec_hash_prefix, "Experiment whose spec hash starts with this prefix");
  cmd->add_option("--experiment", a->selector.name,
                  "Experiment name (refused, with a listing, when two experiments share it)");
}

void AddFormat(CLI::App* cmd, const std::shared_ptr<ReportArgs>& a, const std::vector<std::string>& formats) {
  cmd->add_option("--format", a->format, "Output format")->check(CLI::IsMember(formats));
  cmd->add_option("--out", a->out, "Write the file into this folder instead of printing");
}

// The options every re-simulating command shares (replay, report all).
struct ReplayArgs {
  std::string spec;
  double budget_s = 1800.0;
  analysis::ReplayOptions Options() const {
    analysis::ReplayOptions o;
    if (!spec.empty()) o.spec = spec;
    o.episode_budget_s = budget_s;
    return o;
  }
};

void AddReplayOptions(CLI::App* cmd, const std::shared_ptr<ReplayArgs>& r) {
  cmd->add_option("--spec", r->spec, "The experiment's spec, when not where the run found it");
  cmd->add_option("--episode-budget-s", r->budget_s, "Wall-clock limit of each re-simulated episode (the watchdog)")
      ->check(CLI::PositiveNumber);
}

std::unique_ptr<ResultStore> Open(const ReportArgs& a) {
  return ResultStore::Open(a.db, ResultStore::Access::kReadOnly);
}

// A report subcommand of the usual shape: the experiment selector, --format
// and --out, and a library call that returns the text.
using ReportFn = std::function<analysis::ReportText(ResultStore&, const ReportArgs&)>;
CLI::App* AddReport(CLI::App* report, Action& action, const char* name, const char* description,
                    const std::vector<std::string>& formats, const std::shared_ptr<ReportArgs>& a, ReportFn fn) {
  auto* cmd = report->add_subcommand(name, description);
  AddSelector(cmd, a);
  AddFormat(cmd, a, formats);
  cmd->callback([&action, a, fn] {
    action = [a, fn]() -> int {
      Emit(*a, fn(*Open(*a), *a));
      return 0;
    };
  });
  return cmd;
}

}  // namespace

void AddReportCommand(CLI::App& app, Action& action) {
  auto* report = app.add_subcommand("report", "Regenerate the paper's analysis from a result database");
  report->require_subcommand(1);
  auto args = [] { return std::make_shared<ReportArgs>(); };

  AddReport(report, action, "table1", "Table I: interface-level comparison, sign tests, per-context values",
            {"md", "html", "csv", "json"}, args(), [](ResultStore& s, const ReportArgs& a) {
              return analysis::Table1Report(s, a.selector, a.format, a.db);
            });
  AddReport(report, action, "pca", "PCA of mean normalised actions and objective-direction cosines", {"md", "json"},
            args(), [](ResultStore& s, const ReportArgs& a) { return analysis::PcaReportText(s, a.selector, a.format); });
  AddReport(report, action, "strategy", "PCA over every commanded component of Theta, and each one's use",
            {"md", "json"}, args(),
            [](ResultStore& s, const ReportArgs& a) { return analysis::StrategyReportText(s, a.selector, a.format); });
  AddReport(report, action, "diagnose",
            "Where each lost preference belongs: objective, interaction, strategy or execution, with the evidence",
            {"md", "json", "html"}, args(), [](ResultStore& s, const ReportArgs& a) {
              return analysis::DiagnoseReportText(s, a.selector, a.format, a.db);
            });
  auto labels = std::make_shared<std::string>();
  auto choose = std::make_shared<bool>(false);
  auto* thresholds = AddReport(
      report, action, "diagnose-thresholds",
      "The rule list's labels on injected-fault cases of a known layer; --choose: the best thresholds of a grid",
      {"md"}, args(), [labels, choose](ResultStore& s, const ReportArgs& a) {
        return analysis::RuleThresholdsReportText(s, a.selector, *labels, *choose);
      });
  thresholds->add_option("--labels", *labels, "`tracer diagnose --format json` of the same fault study")->required();
  thresholds->add_flag("--choose", *choose, "Search the grid (on a validation study only)");
  auto oracle = std::make_shared<std::string>();
  AddReport(report, action, "calibration",
            "Outcomes against Balanced and regret against a calibration sweep's per-context oracle", {"md", "json"},
            args(), [oracle](ResultStore& s, const ReportArgs& a) {
              return analysis::CalibrationReportText(s, a.selector, *oracle, a.format);
            })
      ->add_option("--oracle", *oracle, "The calibration sweep over the same contexts (tracer run of its spec)")
      ->required();
  auto fit_spec = std::make_shared<std::string>();
  AddReport(report, action, "calibration-sweep",
            "The calibrated Objective against every baseline on a fresh calibration sweep (--db), with intervals",
            {"md", "json"}, args(),
            [fit_spec](ResultStore&, const ReportArgs& a) {
              return analysis::CalibrationSweepReportText(a.db, *fit_spec, a.format);
            })
      ->add_option("--fit-spec", *fit_spec,
                   "The objective fit spec whose model (its output) and sweeps (train_db, validation_db) are evaluated")
      ->required();
  AddReport(report, action, "capability", "Success rate and C̄ against each terrain family's difficulty, per condition",
            {"md", "json", "html", "svg"}, args(), [](ResultStore& s, const ReportArgs& a) {
              return analysis::CapabilityReportText(s, a.selector, a.format, a.db);
            });
  AddReport(report, action, "interaction",
            "Response-prediction error per condition and context, around patch boundaries, probe of z",
            {"md", "json", "svg"}, args(),
            [](ResultStore& s, const ReportArgs& a) { return analysis::InteractionReportText(s, a.selector, a.format); });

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
  // The second experiment: the reference's, when it is not the candidates'.
  auto against = std::make_shared<ReportArgs>();
  auto across = std::make_shared<bool>(false);
  cmp->add_option("--against-db", against->db,
                  "Take the reference from an experiment in this database (default: --db) over the contexts the two "
                  "experiments share by content");
  cmp->add_option("--against-experiment", against->selector.name, "Name of the reference's experiment");
  cmp->add_option_function<std::int64_t>(
         "--against-experiment-id", [against](std::int64_t id) { against->selector.id = id; },
         "Id of the reference's experiment")
      ->check(kInteger64);
  cmp->add_option("--against-spec-hash", against->selector.spec_hash_prefix,
                  "Spec-hash prefix of the reference's experiment");
  AddFormat(cmp, e, {"md", "csv", "json"});
  cmp->callback([&action, cmp, e, request, against, across] {
    *across = cmp->count("--against-db") + cmp->count("--against-experiment") +
                  cmp->count("--against-experiment-id") + cmp->count("--against-spec-hash") >
              0;
    action = [e, request, against, across]() -> int {
      const std::unique_ptr<ResultStore> store = Open(*e);
      std::unique_ptr<ResultStore> other;
      std::optional<analysis::CompareAgainst> second;
      if (*across) {
        if (against->db.empty() || against->db == e->db) {
          second = analysis::CompareAgainst{store.get(), against->selector};
        } else {
          other = ResultStore::Open(against->db, ResultStore::Access::kReadOnly);
          second = analysis::CompareAgainst{other.get(), against->selector};
        }
      }
      Emit(*e, analysis::CompareReportText(*store, e->selector, *request, e->format, second));
      return 0;
    };
  });

  auto* seeds = report->add_subcommand(
      "seeds", "Across-seed spread of a policy's figures: one database per training seed, same contexts");
  auto seed_dbs = std::make_shared<std::vector<std::string>>();
  auto seed_out = std::make_shared<ReportArgs>();
  seeds->add_option("--db", *seed_dbs, "A seed's result database (give one --db per seed)")->required();
  AddFormat(seeds, seed_out, {"md", "json"});
  seeds->callback([&action, seed_dbs, seed_out] {
    action = [seed_dbs, seed_out]() -> int {
      std::vector<analysis::SeedRun> runs;
      for (const std::string& db : *seed_dbs) {
        const auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
        runs.push_back(analysis::ReadSeedRun(*store, std::filesystem::path(db).stem().string()));
      }
      const analysis::SeedSpread s = analysis::ComputeSeedSpread(std::move(runs));
      seed_out->db = seed_dbs->front();
      Emit(*seed_out, seed_out->format == "json"
                          ? analysis::ReportText{"seeds.json", analysis::RenderSeedSpreadJson(s) + "\n"}
                          : analysis::ReportText{"seeds.md", analysis::RenderSeedSpreadMarkdown(s)});
      return 0;
    };
  });

  auto* training = report->add_subcommand(
      "training", "Training curves of `tracer train` runs (one database per run, e.g. per seed): table and figure");
  auto training_dbs = std::make_shared<std::vector<std::string>>();
  auto training_out = std::make_shared<ReportArgs>();
  training->add_option("--db", *training_dbs, "A training run's database (one --db per run)")->required();
  AddFormat(training, training_out, {"md", "json", "svg"});
  training->callback([&action, training_dbs, training_out] {
    action = [training_dbs, training_out]() -> int {
      std::vector<analysis::TrainingCurve> curves;
      for (const std::string& db : *training_dbs) {
        const auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
        curves.push_back(analysis::ReadTrainingCurve(*store, std::filesystem::path(db).stem().string()));
      }
      training_out->db = training_dbs->front();
      const std::string& f = training_out->format;
      Emit(*training_out,
           f == "json"  ? analysis::ReportText{"training.json", analysis::RenderTrainingJson(curves) + "\n"}
           : f == "svg" ? analysis::ReportText{"fig_training.svg", analysis::RenderTrainingSvg(curves)}
                        : analysis::ReportText{"training.md", analysis::RenderTrainingMarkdown(curves)});
      return 0;
    };
  });

  auto* all = report->add_subcommand(
      "all", "Everything: one self-contained offline HTML page with SVG figures, plus Markdown, CSV, JSON and SVG files");
  auto c = std::make_shared<ReportArgs>();
  auto replay = std::make_shared<ReplayArgs>();
  AddSelector(all, c);
  all->add_option("--out", c->out, "Output folder (default: results/report_<experiment>)");
  AddReplayOptions(all, replay);
  all->callback([&action, c, replay] {
    action = [c, replay]() -> int {
      PluginRegistry registry;
      const analysis::WrittenReport w =
          analysis::WriteFullReportWithReplays(*Open(*c), c->selector, c->out, c->db, replay->Options(), registry);
      fmt::print("wrote {} files into {}/\n", w.files.size(), w.dir.string());
      for (std::size_t i = 1; i < w.files.size(); ++i)
        fmt::print("  {}\n", w.files[i].lexically_relative(w.dir).string());
      fmt::print("HTML report: {}\n", w.files.front().string());
      return 0;
    };
  });
}

void AddReplayCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("replay", "One episode re-simulated into an offline 3-D page (docs/replay.md)");
  auto a = std::make_shared<ReportArgs>();
  auto id = std::make_shared<std::string>();
  auto replay = std::make_shared<ReplayArgs>();
  cmd->add_option("--db", a->db, "Result database")->required();
  cmd->add_option("--episode", *id, "Episode id (v_episode.episode_id)")->required();
  cmd->add_option("--out", a->out, "Output folder: writes OUT/index.html")->required();
  AddReplayOptions(cmd, replay);
  cmd->callback([&action, a, id, replay] {
    action = [a, id, replay]() -> int {
      const std::int64_t episode = ParseInteger("--episode", *id, 1, INT64_MAX);
      PluginRegistry registry;
      const analysis::EpisodeReplay r =
          analysis::ReplayStoredEpisode(*Open(*a), a->db, episode, replay->Options(), registry);
      CheckOutputFile(std::filesystem::path(a->out) / "index.html", {"the replay page", {a->db}, {}});
      analysis::WriteReplayPage(r.data, a->out);
      fmt::print("wrote {}/index.html: {} frames at 50 Hz, {} decisions re-simulated equal to the stored ones\n",
                 a->out, r.data.frames.t_s.size(), r.check.decisions);
      return 0;
    };
  });
}


void AddDiagnoseCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "diagnose", "Which layer lost each preference: counterfactual episodes that swap one layer at a time "
                  "(docs/analysis.md, \"Interventional diagnosis\")");
  auto a = std::make_shared<ReportArgs>();
  struct DiagnoseArgs {
    std::string out_db, spec;
    std::vector<std::string> conditions, contexts;
    int jobs = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
    int task_index = 0, task_count = 1;
    bool dry_run = false;
  };
  auto d = std::make_shared<DiagnoseArgs>();
  AddSelector(cmd, a);
  AddFormat(cmd, a, {"md", "json"});
  cmd->add_option("--counterfactual-db", d->out_db,
                  "Database the counterfactual episodes are stored in (default: <db>.diagnose.sqlite beside the "
                  "study's; a rerun resumes it)");
  cmd->add_option("--condition", d->conditions, "Examine only these conditions (repeatable)");
  cmd->add_option("--context", d->contexts, "Examine only these contexts (repeatable)");
  cmd->add_option("--spec", d->spec, "The run's spec, when it is no longer where the run found it");
  cmd->add_option("-j,--jobs", d->jobs, "Worker processes")->check(CLI::Range(0, 256));
  cmd->add_flag("--dry-run", d->dry_run, "Count the counterfactual episodes; run and write nothing");
  cmd->add_option("--task-index", d->task_index,
                  "Shard: run the counterfactual trials with index % task-count == task-index, attribute nothing "
                  "(tracer submit slurm --diagnose writes the array)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--task-count", d->task_count, "Shards in all")->check(CLI::PositiveNumber);
  cmd->callback([&action, a, d] {
    action = [a, d]() -> int {
      analysis::InterventionOptions o;
      o.db = a->db;
      o.out_db = d->out_db.empty() ? std::filesystem::path(a->db).replace_extension(".diagnose.sqlite")
                                   : std::filesystem::path(d->out_db);
      std::error_code ec;
      if (std::filesystem::exists(o.out_db, ec) && std::filesystem::equivalent(o.out_db, o.db, ec))
        throw InputError("--counterfactual-db " + o.out_db.string() +
                         " is the study's own database: the counterfactual episodes go into one of their own");
      o.selector = a->selector;
      o.conditions = d->conditions;
      o.contexts = d->contexts;
      if (!d->spec.empty()) o.spec = d->spec;
      o.jobs = d->jobs;
      o.dry_run = d->dry_run;
      o.task_index = d->task_index;
      o.task_count = d->task_count;
      PluginRegistry registry;
      const analysis::InterventionalDiagnosis r = analysis::RunInterventionalDiagnosis(o, registry);
      Emit(*a, {a->format == "json" ? "diagnose_interventional.json" : "diagnose_interventional.md",
                a->format == "json" ? analysis::RenderInterventionJson(r) + "\n"
                                    : analysis::RenderInterventionMarkdown(r)});
      return 0;
    };
  });
}

}  // namespace tracer::cli

// `tracer report all`: the data it loads (trajectories, terrains, task), the
// files it writes, the self-contained page, and - in headless Chromium - that
// every figure of the page actually renders.
#include "analysis/report/report.h"
#include "synthetic_db.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/sql_sources.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"
#include "chromium_probe.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + needle.size())) ++n;
  return n;
}

const char* kContextJson = R"({"name":"%s","terrain":{"type":"perlin","seed":%d,"size_x_m":4.0,"size_y_m":3.0},)"
                           R"("friction":1.0})";

std::string ContextJson(const std::string& name, int seed) {
  char buf[256];
  std::snprintf(buf, sizeof buf, kContextJson, name.c_str(), seed);
  return buf;
}

// A database built by hand: two contexts, five conditions, one episode each
// walking straight along +x at a condition-specific speed (10 decisions of
// 0.2 s), plus one failed episode whose rows must not be plotted.
class ReportTest : public ::testing::Test {
 protected:
  static constexpr int kDecisions = 10;
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_report_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = dir_ / "r.sqlite";
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadWrite);
    ExperimentRecord e;
    e.name = "walk";
    e.spec_file = "walk.json";
    e.spec_json = "{}";
    e.spec_hash = std::string(64, 'c');
    e.overrides_json = "[]";
    e.constants_json = "{}";
    e.tracer_version = "test";
    e.git_commit = "test";
    std::vector<ConditionRecord> conds;
    for (const char* k : {"fixed", "balanced", "motion", "stability", "energy"})
      conds.push_back(testing::Condition(k));
    const std::vector<ContextRecord> ctxs = {{"c0", "perlin", 5, 1.0, 0.0, ContextJson("c0", 5)},
                                             {"c1", "perlin", 6, 1.0, 0.0, ContextJson("c1", 6)}};
    const ExperimentIds ids = store->InsertExperiment(
        e, {}, conds, ctxs,
        {{"timing", "dt_decision_s", "0.2", "s", {}},
         {"task", "goal_distance_m", "2.0", "m", {}},
         {"task", "goal_bearing_rad", "0.0", "rad", {}},
         {"task", "success_radius_m", "0.25", "m", {}}});
    const std::map<std::string, double> speed = {
        {"fixed", 0.25}, {"balanced", 0.3}, {"motion", 0.4}, {"stability", 0.2}, {"energy", 0.15}};
    auto put = [&](const std::string& k, const std::string& ctx, const std::string& status, double lateral) {
      EpisodeRecord ep;
      ep.experiment_id = ids.experiment_id;
      ep.condition_id = ids.condition_id.at(k);
      ep.context_id = ids.context_id.at(ctx);
      ep.status = ParseEpisodeStatus(status);
      ep.repeat_index = status == "done" ? 0 : 1;
      ep.result.outcome = status == "done" ? EpisodeOutcome::kTimeout : EpisodeOutcome::kFailed;
      ep.result.completion_time_s = 2.0;
      ep.result.energy_J = 10 * speed.at(k);
      for (int s = 0; s < kDecisions; ++s) {
        DecisionRecord d;
        d.step = s;
        d.t_s = 0.2 * s;
        d.theta.v_x_mps = speed.at(k);
        d.theta.body_height_m = 0.28;
        d.costs.c_motion = 0.5 - speed.at(k);
        d.costs.c_stability = 0.1;
        d.costs.c_energy = speed.at(k);
        d.base_x_m = speed.at(k) * 0.2 * (s + 1);
        d.base_y_m = lateral * (s + 1);
        ep.decisions.push_back(d);
      }
      store->WriteEpisode(ep);
    };
    for (const char* ctx : {"c0", "c1"})
      for (const auto& [k, v] : speed) put(k, ctx, "done", 0.01);
    put("motion", "c0", "failed", -0.05);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ReportData Load() {
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
    return LoadReportData(*store, {});
  }

  fs::path dir_, db_;
};

TEST_F(ReportTest, TrajectoriesHoldEveryDecisionOfCompletedEpisodesOnly) {
  const ReportData d = Load();
  ASSERT_EQ(d.trajectories.size(), 2u);
  const auto& c0 = d.trajectories.at("c0");
  ASSERT_EQ(c0.size(), 5u);  // the failed motion episode is left out
  for (const Trajectory& t : c0) {
    EXPECT_EQ(t.p_W_base_m.size(), static_cast<std::size_t>(kDecisions));
    EXPECT_EQ(t.outcome, "timeout");
    EXPECT_GT(t.p_W_base_m.back()(1), 0.0);  // the failed one went to −y
  }
  const auto motion = std::find_if(c0.begin(), c0.end(), [](const Trajectory& t) { return t.condition == "motion"; });
  ASSERT_NE(motion, c0.end());
  EXPECT_NEAR(motion->p_W_base_m.back()(0), 0.4 * 0.2 * kDecisions, 1e-12);
}

TEST_F(ReportTest, TrajectorySqlRunsInTheSqlite3ShellAndAgrees) {
  if (std::system("command -v sqlite3 >/dev/null 2>&1") != 0) GTEST_SKIP() << "sqlite3 shell not installed";
  const fs::path out = dir_ / "traj.txt";
  const std::string cmd = "sqlite3 -readonly " + db_.string() + " \".param set :experiment_id 1\" \".read " +
                          std::string(TRACER_SOURCE_DIR) + "/analysis/report/sql/trajectories.sql\" > " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = ReadFile(out);
  EXPECT_EQ(Count(text, "\n"), 2 * 5 * kDecisions);
  EXPECT_EQ(Count(text, "|failed|"), 0);
  EXPECT_NE(text.find("c0|motion|"), std::string::npos);
}

TEST_F(ReportTest, TerrainIsRebuiltFromTheStoredContextSpec) {
  const ReportData d = Load();
  ASSERT_EQ(d.terrains.size(), 2u);
  EXPECT_TRUE(d.terrain_notes.empty());
  TerrainContext direct;
  direct.name = "c1";
  direct.terrain.seed = 6;
  direct.terrain.size_x_m = 4.0;
  direct.terrain.size_y_m = 3.0;
  const TerrainMap expect = TerrainMap::FromContext(direct);
  const TerrainMap& got = d.terrains.at("c1");
  ASSERT_EQ(got.nx(), expect.nx());
  ASSERT_EQ(got.ny(), expect.ny());
  EXPECT_EQ(got.heights_m(), expect.heights_m());
  EXPECT_NE(d.terrains.at("c0").heights_m(), expect.heights_m());  // the seed matters
  EXPECT_EQ(d.context_specs.at("c1").terrain.seed, 6);
}

TEST_F(ReportTest, GoalComesFromTheTaskParams) {
  const ReportData d = Load();
  EXPECT_NEAR(d.task.p_W_goal_m(0), 2.0, 1e-12);
  EXPECT_NEAR(d.task.p_W_goal_m(1), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.task.success_radius_m, 0.25);
}

TEST_F(ReportTest, EveryFigureIsBuiltWithOneMarkPerDatum) {
  const ReportData d = Load();
  const std::vector<Figure> figs = BuildFigures(d);
  ASSERT_EQ(figs.size(), 4u + 2u);
  EXPECT_EQ(figs[0].id, "fig-table1");
  EXPECT_EQ(Count(figs[0].svg, "class=\"bar\""), 7);  // C̄_M, time; C̄_S, pitch, roll; C̄_E, energy
  for (int i : {1, 2}) {
    SCOPED_TRACE(figs[i].id);
    EXPECT_EQ(Count(figs[i].svg, "class=\"pt\""), 8);            // 4 anchors × 2 contexts
    EXPECT_EQ(Count(figs[i].svg, "class=\"pt projected\""), 2);  // fixed
  }
  EXPECT_EQ(figs[1].id, "fig-pca");
  EXPECT_EQ(figs[2].id, "fig-pca-centred");
  EXPECT_EQ(figs[3].id, "fig-costs");
  EXPECT_EQ(Count(figs[3].svg, "class=\"bar\""), 3 * 2 * 5);
  for (int i = 4; i < 6; ++i) {
    SCOPED_TRACE(figs[i].id);
    EXPECT_EQ(Count(figs[i].svg, "class=\"path\""), 5);
    // The start, then every decision.
    EXPECT_EQ(Count(figs[i].svg, "data-points=\"" + std::to_string(kDecisions + 1) + "\""), 5);
    EXPECT_GT(Count(figs[i].svg, "<rect"), 50);  // the shaded height map
    EXPECT_EQ(Count(figs[i].svg, "class=\"goal\""), 1);
  }
  EXPECT_EQ(figs[4].id, "fig-trajectory-c0");
  EXPECT_EQ(figs[4].file, "fig_trajectory_c0.svg");
}

TEST_F(ReportTest, PathPointsAreTheStoredPositionsOnEqualAxes) {
  const ReportData d = Load();
  const Figure f = BuildFigures(d)[4];
  // The motion path: its polyline's points, in pixels, must be collinear
  // (straight stored path) and advance equally per decision.
  const std::regex re("points=\"([^\"]*)\"[^>]*data-condition=\"motion\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(f.svg, m, re));
  std::vector<std::pair<double, double>> pts;
  std::stringstream ss(m[1].str());
  std::string tok;
  while (ss >> tok) {
    const auto comma = tok.find(',');
    pts.emplace_back(std::stod(tok.substr(0, comma)), std::stod(tok.substr(comma + 1)));
  }
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(kDecisions + 1));
  const double dx = pts[1].first - pts[0].first, dy = pts[1].second - pts[0].second;
  EXPECT_GT(dx, 0.0);
  EXPECT_LT(dy, 0.0);  // +y in the world is up on the page
  for (std::size_t i = 2; i < pts.size(); ++i) {
    EXPECT_NEAR(pts[i].first - pts[i - 1].first, dx, 0.15);
    EXPECT_NEAR(pts[i].second - pts[i - 1].second, dy, 0.15);
  }
  // Equal scale on both axes: world step (0.08, 0.01) m.
  const double tx = pts.back().first - pts[1].first, ty = pts.back().second - pts[1].second;
  EXPECT_NEAR(-ty / tx, 0.01 / 0.08, 0.005);
}

TEST_F(ReportTest, WritesThePageAndEveryFileBehindIt) {
  const ReportData d = Load();
  const auto files = WriteReport(d, dir_ / "out", db_.string());
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(files.front().filename(), "report.html");
  for (const char* name :
       {"report.html", "table1.md", "table1.csv", "table1.json", "cells.csv", "compare.md", "pca.md", "pca.json",
        "capability.md", "capability.json", "fig_table1.svg", "fig_pca.svg", "fig_pca_centred.svg", "fig_costs.svg",
        "fig_trajectory_c0.svg", "fig_trajectory_c1.svg", "diagnose.md", "diagnose.json"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(fs::exists(dir_ / "out" / name));
    EXPECT_GT(fs::file_size(dir_ / "out" / name), 0u);
  }
  EXPECT_EQ(files.size(), 18u);
  // The anchors' preferences are diagnosed against Balanced, on the page too.
  EXPECT_NE(ReadFile(dir_ / "out" / "report.html").find("<section id=\"diagnose\">"), std::string::npos);
  const std::string svg = ReadFile(dir_ / "out" / "fig_pca.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  // The Markdown is the same text `tracer report table1` prints.
  EXPECT_EQ(ReadFile(dir_ / "out" / "table1.md"), RenderTable1Markdown(d.table1));
}

TEST_F(ReportTest, CellsCsvHasOneRowPerSqlCell) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const QueryResult q =
      store->Query(std::string(sql::k_context_condition_means_sql), {{":experiment_id", SqlValue(std::int64_t{1})}});
  const ReportData d = LoadReportData(*store, ExperimentSelector::Named("walk"));
  const std::string csv = RenderCellsCsv(d.table1);
  EXPECT_EQ(Count(csv, "\n"), 1 + static_cast<int>(q.rows.size()));
  EXPECT_EQ(q.rows.size(), 10u);
  EXPECT_NE(csv.find("\nc0,motion,1,"), std::string::npos);
}

TEST_F(ReportTest, PageIsSelfContained) {
  const ReportData d = Load();
  const std::string html = RenderReportHtml(d, BuildFigures(d), "r.sqlite");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  for (const char* banned : {"<script", "<link", "<img", "<iframe", "<object", "@import", "src=", "@font-face"}) {
    SCOPED_TRACE(banned);
    EXPECT_EQ(html.find(banned), std::string::npos);
  }
  // Every url(...) points inside the page; every href is a fragment.
  EXPECT_EQ(Count(html, "url("), Count(html, "url(#"));
  EXPECT_EQ(Count(html, "href=\""), Count(html, "href=\"#"));
  // The only "http" is the SVG namespace name, which is never fetched.
  EXPECT_EQ(Count(html, "http"), Count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_EQ(Count(html, "<svg"), 6);
}

TEST_F(ReportTest, NamesAreEscapedEverywhere) {
  // A context name with markup characters cannot break the page or an SVG.
  {
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadWrite);
    ExperimentRecord e;
    e.name = "odd<&>";
    e.spec_file = "odd.json";
    e.spec_json = "{}";
    e.spec_hash = std::string(64, 'd');
    e.overrides_json = "[]";
    e.constants_json = "{}";
    std::vector<ConditionRecord> conds;
    for (const char* k : {"fixed", "balanced", "motion", "stability", "energy"})
      conds.push_back(testing::Condition(k));
    const ExperimentIds ids =
        store->InsertExperiment(e, {}, conds, {{"a\"<b>", "perlin", 1, 1.0, 0.0, ContextJson("ab", 1)}}, {});
    for (const auto& [k, id] : ids.condition_id) {
      EpisodeRecord ep;
      ep.experiment_id = ids.experiment_id;
      ep.condition_id = id;
      ep.context_id = ids.context_id.at("a\"<b>");
      ep.result.outcome = EpisodeOutcome::kTimeout;
      DecisionRecord dr;
      dr.theta.v_x_mps = k == "motion" ? 0.4 : 0.3;
      ep.decisions.push_back(dr);
      store->WriteEpisode(ep);
    }
  }
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const ReportData d = LoadReportData(*store, ExperimentSelector::Named("odd<&>"));
  const std::string html = RenderReportHtml(d, BuildFigures(d), "r.sqlite");
  EXPECT_EQ(html.find("a\"<b>"), std::string::npos);
  EXPECT_EQ(html.find("odd<&>"), std::string::npos);
  EXPECT_NE(html.find("odd&lt;&amp;&gt;"), std::string::npos);
  EXPECT_NE(html.find("id=\"fig-trajectory-a__b_\""), std::string::npos);
}

std::string Unescape(std::string s) {
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}})
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

TEST_F(ReportTest, ReproduceCommandsRunInTheShellWhateverTheDatabasePathHolds) {
  if (std::system("command -v sqlite3 >/dev/null 2>&1") != 0) GTEST_SKIP() << "sqlite3 shell not installed";
  // A path with a space, both quotes, a dollar and a backslash.
  const fs::path odd = dir_ / "it's a \"db\" $HOME \\x.sqlite";
  fs::copy_file(db_, odd);
  const ReportData d = Load();
  const std::string html = RenderReportHtml(d, BuildFigures(d), odd.string());
  const std::size_t a = html.find("<pre>", html.find("id=\"reproduce\""));
  const std::size_t b = html.find("</pre>", a);
  ASSERT_NE(a, std::string::npos);
  std::stringstream lines(Unescape(html.substr(a + 5, b - a - 5)));
  const std::string tracer = (fs::path(TRACER_BINARY_DIR) / "bin/tracer").string();
  int n = 0;
  for (std::string line; std::getline(lines, line);) {
    SCOPED_TRACE(line);
    if (line.rfind("tracer ", 0) == 0) line = tracer + line.substr(6);
    const fs::path out = dir_ / ("cmd" + std::to_string(n++) + ".txt");
    const std::string cmd = "cd " + std::string(TRACER_SOURCE_DIR) + " && " + line + " > " + out.string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << ReadFile(out);
    EXPECT_GT(ReadFile(out).size(), 20u);
    EXPECT_EQ(ReadFile(out).find("Error"), std::string::npos) << ReadFile(out);
  }
  EXPECT_GE(n, 5);
}

// ---- end to end: a real sweep, the CLI, headless Chromium ---------------------

const fs::path kSpec = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/report_tiny.json";

// One tiny real sweep (5 conditions × 2 contexts, 1 s episodes, joint PD) for
// the whole suite, and its report.
class ReportSweepTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("tracer_report_sweep_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
    const ExperimentSpec spec = LoadSpec(kSpec, {}, registry);
    RunOptions o;
    o.db = *dir_ / "tiny.sqlite";
    o.jobs = 1;
    RunSweep(spec, registry, o);
    auto store = ResultStore::Open(o.db, ResultStore::Access::kReadOnly);
    const ReportData d = LoadReportData(*store, {});
    WriteReport(d, *dir_ / "report", o.db.string());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* ReportSweepTest::dir_ = nullptr;

TEST_F(ReportSweepTest, CliWritesIntoTheDefaultFolderAndNamesTheHtml) {
  const fs::path tracer = fs::path(TRACER_BINARY_DIR) / "bin/tracer";
  ASSERT_TRUE(fs::exists(tracer));
  const fs::path cwd = *dir_ / "cli";
  fs::create_directories(cwd);
  const fs::path log = *dir_ / "cli.log";
  const std::string cmd = "cd " + cwd.string() + " && " + tracer.string() + " report all --db " +
                          (*dir_ / "tiny.sqlite").string() + " > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(log);
  EXPECT_TRUE(fs::exists(cwd / "results/report_report_tiny/report.html"));
  EXPECT_NE(ReadFile(log).find("HTML report: results/report_report_tiny/report.html"), std::string::npos)
      << ReadFile(log);
  // Same input, same page.
  EXPECT_EQ(ReadFile(cwd / "results/report_report_tiny/fig_pca.svg"), ReadFile(*dir_ / "report/fig_pca.svg"));
}

TEST_F(ReportSweepTest, ConditionsWithDifferentCommandsSpreadAlongPc1) {
  auto store = ResultStore::Open(*dir_ / "tiny.sqlite", ResultStore::Access::kReadOnly);
  const ReportData d = LoadReportData(*store, {});
  ASSERT_TRUE(d.pca.has_value());
  EXPECT_EQ(d.pca->pooled.n_points, 8);
  EXPECT_GT(d.pca->pooled.explained_ratio(0), 0.8);
  EXPECT_LT(d.pca->pooled.cos_m_e, 0.0);  // motion speeds up, energy slows down
  EXPECT_EQ(d.conditions, (std::vector<std::string>{"fixed", "balanced", "motion", "stability", "energy"}));
}

TEST_F(ReportSweepTest, EveryFigureRendersInHeadlessChromium) {
  if (!testing::HaveChromium()) GTEST_SKIP() << "chromium not installed (install_deps.sh installs it)";
  const fs::path html = *dir_ / "report/report.html";
  const std::string page = ReadFile(html);
  const std::vector<std::string> ids = {"fig-table1", "fig-pca", "fig-pca-centred", "fig-costs",
                                        "fig-trajectory-c1", "fig-trajectory-c2"};

  // 1. The page as written (it has no script: PageIsSelfContained): a
  // screenshot of it is a PNG and not blank. Headless Chromium needs scripts
  // enabled for --screenshot and --dump-dom alike, and one run does not
  // reliably produce both, hence two runs.
  const fs::path png = *dir_ / "page.png";
  std::string cmd = testing::ChromiumCommand(*dir_ / "profile1") +
                    " --run-all-compositor-stages-before-draw --window-size=1280,3000 --screenshot=" + png.string() +
                    " file://" + html.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_EQ(ReadFile(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // A blank 1280 x 3000 screenshot compresses to ~20 kB; this page, with its
  // shaded height maps, bars and text, to several hundred.
  EXPECT_GT(fs::file_size(png), 150'000u);

  // 2. The same page plus a measuring script, dumped after load: the DOM
  // Chromium built holds every figure with its marks; every figure has a
  // layout box, every mark a non-empty geometry, every text a rendered width.
  const testing::ProbeResult probe = testing::ProbeInChromium(html, *dir_ / "probe");
  ASSERT_TRUE(probe.error.empty()) << probe.error;
  const std::string& d = probe.dom;
  ASSERT_GT(d.size(), page.size() / 2) << "Chromium's DOM is much smaller than the page";
  for (const std::string& id : ids) {
    SCOPED_TRACE(id);
    const std::string svg = testing::SvgById(d, id);
    ASSERT_FALSE(svg.empty()) << "figure missing from the DOM";
    EXPECT_GT(Count(svg, "<text"), 5);
    EXPECT_GT(Count(svg, "<rect") + Count(svg, "<path") + Count(svg, "<polyline"), 10);
  }
  EXPECT_EQ(Count(testing::SvgById(d, "fig-table1"), "class=\"bar\""), 7);
  EXPECT_EQ(Count(testing::SvgById(d, "fig-pca"), "class=\"pt"), 10);
  EXPECT_EQ(Count(testing::SvgById(d, "fig-pca-centred"), "class=\"pt"), 10);
  EXPECT_EQ(Count(testing::SvgById(d, "fig-costs"), "class=\"bar\""), 30);
  EXPECT_EQ(Count(testing::SvgById(d, "fig-trajectory-c1"), "class=\"path\""), 5);
  const nlohmann::json& figs = probe.figures;
  ASSERT_EQ(figs.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto& f = figs[i];
    SCOPED_TRACE(ids[i]);
    EXPECT_EQ(f["id"], ids[i]);
    EXPECT_TRUE(f["is_svg"].get<bool>());
    EXPECT_GT(f["width"].get<double>(), 300.0);
    EXPECT_GT(f["height"].get<double>(), 150.0);
    EXPECT_GT(f["text_px"].get<double>(), 200.0);  // labels laid out with a real font
    // Every mark has a geometry (a standing robot's path may be a dot: not counted).
    EXPECT_GE(f["drawn"].get<int>(), f["marks"].get<int>() - f["paths"].get<int>());
  }
  EXPECT_EQ(figs[0]["bars"], 7);
  EXPECT_EQ(figs[1]["points"], 10);
  EXPECT_EQ(figs[2]["points"], 10);
  EXPECT_EQ(figs[3]["bars"], 30);
  for (int i = 4; i < 6; ++i) {
    EXPECT_EQ(figs[i]["paths"], 5);
    EXPECT_GT(figs[i]["terrain"].get<int>(), 50);
  }
}

}  // namespace
}  // namespace tracer::analysis

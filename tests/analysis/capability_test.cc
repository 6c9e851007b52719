// Capability: each context's (family, difficulty) from its stored spec, the
// success rate and mean costs per family, condition and difficulty, and the
// report on a sweep whose conditions are not Table I's.
#include "analysis/capability/capability.h"

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "analysis/commands.h"
#include "analysis/report/report.h"
#include "chromium_probe.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "synthetic_db.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;
using testing::AddEpisode;
using testing::AddExperiment;
using testing::Episode;
using testing::FlatContext;

ContextDifficulty FromJson(const std::string& json) { return DeriveDifficultyFromJson("c", json); }

void ExpectFamily(const ContextDifficulty& d, const std::string& family, const std::string& parameter,
                  double difficulty) {
  EXPECT_EQ(d.family, family) << d.note;
  EXPECT_EQ(d.parameter, parameter);
  EXPECT_DOUBLE_EQ(d.difficulty, difficulty);
  EXPECT_EQ(d.note, "");
}

TEST(ContextDifficultyTest, GridFamiliesReadTheirOwnDifficulty) {
  ExpectFamily(FromJson(R"({"terrain":{"type":"perlin","amplitude_m":0.05}})"), "perlin", "terrain.amplitude_m", 0.05);
  ExpectFamily(FromJson(R"({"terrain":{"type":"slope","slope_rad":0.12}})"), "slope", "terrain.slope_rad", 0.12);
  ExpectFamily(FromJson(R"({"terrain":{"type":"stairs","step_height_m":0.08}})"), "stairs", "terrain.step_height_m",
               0.08);
  ExpectFamily(FromJson(R"({"terrain":{"type":"blocks","block_height_m":0.06}})"), "blocks",
               "terrain.block_height_m", 0.06);
}

TEST(ContextDifficultyTest, DefaultsComeFromTheVisitorNotTheStoredKeys) {
  // The stored JSON holds only what the spec gave; perlin's amplitude default is 0.035.
  ExpectFamily(FromJson(R"({"terrain":{"type":"perlin","seed":3}})"), "perlin", "terrain.amplitude_m", 0.035);
  ExpectFamily(FromJson(R"({"terrain":{"type":"slope"}})"), "slope", "terrain.slope_rad", 0.0);  // difficulty 0
}

TEST(ContextDifficultyTest, FlatGroundFamiliesReadTheGroundProperty) {
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat"},"friction":0.4})"), "friction", "friction", 0.4);
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat"},"contact_stiffness_Npm":5000,"contact_damping_Nspm":80})"),
               "compliance", "contact_stiffness_Npm", 5000);
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat"},"payload_kg":3})"), "payload", "payload_kg", 3);
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat","roughness_m":0.01}})"), "roughness", "terrain.roughness_m",
               0.01);
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat"}})"), "flat", "", 0.0);
}

TEST(ContextDifficultyTest, PatchesUseTheLowestPatchFrictionElseTheLowestStiffness) {
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat"},"patches":[)"
                        R"({"x_from_m":1.0,"x_to_m":1.5,"friction":0.5},)"
                        R"({"x_from_m":2.0,"x_to_m":2.5,"friction":0.2},)"
                        R"({"x_from_m":3.0,"x_to_m":3.5,"contact_stiffness_Npm":900}]})"),
               "patches", "patches[].friction", 0.2);
  ExpectFamily(FromJson(R"({"terrain":{"type":"flat"},"patches":[)"
                        R"({"x_from_m":1.0,"x_to_m":1.5,"contact_stiffness_Npm":2000},)"
                        R"({"x_from_m":2.0,"x_to_m":2.5,"contact_stiffness_Npm":800}]})"),
               "patches", "patches[].contact_stiffness_Npm", 800);
}

TEST(ContextDifficultyTest, TwoDifficultiesAtOnceAreMixed) {
  const ContextDifficulty d = FromJson(R"({"terrain":{"type":"perlin"},"friction":0.6})");
  EXPECT_EQ(d.family, "mixed");
  EXPECT_TRUE(std::isnan(d.difficulty));
  EXPECT_NE(d.note.find("terrain.amplitude_m = 0.035"), std::string::npos) << d.note;
  EXPECT_NE(d.note.find("friction = 0.6"), std::string::npos) << d.note;
  EXPECT_EQ(FromJson(R"({"terrain":{"type":"flat"},"payload_kg":2,"friction":0.5})").family, "mixed");
  EXPECT_EQ(FromJson(R"({"terrain":{"type":"stairs","step_height_m":0.05,"roughness_m":0.01}})").family, "mixed");
}

TEST(ContextDifficultyTest, UnreadableSpecIsUnknownWithTheReason) {
  EXPECT_EQ(FromJson("not json").family, "unknown");
  const ContextDifficulty d = FromJson(R"({"terrain":{"type":"flat"},"fricton":0.5})");
  EXPECT_EQ(d.family, "unknown");
  EXPECT_NE(d.note.find("fricton"), std::string::npos) << d.note;
}

// A sweep with conditions "a" and "b": friction 0.8 (two contexts), 0.4;
// payload 2, 5; and one mixed context. a falls once at friction 0.4; b's
// episode at payload 5 failed (status failed).
class CapabilityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestDir("tracer_capability");
    db_ = dir_ / "cap.sqlite";
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadWrite);
    const ExperimentIds ids = AddExperiment(
        *store, "sweep", "c", {"a", "b"},
        {FlatContext("mu08a", R"("friction":0.8)"), FlatContext("mu08b", R"("friction":0.8)"),
         FlatContext("mu04", R"("friction":0.4)"), FlatContext("pay2", R"("payload_kg":2)"),
         FlatContext("pay5", R"("payload_kg":5)"),
         {"mix", "perlin", 0, 0.6, 0.0, R"({"name":"mix","terrain":{"type":"perlin"},"friction":0.6})"}});
    for (const char* ctx : {"mu08a", "mu08b", "mu04", "pay2", "pay5", "mix"})
      for (const char* k : {"a", "b"}) {
        Episode e{k, ctx};
        e.c_m = std::string(ctx) == "mu08b" ? 0.5 : 0.3;
        if (std::string(k) == "a" && std::string(ctx) == "mu04") e.outcome = EpisodeOutcome::kFall;
        if (std::string(k) == "b" && std::string(ctx) == "pay5") {
          e.status = EpisodeStatus::kFailed;
          e.outcome = EpisodeOutcome::kFailed;
        }
        AddEpisode(*store, ids, e);
        if (std::string(ctx) == "mu04") AddEpisode(*store, ids, [&] { Episode r = e; r.repeat = 1; r.outcome = EpisodeOutcome::kGoal; return r; }());
      }
  }
  void TearDown() override { fs::remove_all(dir_); }
  CapabilityReport Compute() {
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
    return ComputeCapability(LoadStudy(*store, SelectExperiment(*store, {})));
  }
  fs::path dir_, db_;
};

const CapabilityPoint& PointAt(const CapabilityReport& r, const std::string& family, const std::string& k, double x) {
  for (const CapabilityFamily& f : r.families)
    if (f.family == family)
      for (const CapabilityCurve& c : f.curves)
        if (c.condition == k)
          for (const CapabilityPoint& p : c.points)
            if (p.difficulty == x) return p;
  throw std::runtime_error("no point " + family + "/" + k);
}

TEST_F(CapabilityTest, PoolsContextsOfOneDifficultyAndCountsEveryStoredEpisode) {
  const CapabilityReport r = Compute();
  ASSERT_EQ(r.families.size(), 2u);
  EXPECT_EQ(r.families[0].family, "friction");
  EXPECT_EQ(r.families[0].n_difficulties, 2);
  EXPECT_EQ(r.families[1].family, "payload");
  EXPECT_TRUE(r.IsSweep());
  EXPECT_EQ(r.difficulty.at("mix").family, "mixed");
  // Friction 0.8: two contexts pooled; C̄_M is the mean over their episodes.
  const CapabilityPoint& a08 = PointAt(r, "friction", "a", 0.8);
  EXPECT_EQ(a08.contexts, (std::vector<std::string>{"mu08a", "mu08b"}));
  EXPECT_EQ(a08.n_goal, 2);
  EXPECT_DOUBLE_EQ(a08.success_rate, 1.0);
  EXPECT_NEAR(a08.cbar_m, 0.4, 1e-12);
  // Clopper–Pearson closed forms: 2 of 2 is [0.025^(1/2), 1].
  EXPECT_NEAR(a08.success_ci95[0], std::sqrt(0.025), 1e-12);
  EXPECT_DOUBLE_EQ(a08.success_ci95[1], 1.0);
  // Friction 0.4: a fell once in two episodes; the fall still counts in C̄.
  const CapabilityPoint& a04 = PointAt(r, "friction", "a", 0.4);
  EXPECT_EQ(a04.n_stored, 2);
  EXPECT_EQ(a04.n_done, 2);
  EXPECT_DOUBLE_EQ(a04.success_rate, 0.5);
  EXPECT_NEAR(a04.success_ci95[0], 1.0 - std::sqrt(0.975), 1e-12);  // 1 of 2
  EXPECT_NEAR(a04.success_ci95[1], std::sqrt(0.975), 1e-12);
  // Payload 5: b's only episode failed: success 0, no C̄.
  const CapabilityPoint& b5 = PointAt(r, "payload", "b", 5);
  EXPECT_EQ(b5.n_stored, 1);
  EXPECT_EQ(b5.n_done, 0);
  EXPECT_DOUBLE_EQ(b5.success_rate, 0.0);
  EXPECT_DOUBLE_EQ(b5.success_ci95[0], 0.0);  // 0 of 1: [0, 0.975]
  EXPECT_NEAR(b5.success_ci95[1], 0.975, 1e-12);
  EXPECT_TRUE(std::isnan(b5.cbar_m));
  // Points run by increasing difficulty.
  EXPECT_EQ(r.families[0].curves[0].points.front().difficulty, 0.4);
}

TEST_F(CapabilityTest, CliWritesEveryFormatAndReportAllWorksWithoutTableIConditions) {
  const std::string tracer = (fs::path(TRACER_BINARY_DIR) / "bin/tracer").string();
  const auto [rc_json, json] =
      testing::Shell(tracer + " report capability --format json --db " + db_.string(), dir_ / "json.log");
  ASSERT_EQ(rc_json, 0) << json;
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_TRUE(j["is_sweep"].get<bool>());
  EXPECT_EQ(j["families"].size(), 2u);
  const auto [rc_svg, svg] =
      testing::Shell(tracer + " report capability --format svg --db " + db_.string(), dir_ / "svg.log");
  ASSERT_EQ(rc_svg, 0) << svg;
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  // 2 families × 4 metrics panels, one line per condition in each.
  EXPECT_EQ(testing::Count(svg, "class=\"panel\""), 8);
  EXPECT_EQ(testing::Count(svg, "class=\"cap-line\""), 16);
  const auto [rc_all, all] = testing::Shell(
      tracer + " report all --db " + db_.string() + " --out " + (dir_ / "out").string(), dir_ / "all.log");
  ASSERT_EQ(rc_all, 0) << all;
  const std::string html = testing::ReadText(dir_ / "out/report.html");
  EXPECT_NE(html.find("No Table I: experiment &#39;sweep&#39; has no condition with role"), std::string::npos);
  EXPECT_NE(html.find("id=\"fig-capability\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "out/fig_capability.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "out/capability.md"));
  EXPECT_FALSE(fs::exists(dir_ / "out/table1.md"));
  // `report table1` itself refuses, in every format.
  for (const char* format : {"md", "html"}) {
    const auto [rc, out] = testing::Shell(tracer + " report table1 --format " + format + " --db " + db_.string(),
                                          dir_ / "t1.log");
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find("has no condition with role"), std::string::npos) << out;
  }
}

// A real sweep of the fixture spec (two conditions that are not Table I's,
// three families of two difficulties), its report, and the capability
// figure in headless Chromium.
class CapabilitySweepTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("tracer_capability_sweep_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
    const ExperimentSpec spec =
        LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/analysis/fixtures/capability_tiny.json", {}, registry);
    RunOptions o;
    o.db = *dir_ / "cap.sqlite";
    o.jobs = 1;
    RunSweep(spec, registry, o);
    auto store = ResultStore::Open(o.db, ResultStore::Access::kReadOnly);
    WriteFullReport(*store, {}, *dir_ / "report", o.db.string());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* CapabilitySweepTest::dir_ = nullptr;

TEST_F(CapabilitySweepTest, EveryFamilyOfTheSpecIsASweepOfTwoDifficulties) {
  auto store = ResultStore::Open(*dir_ / "cap.sqlite", ResultStore::Access::kReadOnly);
  const CapabilityReport r = ComputeCapability(LoadStudy(*store, SelectExperiment(*store, {})));
  ASSERT_EQ(r.families.size(), 3u);
  EXPECT_EQ(r.families[0].family, "friction");
  EXPECT_EQ(r.families[1].family, "payload");
  EXPECT_EQ(r.families[2].family, "perlin");
  for (const CapabilityFamily& f : r.families) {
    SCOPED_TRACE(f.family);
    EXPECT_EQ(f.n_difficulties, 2);
    ASSERT_EQ(f.curves.size(), 2u);
    EXPECT_EQ(f.curves[0].condition, "slow");
    for (const CapabilityCurve& c : f.curves)
      for (const CapabilityPoint& p : c.points) EXPECT_EQ(p.n_stored, 1);
  }
  EXPECT_DOUBLE_EQ(r.families[2].curves[0].points[1].difficulty, 0.03);
}

TEST_F(CapabilitySweepTest, CapabilityFigureRendersInHeadlessChromium) {
  if (!testing::HaveChromium()) GTEST_SKIP() << "chromium not installed (install_deps.sh installs it)";
  const testing::ProbeResult probe = testing::ProbeInChromium(*dir_ / "report/report.html", *dir_ / "probe");
  ASSERT_TRUE(probe.error.empty()) << probe.error;
  const nlohmann::json* cap = nullptr;
  for (const auto& f : probe.figures)
    if (f["id"] == "fig-capability") cap = &f;
  ASSERT_NE(cap, nullptr) << probe.figures.dump();
  EXPECT_GT((*cap)["width"].get<double>(), 800.0);
  EXPECT_GT((*cap)["height"].get<double>(), 500.0);
  EXPECT_GT((*cap)["text_px"].get<double>(), 2000.0);
  EXPECT_EQ((*cap)["lines"], 3 * 4 * 2);       // families × metrics × conditions
  EXPECT_EQ((*cap)["cap_points"], 3 * 4 * 2 * 2);  // … × difficulties
  EXPECT_GE((*cap)["drawn"].get<int>(), (*cap)["marks"].get<int>());
  // No Table I (the conditions are not its five): a note, no figure.
  EXPECT_NE(probe.dom.find("No Table I: experiment"), std::string::npos);
  EXPECT_EQ(testing::SvgById(probe.dom, "fig-table1"), "");
  EXPECT_NE(testing::SvgById(probe.dom, "fig-costs"), "");
}

}  // namespace
}  // namespace tracer::analysis

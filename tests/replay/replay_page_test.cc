// RenderReplayPage: the page is one self-contained file, the episode is
// embedded as JSON that parses back unchanged, and no string in it can end
// the <script> element that holds it.
#include "analysis/replay/replay_page.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/replay/replay_bundle.h"
#include "core/common/error.h"
#include "synthetic_replay.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;
using testing::MakeSyntheticReplay;

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

constexpr const char* kDataOpen = "<script type=\"application/json\" id=\"replay-data\">";

/// The text of the data element, as the HTML parser would cut it: up to the
/// first "</script".
std::string EmbeddedData(const std::string& page) {
  const std::size_t a = page.find(kDataOpen);
  if (a == std::string::npos) return "";
  const std::size_t b = page.find("</script", a);
  return page.substr(a + std::strlen(kDataOpen), b - a - std::strlen(kDataOpen));
}

TEST(ReplayPage, EmbedsTheDataAsJsonThatParsesBack) {
  const ReplayData d = MakeSyntheticReplay();
  const std::string page = RenderReplayPage(d);
  const nlohmann::json j = nlohmann::json::parse(EmbeddedData(page));
  EXPECT_EQ(j["context"], d.context);  // the hostile string survives intact
  EXPECT_EQ(j["episode_id"], 42);
  EXPECT_EQ(j["outcome"], "goal");
  EXPECT_EQ(j["urdf_text"], d.urdf_text);
  EXPECT_EQ(j["joint_names"].size(), 12u);
  EXPECT_EQ(j["joint_names"][0], "FL_hip_joint");
  ASSERT_EQ(d.frames.t_s.size(), 151u);
  const auto& f = j["frames"];
  EXPECT_EQ(f["t_s"].size(), 151u);
  EXPECT_EQ(f["base_p_W"].size(), 151u);
  EXPECT_EQ(f["base_q_WB"].size(), 151u);
  EXPECT_EQ(f["q_rad"].size(), 151u);
  EXPECT_EQ(f["q_rad"][10].size(), 12u);
  EXPECT_EQ(f["feet"].size(), 151u);
  EXPECT_EQ(f["feet"][0].size(), 4u);
  EXPECT_TRUE(f["feet"][0][0].contains("contact"));
  EXPECT_DOUBLE_EQ(f["dt_s"].get<double>(), 0.02);
  EXPECT_NEAR(f["base_p_W"][150][0].get<double>(), 0.5, 1e-4);
  const auto& t = j["terrain"];
  EXPECT_EQ(t["nx"], 61);
  EXPECT_EQ(t["heights_m"].size(), 61u * 31u);
  EXPECT_EQ(t["materials"].size(), 2u);
  EXPECT_EQ(t["materials"][1]["name"], "ice");
  EXPECT_EQ(t["materials"][1]["colour"], "#bfe3f5");
  const auto& dec = j["decisions"];
  EXPECT_EQ(dec["t_s"].size(), 15u);
  ASSERT_EQ(dec["series"].size(), 7u);
  EXPECT_EQ(dec["series"][6]["name"], "response_error");
  EXPECT_TRUE(dec["series"][6]["values"][0].is_null());
  EXPECT_EQ(j["goal_xy_m"], nlohmann::json::array({1.5, 0}));
}

TEST(ReplayPage, NoStringCanCloseTheDataElement) {
  ReplayData d = MakeSyntheticReplay(0.2);
  d.title = "</script><script>alert(1)</script> <!-- <SCRIPT>";
  d.decisions.series[0].name = "</ScRiPt >";
  d.mesh_files["package://x/</script>.stl"] = "solid";
  const std::string page = RenderReplayPage(d);
  // Exactly two elements end: the data and the app. Every '<' inside the
  // data is \u003c, so the data element holds all of the JSON.
  EXPECT_EQ(Count(page, "</script>"), 2u);
  const std::string data = EmbeddedData(page);
  EXPECT_EQ(data.find('<'), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(data);
  EXPECT_EQ(j["title"], d.title);
  EXPECT_EQ(j["decisions"]["series"][0]["name"], "</ScRiPt >");
  EXPECT_EQ(j["mesh_files"]["package://x/</script>.stl"], "c29saWQ=");  // base64("solid")
  // The title in <title> and <h1> is HTML-escaped.
  EXPECT_NE(page.find("<title>&lt;/script&gt;&lt;script&gt;alert(1)"), std::string::npos);
  EXPECT_EQ(Count(page, "<script"), 2u);
}

TEST(ReplayPage, IsOneFileWithTheAppInlined) {
  const std::string page = RenderReplayPage(MakeSyntheticReplay(0.2));
  EXPECT_EQ(page.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(page.find(std::string(replay_bundle::Js().substr(0, 200))), std::string::npos);
  EXPECT_NE(page.find(std::string(replay_bundle::Css().substr(0, 100))), std::string::npos);
  EXPECT_GT(replay_bundle::Js().size(), 300'000u);  // three.js and friends, minified
  EXPECT_EQ(replay_bundle::Js().find("</script"), std::string::npos);
  // Nothing is loaded from elsewhere: no external script, stylesheet or import.
  EXPECT_EQ(Count(page, "<script src"), 0u);
  EXPECT_EQ(Count(page, "<link"), 0u);
  EXPECT_EQ(Count(std::string(replay_bundle::Css()), "@import"), 0u);
  EXPECT_EQ(Count(page, "{{"), 0u);  // every placeholder filled
  EXPECT_NE(page.find("data-replay-ready=\"false\""), std::string::npos);
}

TEST(ReplayPage, RoundsFramesAndStaysSmallForThirtySeconds) {
  ReplayData d = MakeSyntheticReplay(30.0);
  ASSERT_EQ(d.frames.t_s.size(), 1501u);
  d.frames.base_p_W[1] = {0.123456789, -98765.4321, 1e-9};
  const std::string json = RenderReplayJson(d);
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["frames"]["base_p_W"][1].dump(), "[0.12346,-98765,0]");
  // 30 s at 50 Hz with feet and forces: well under the few-MB budget.
  EXPECT_LT(json.size(), 1'500'000u) << json.size();
  const std::string page = RenderReplayPage(d);
  EXPECT_LT(page.size(), json.size() + 1'000'000u);
}

TEST(ReplayPage, NonFiniteNumbersBecomeNull) {
  ReplayData d = MakeSyntheticReplay(1.0);
  d.frames.q_rad[0][3] = std::nan("");
  d.decisions.series[1].values[2] = std::numeric_limits<double>::infinity();
  const nlohmann::json j = nlohmann::json::parse(RenderReplayJson(d));
  EXPECT_TRUE(j["frames"]["q_rad"][0][3].is_null());
  EXPECT_TRUE(j["decisions"]["series"][1]["values"][2].is_null());
}

TEST(ReplayPage, RejectsInconsistentData) {
  const ReplayData good = MakeSyntheticReplay(0.2);
  auto rejects = [](ReplayData d, const std::string& needle) {
    try {
      RenderReplayPage(d);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted data that should name: " << needle;
  };
  {
    ReplayData d = good;
    d.frames.base_p_W.pop_back();
    rejects(d, "frames.base_p_W has 10 entries, expected 11");
  }
  {
    ReplayData d = good;
    d.frames.q_rad[3].pop_back();
    rejects(d, "frames.q_rad[3] has 11 angles");
  }
  {
    ReplayData d = good;
    d.terrain.heights_m.pop_back();
    rejects(d, "terrain.heights_m");
  }
  {
    ReplayData d = good;
    d.terrain.material_id[5] = 2;
    rejects(d, "terrain.material_id[5] = 2");
  }
  {
    ReplayData d = good;
    d.terrain.materials[0].colour = "green";
    rejects(d, "is not #rrggbb");
  }
  {
    ReplayData d = good;
    d.decisions.series[2].values.clear();
    rejects(d, "\"body_height_m\") has 0 values");
  }
  {
    ReplayData d = good;
    std::swap(d.frames.t_s[2], d.frames.t_s[3]);
    rejects(d, "frames.t_s[3]");
  }
  {
    ReplayData d = good;
    d.urdf_text = " \n";
    rejects(d, "urdf_text is empty");
  }
}

TEST(ReplayPage, EmbedsMeshFilesAsBase64) {
  const ReplayData d = MakeSyntheticReplay(0.2, /*with_meshes=*/true);
  const std::string stl = testing::BoxStl(0.4, 0.11, 0.13);
  ASSERT_EQ(stl.size(), 84u + 12u * 50u);  // binary STL: header, count, 12 triangles
  const nlohmann::json j = nlohmann::json::parse(RenderReplayJson(d));
  ASSERT_EQ(j["mesh_files"].size(), 1u);
  const std::string b64 = j["mesh_files"]["package://tracer_test/meshes/trunk.stl"];
  EXPECT_EQ(b64.size(), (stl.size() + 2) / 3 * 4);
  EXPECT_EQ(b64.substr(0, 24), "dHJhY2VyIHJlcGxheSB0ZXN0");  // "tracer replay test"
  EXPECT_NE(j["urdf_text"].get<std::string>().find("package://tracer_test/meshes/trunk.stl"), std::string::npos);
}

TEST(ReplayPage, DefaultTitleAndColours) {
  ReplayData d = MakeSyntheticReplay(0.2);
  d.context = "c3";
  d.terrain.materials[1].colour.clear();
  const nlohmann::json j = nlohmann::json::parse(RenderReplayJson(d));
  EXPECT_EQ(j["title"], "Episode 42: replay_synthetic / balanced / c3");
  EXPECT_EQ(j["terrain"]["materials"][1]["colour"].get<std::string>().size(), 7u);
}

TEST(ReplayPage, WritesIndexHtml) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_replay_write_" + std::to_string(::getpid())) / "a/b";
  const ReplayData d = MakeSyntheticReplay(0.2);
  WriteReplayPage(d, dir);
  std::ifstream in(dir / "index.html", std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), RenderReplayPage(d));
  fs::remove_all(dir.parent_path().parent_path());
}

}  // namespace
}  // namespace tracer::analysis

// The replay page in headless Chromium, from file:// with the network off:
// it loads without a script error, draws its first frame, and shows the
// robot elsewhere at t = 0.2 s than at t = 2.5 s (by the page's own probe:
// the robot's projected box and the canvas's pixels, read back with
// readPixels), and two screenshots differ. Chromium (Debian's) is driven by
// replay_browser.mjs with playwright-core from the build tree's
// node_modules. Skipped only when chromium is not installed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/replay/replay_page.h"
#include "browser_support.h"
#include "synthetic_replay.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;

using tracer::testing::FindChromium;
using tracer::testing::ReadFile;

std::vector<double> Numbers(const std::string& csv) {
  std::vector<double> v;
  std::stringstream s(csv);
  for (std::string x; std::getline(s, x, ',');) v.push_back(std::stod(x));
  return v;
}

struct Probe {
  double t = 0;
  std::vector<double> bbox;  // x0, y0, x1, y1 in canvas CSS pixels
  int cols = 0, rows = 0, cell = 0;
  std::vector<int> lum;  // cols * rows, row by row from the top
};

Probe ReadProbe(const nlohmann::json& body) {
  Probe p;
  p.t = std::stod(body.at("data-probe-t").get<std::string>());
  p.bbox = Numbers(body.at("data-robot-bbox").get<std::string>());
  const std::vector<double> g = Numbers(body.at("data-probe-grid").get<std::string>());
  p.cols = static_cast<int>(g.at(0));
  p.rows = static_cast<int>(g.at(1));
  p.cell = static_cast<int>(g.at(2));
  const std::string hex = body.at("data-probe-lum").get<std::string>();
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) p.lum.push_back(std::stoi(hex.substr(i, 2), nullptr, 16));
  return p;
}

std::string Attr(const nlohmann::json& body, const std::string& name) {
  return body.contains(name) ? body.at(name).get<std::string>() : "(absent)";
}

TEST(ReplayBrowser, LoadsDrawsAndMovesTheRobot) {
  const std::string chromium = FindChromium();
  if (chromium.empty())
    GTEST_SKIP() << "*** chromium is NOT installed: the replay page was NOT tested in a browser. "
                    "Run ./install_deps.sh (it installs chromium). ***";
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = fs::temp_directory_path() / ("tracer_replay_browser_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ReplayData data = testing::MakeSyntheticReplay(3.0);
  WriteReplayPage(data, dir, "page");
  WriteReplayPage(testing::MakeSyntheticReplay(3.0, /*with_meshes=*/true), dir, "mesh");
  const std::string n = std::to_string(data.frames.t_s.size());

  // One Chromium, three loads: the two times with the probe and the camera
  // fixed (follow=0; each also screenshotted, then the second clicked and
  // played), and the variant with an embedded and a missing mesh.
  const std::string page = (dir / "page/index.html").string(), mesh = (dir / "mesh/index.html").string();
  const nlohmann::json spec = {
      {{"name", "early"}, {"page", page}, {"hash", "t=0.2&paused&follow=0&probe"}},
      {{"name", "late"}, {"page", page}, {"hash", "t=2.5&paused&follow=0&probe"}, {"interact", true}},
      {{"name", "mesh"}, {"page", mesh}, {"hash", "t=1&paused&probe"}},
  };
  std::ofstream(dir / "loads.json") << spec.dump();
  const fs::path out = dir / "out.json", log = dir / "driver.log";
  const std::string cmd = std::string(TRACER_NODE) + " " + TRACER_SOURCE_DIR + "/tests/replay/replay_browser.mjs" +
                          " --modules " + TRACER_REPLAY_NODE_MODULES + " --chromium " + chromium + " --out " +
                          dir.string() + " --loads " + (dir / "loads.json").string() + " > " + out.string() +
                          " 2> " + log.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << ReadFile(log);
  const nlohmann::json loads = nlohmann::json::parse(ReadFile(out));
  ASSERT_EQ(loads.size(), spec.size());

  // 1. Every load: no script error or console error/warning, no request
  // left the page, ready with every frame known.
  for (const nlohmann::json& l : loads) {
    SCOPED_TRACE(l["name"].get<std::string>() + " #" + l["hash"].get<std::string>());
    EXPECT_FALSE(l.contains("wait_error")) << l.value("wait_error", "");
    // Chromium itself logs WebGL performance notes as console warnings
    // ("GL Driver Message (OpenGL, Performance, ...): GPU stall due to
    // ReadPixels", from the read-backs): not the page's.
    std::vector<std::string> console;
    for (const nlohmann::json& m : l["console"]) {
      const std::string s = m.get<std::string>();
      if (s.rfind("warning: [.WebGL-", 0) == 0 && s.find("GL Driver Message (OpenGL, Performance") != std::string::npos)
        continue;
      console.push_back(s);
    }
    EXPECT_EQ(console, std::vector<std::string>{}) << l["console"].dump(1);
    EXPECT_EQ(l["page_errors"], nlohmann::json::array()) << l["page_errors"].dump(1);
    EXPECT_EQ(l["requests"], nlohmann::json::array()) << "the page asked the network for " << l["requests"].dump(1);
    const nlohmann::json& body = l["body"];
    EXPECT_EQ(Attr(body, "data-replay-ready"), "true");
    EXPECT_EQ(Attr(body, "data-frames"), n);
    EXPECT_EQ(Attr(body, "data-replay-error"), "(absent)");
    // The page's own count of console.error / console.warn calls and
    // uncaught errors (src/console_hook.js).
    EXPECT_EQ(Attr(body, "data-console-errors"), "0") << Attr(body, "data-console-first");
    // The serialised DOM carries the same (as Chromium's --dump-dom would).
    const std::string dom = ReadFile(dir / (l["name"].get<std::string>() + ".dom.html"));
    EXPECT_NE(dom.find("data-replay-ready=\"true\""), std::string::npos);
    EXPECT_NE(dom.find("data-frames=\"" + n + "\""), std::string::npos);
    // The context name holds "</script><script>window.__injected=1</script>":
    // it is shown as text and never became an element.
    EXPECT_EQ(dom.find("<script>window.__injected"), std::string::npos);
    EXPECT_NE(dom.find("&lt;/script&gt;&lt;script&gt;window.__injected=1"), std::string::npos);
  }
  ASSERT_TRUE(loads[0]["body"].contains("data-probe-lum")) << "the probe did not run";
  ASSERT_TRUE(loads[1]["body"].contains("data-probe-lum")) << "the probe did not run";
  const Probe a = ReadProbe(loads[0]["body"]), b = ReadProbe(loads[1]["body"]);
  EXPECT_NEAR(a.t, 0.2, 1e-3);
  EXPECT_NEAR(b.t, 2.5, 1e-3);

  // 2. The robot is drawn (a box of sensible size inside the canvas) and,
  // with the camera fixed, has moved: the base walked 0.38 m forward.
  const double canvas_w = a.cols * a.cell;
  for (const Probe* p : {&a, &b}) {
    ASSERT_EQ(p->bbox.size(), 4u);
    EXPECT_GT(p->bbox[2] - p->bbox[0], 40.0);
    EXPECT_GT(p->bbox[3] - p->bbox[1], 40.0);
    EXPECT_GT(p->bbox[2], 0.0);
    EXPECT_LT(p->bbox[0], canvas_w);
    ASSERT_EQ(p->lum.size(), static_cast<std::size_t>(p->cols * p->rows));
  }
  ASSERT_EQ(a.cols, b.cols);
  ASSERT_EQ(a.rows, b.rows);
  const double shift = std::hypot((b.bbox[0] + b.bbox[2]) / 2 - (a.bbox[0] + a.bbox[2]) / 2,
                                  (b.bbox[1] + b.bbox[3]) / 2 - (a.bbox[1] + a.bbox[3]) / 2);
  EXPECT_GT(shift, 30.0) << "robot box at 0.2 s: " << Attr(loads[0]["body"], "data-robot-bbox")
                         << ", at 2.5 s: " << Attr(loads[1]["body"], "data-robot-bbox");

  // 3. The pixels: where the robot is (either box), many cells changed;
  // elsewhere the picture is still (same camera, same terrain).
  int inside = 0, inside_changed = 0, outside = 0, outside_changed = 0;
  auto in_box = [&](const std::vector<double>& box, int c, int r, int margin) {
    const double x0 = c * a.cell, x1 = x0 + a.cell, y0 = r * a.cell, y1 = y0 + a.cell;
    return x1 > box[0] - margin && x0 < box[2] + margin && y1 > box[1] - margin && y0 < box[3] + margin;
  };
  for (int r = 0; r < a.rows; ++r) {
    for (int c = 0; c < a.cols; ++c) {
      const bool changed = std::abs(a.lum[r * a.cols + c] - b.lum[r * a.cols + c]) >= 12;
      if (in_box(a.bbox, c, r, 0) || in_box(b.bbox, c, r, 0)) {
        ++inside;
        inside_changed += changed;
      } else if (!in_box(a.bbox, c, r, 3 * a.cell) && !in_box(b.bbox, c, r, 3 * a.cell)) {
        ++outside;
        outside_changed += changed;
      }
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GE(inside_changed, std::max(8, inside / 5))
      << inside_changed << " of " << inside << " cells changed where the robot is";
  EXPECT_LE(outside_changed, outside / 20) << outside_changed << " of " << outside << " cells changed elsewhere";

  // 4. Screenshots (kept with TRACER_KEEP_REPLAY_TEST=1 for a person to
  // look at): PNGs, of the drawn scene (a page without its 3-D view
  // compresses to ~80 kB, with it ~115 kB), and not the same picture.
  const std::string png_a = ReadFile(loads[0]["screenshot"].get<std::string>());
  const std::string png_b = ReadFile(loads[1]["screenshot"].get<std::string>());
  const std::string sig("\x89PNG\r\n\x1a\n", 8);
  EXPECT_EQ(png_a.substr(0, 8), sig);
  EXPECT_EQ(png_b.substr(0, 8), sig);
  EXPECT_GT(png_a.size(), 20'000u);
  EXPECT_NE(png_a, png_b);

  // 5. The controls: clicking a quarter of the way along a plot seeks to a
  // quarter of the episode (paused); playing moves time on; the button
  // pauses again.
  const nlohmann::json& click = loads[1]["after_click"];
  const double t_click = std::stod(Attr(click, "data-probe-t"));
  EXPECT_NEAR(t_click, 0.75, 0.25) << Attr(click, "time_label");
  const nlohmann::json& played = loads[1]["after_play"];
  EXPECT_GT(std::stod(Attr(played, "data-probe-t")), t_click + 0.02) << Attr(played, "time_label");
  EXPECT_NE(Attr(played, "play_label").find("Play"), std::string::npos) << "not paused again";

  // 6. Meshes: the embedded STL drawn, the missing DAE skipped (that link
  // falls back to its collision shape) without an error.
  EXPECT_EQ(Attr(loads[2]["body"], "data-meshes-loaded"), "1");
  EXPECT_EQ(Attr(loads[2]["body"], "data-meshes-missing"), "1");

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ replay   ] " << loads.size() << " loads in " << secs << " s (ready after";
  for (const nlohmann::json& l : loads) std::cout << " " << l["ready_ms"].get<int>() << " ms";
  std::cout << "); robot box moved " << shift << " px; " << inside_changed << "/" << inside
            << " robot cells changed, " << outside_changed << "/" << outside << " elsewhere; screenshots "
            << png_a.size() << " and " << png_b.size() << " bytes\n";
  if (std::getenv("TRACER_KEEP_REPLAY_TEST") == nullptr)
    fs::remove_all(dir);
  else
    std::cout << "[ replay   ] kept " << dir << "\n";
}

}  // namespace
}  // namespace tracer::analysis

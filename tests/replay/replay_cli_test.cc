// `tracer replay` on a stored walk: a real sweep (nmpc, a constant command,
// flat ground with an ice patch) is run with the CLI, the episode is
// re-simulated into a page with frames at 50 Hz and decisions equal to the
// stored ones, a changed spec is refused, and the page is loaded in headless
// Chromium (skipped, loudly, without it): ready, every frame, no script
// error, and the robot elsewhere at 0.3 s than at 2.5 s.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/replay/replay_episode.h"
#include "browser_support.h"

namespace {

namespace fs = std::filesystem;

using tracer::testing::FindChromium;
using tracer::testing::ReadFile;

int Shell(const std::string& cmd, const fs::path& log) {
  const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const char* kSpec = R"({
  "name": "replay_walk",
  "seed": 5,
  "robot": "go2",
  "task": {"goal_distance_m": 3, "timeout_s": 3},
  "execution": {"plugin": "nmpc"},
  "contexts": [{"name": "ice", "terrain": {"type": "flat", "seed": 1},
                "patches": [{"x_from_m": 0.4, "x_to_m": 0.9, "friction": 0.3}]}],
  "conditions": [{"name": "walk", "objective": {"plugin": "anchor"}, "interaction": {"plugin": "none"},
                  "strategy": {"plugin": "constant", "params": {"v_x_mps": 0.3}}}]
})";

class ReplayCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_replay_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "walk.json") << kSpec;
    tracer_ = std::string(TRACER_BINARY_DIR) + "/bin/tracer";
    ASSERT_EQ(Shell(tracer_ + " run " + (dir_ / "walk.json").string() + " --db " + (dir_ / "walk.sqlite").string() +
                      " -q -j 1",
                  dir_ / "run.log"),
              0)
        << ReadFile(dir_ / "run.log");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The replay command for the sweep's only episode (id from the database).
  int Replay(const std::string& out, const std::string& extra = "") {
    const fs::path ids = dir_ / "ids.txt";
    std::system(("sqlite3 " + (dir_ / "walk.sqlite").string() + " 'SELECT episode_id FROM episode' > " + ids.string())
                    .c_str());
    std::string id = ReadFile(ids);
    id.erase(id.find_last_not_of(" \n") + 1);
    return Shell(tracer_ + " replay --db " + (dir_ / "walk.sqlite").string() + " --episode " + id + " --out " + out +
                   " " + extra,
               dir_ / "replay.log");
  }

  nlohmann::json PageData(const fs::path& page) {
    const std::string html = ReadFile(page);
    const std::string open = "<script type=\"application/json\" id=\"replay-data\">";
    const std::size_t a = html.find(open), b = html.find("</script>", a);
    EXPECT_NE(a, std::string::npos);
    return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  }

  fs::path dir_;
  std::string tracer_;
};

TEST_F(ReplayCliTest, ReSimulatesTheStoredEpisodeAtFiftyHertz) {
  const fs::path out = dir_ / "page";
  ASSERT_EQ(Replay(out.string()), 0) << ReadFile(dir_ / "replay.log");
  EXPECT_NE(ReadFile(dir_ / "replay.log").find("decisions re-simulated equal to the stored ones"), std::string::npos);
  const nlohmann::json d = PageData(out / "index.html");
  const auto& t = d["frames"]["t_s"];
  // A 3 s episode (timeout) at 50 Hz, the reset frame included.
  ASSERT_GE(t.size(), 150u);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i].get<double>() - t[i - 1].get<double>(), 0.02, 1e-6);
  EXPECT_EQ(d["frames"]["q_rad"][0].size(), 12u);
  EXPECT_EQ(d["decisions"]["t_s"].size(), 15u);  // every 0.2 s of 3 s
  // The base walked forward, and stance feet carry the weight (≈ 15 kg · g).
  EXPECT_GT(d["frames"]["base_p_W"].back()[0].get<double>(), 0.4);
  double fz = 0;
  for (const auto& f : d["frames"]["feet"][100]) fz += f["f_W_N"][2].get<double>();
  EXPECT_GT(fz, 50.0);
  // The ice patch is a material of its own on the terrain grid.
  EXPECT_EQ(d["terrain"]["materials"].size(), 2u);
}

TEST_F(ReplayCliTest, RefusesASpecThatChangedSinceTheRun) {
  std::string spec = kSpec;
  spec.replace(spec.find("\"v_x_mps\": 0.3"), 14, "\"v_x_mps\": 0.2");
  std::ofstream(dir_ / "walk.json") << spec;
  EXPECT_EQ(Replay((dir_ / "page").string()), 1);
  const std::string log = ReadFile(dir_ / "replay.log");
  EXPECT_NE(log.find("is not the one experiment 'replay_walk' ran"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir_ / "page" / "index.html"));
}

TEST_F(ReplayCliTest, ReportAllLinksAReplayOfEachConditionsEpisode) {
  const fs::path out = dir_ / "report";
  ASSERT_EQ(Shell(tracer_ + " report all --db " + (dir_ / "walk.sqlite").string() + " --out " + out.string(),
                  dir_ / "report.log"),
            0)
      << ReadFile(dir_ / "report.log");
  const std::string html = ReadFile(out / "report.html");
  EXPECT_NE(html.find("<a href=\"replay/walk_ice/index.html\">walk on ice</a>"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "replay/walk_ice/index.html"));
  // With the spec gone the report still comes, and says why it has no replay.
  fs::remove(dir_ / "walk.json");
  ASSERT_EQ(Shell(tracer_ + " report all --db " + (dir_ / "walk.sqlite").string() + " --out " +
                      (dir_ / "report2").string(),
                  dir_ / "report.log"),
            0);
  const std::string without = ReadFile(dir_ / "report2/report.html");
  EXPECT_NE(without.find("No replay pages: "), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "report2/replay"));
}

TEST_F(ReplayCliTest, TheReplayedPageLoadsInChromiumAndTheRobotMoves) {
  const std::string chromium = FindChromium();
  if (chromium.empty())
    GTEST_SKIP() << "*** chromium is NOT installed: the replay of a stored episode was NOT tested in a browser. "
                    "Run ./install_deps.sh (it installs chromium). ***";
  ASSERT_EQ(Replay((dir_ / "page").string()), 0) << ReadFile(dir_ / "replay.log");
  const std::string n = std::to_string(PageData(dir_ / "page" / "index.html")["frames"]["t_s"].size());
  const std::string page = (dir_ / "page" / "index.html").string();
  const nlohmann::json loads = {{{"name", "early"}, {"page", page}, {"hash", "t=0.3&paused&follow=0&probe"}},
                                {{"name", "late"}, {"page", page}, {"hash", "t=2.5&paused&follow=0&probe"}}};
  std::ofstream(dir_ / "loads.json") << loads.dump();
  const std::string cmd = std::string(TRACER_NODE) + " " + TRACER_SOURCE_DIR + "/tests/replay/replay_browser.mjs" +
                          " --modules " + TRACER_REPLAY_NODE_MODULES + " --chromium " + chromium + " --out " +
                          dir_.string() + " --loads " + (dir_ / "loads.json").string() + " > " +
                          (dir_ / "out.json").string() + " 2> " + (dir_ / "driver.log").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(dir_ / "driver.log");
  const nlohmann::json got = nlohmann::json::parse(ReadFile(dir_ / "out.json"));
  ASSERT_EQ(got.size(), 2u);
  std::vector<double> centre_x;
  for (const nlohmann::json& l : got) {
    SCOPED_TRACE(l["name"].get<std::string>());
    EXPECT_EQ(l["page_errors"], nlohmann::json::array());
    EXPECT_EQ(l["requests"], nlohmann::json::array());
    const nlohmann::json& body = l["body"];
    EXPECT_EQ(body.value("data-replay-ready", ""), "true");
    EXPECT_EQ(body.value("data-frames", ""), n);
    EXPECT_EQ(body.value("data-console-errors", ""), "0") << body.value("data-console-first", "");
    std::stringstream bbox(body.value("data-robot-bbox", ""));
    std::vector<double> b;
    for (std::string x; std::getline(bbox, x, ',');) b.push_back(std::stod(x));
    ASSERT_EQ(b.size(), 4u);
    centre_x.push_back((b[0] + b[2]) / 2);
  }
  // Same fixed camera, the robot walked ≈ 0.6 m between the two times.
  EXPECT_GT(std::abs(centre_x[1] - centre_x[0]), 20.0);
  EXPECT_NE(ReadFile(got[0]["screenshot"].get<std::string>()), ReadFile(got[1]["screenshot"].get<std::string>()));
}

}  // namespace

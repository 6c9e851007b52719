// An experiment is what it says: its identity covers the files it reads and
// the plugins it loads, --resume refuses inputs that changed (naming which),
// reruns stored failures and reports the final state; files a spec names
// must be regular files under the size cap.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A copy of valid_minimal.json in its own folder, reading a copy of the
// robot and a command file, with copies of its plugins in plugins/.
class IdentityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_identity_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path src = TRACER_SOURCE_DIR;
    fs::copy_file(src / "experiments/robots/go2.urdf", dir_ / "robot.urdf");
    fs::create_directories(dir_ / "plugins");
    for (const char* p : {"tracer_constant.so", "tracer_anchor.so", "tracer_none.so", "tracer_joint_pd.so"})
      fs::copy_file(fs::path(TRACER_PLUGIN_DIR) / p, dir_ / "plugins" / p);
    std::ofstream(dir_ / "command.json") << R"({"v_x_mps": 0.2, "omega_z_radps": 0.0, "body_height_m": 0.27})";
    json spec = json::parse(std::ifstream(src / "tests/fixtures/specs/valid_minimal.json"));
    spec["robot"] = "robot.urdf";
    spec["conditions"][1]["strategy"] = {{"plugin", "constant"}, {"params", {{"file", "command.json"}}}};
    std::ofstream(dir_ / "spec.json") << spec.dump(2);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunSummary Run(bool resume, double budget_s = 1800.0) {
    PluginRegistry registry{{dir_ / "plugins"}};
    const ExperimentSpec spec = LoadSpec(dir_ / "spec.json", {}, registry);
    RunOptions o;
    o.db = dir_ / "r.sqlite";
    o.jobs = 2;
    o.resume = resume;
    o.episode_budget_s = budget_s;
    return RunSweep(spec, registry, o);
  }

  // The message of the InputError a resume throws, or "" when it runs.
  std::string ResumeError() {
    try {
      Run(true);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  static void Append(const fs::path& f, const std::string& text) { std::ofstream(f, std::ios::app) << text; }

  fs::path dir_;
};

TEST_F(IdentityTest, IdentityCoversEveryInputFileAndPlugin) {
  PluginRegistry registry{{dir_ / "plugins"}};
  const ExperimentSpec a = LoadSpec(dir_ / "spec.json", {}, registry);
  std::set<std::string> pointers;
  for (const InputFile& f : a.input_files) pointers.insert(f.pointer);
  EXPECT_EQ(pointers, (std::set<std::string>{"/robot", "/conditions/1/strategy/params/file"}));
  EXPECT_EQ(a.plugin_sha256.count("constant"), 1u);
  EXPECT_EQ(a.plugin_sha256.count("joint_pd"), 1u);
  Append(dir_ / "command.json", " ");
  PluginRegistry again{{dir_ / "plugins"}};
  const ExperimentSpec b = LoadSpec(dir_ / "spec.json", {}, again);
  EXPECT_EQ(a.hash, b.hash) << "the spec text did not change";
  EXPECT_NE(a.identity_hash, b.identity_hash) << "a file it reads did";
}

TEST_F(IdentityTest, ResumeRefusesAChangedRobotCommandFileOrPluginAndSaysWhich) {
  ASSERT_EQ(Run(false).ran, 4);
  EXPECT_EQ(ResumeError(), "") << "same inputs: resume runs (and has nothing to do)";

  const std::string robot = fs::path(dir_ / "robot.urdf").string();
  fs::copy_file(robot, dir_ / "robot.keep");
  Append(robot, "<!-- edited -->\n");
  std::string why = ResumeError();
  EXPECT_NE(why.find("run with other inputs"), std::string::npos) << why;
  EXPECT_NE(why.find("/robot (" + robot + "): stored sha256"), std::string::npos) << why;
  fs::rename(dir_ / "robot.keep", robot);

  Append(dir_ / "command.json", "\n");
  why = ResumeError();
  EXPECT_NE(why.find("/conditions/1/strategy/params/file"), std::string::npos) << why;
  EXPECT_EQ(why.find("/robot"), std::string::npos) << "the robot was restored: " << why;

  std::ofstream(dir_ / "command.json", std::ios::trunc)
      << R"({"v_x_mps": 0.2, "omega_z_radps": 0.0, "body_height_m": 0.27})";
  Append(dir_ / "plugins" / "tracer_constant.so", std::string(16, '\0'));  // a rebuilt plugin: other bytes
  why = ResumeError();
  EXPECT_NE(why.find("plugin 'constant': stored sha256"), std::string::npos) << why;
}

TEST_F(IdentityTest, ResumeRerunsStoredFailuresAndTheExitStateIsTheDatabases) {
  // A budget no episode can meet: every episode is stored as timed out.
  const RunSummary first = Run(false, 1e-6);
  EXPECT_EQ(first.ran, 4);
  EXPECT_EQ(first.unfinished, 4);
  // Resuming with the same impossible budget reruns them and they still fail.
  const RunSummary again = Run(true, 1e-6);
  EXPECT_EQ(again.rerun, 4);
  EXPECT_EQ(again.unfinished, 4) << "a resume that still fails must not report success";
  // With a sane budget the resume replaces them; the database then equals a
  // run that never failed, in every table.
  const RunSummary fixed = Run(true);
  EXPECT_EQ(fixed.rerun, 4);
  EXPECT_EQ(fixed.ran, 4);
  EXPECT_EQ(fixed.unfinished, 0);
  const fs::path clean = dir_ / "clean.sqlite";
  {
    PluginRegistry registry{{dir_ / "plugins"}};
    const ExperimentSpec spec = LoadSpec(dir_ / "spec.json", {}, registry);
    RunOptions o;
    o.db = clean;
    o.jobs = 1;
    RunSweep(spec, registry, o);
  }
  for (const std::string& t : testing::ResultTables())
    EXPECT_EQ(testing::DumpTable(dir_ / "r.sqlite", t), testing::DumpTable(clean, t)) << t;
}

// A spec naming `path` for the robot; returns the validation message.
std::string RobotError(const fs::path& dir, const std::string& robot_path) {
  json spec = json::parse(std::ifstream(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/valid_minimal.json"));
  spec["robot"] = robot_path;
  std::ofstream(dir / "robot_spec.json", std::ios::trunc) << spec.dump();
  PluginRegistry registry{{dir / "plugins"}};
  try {
    LoadSpec(dir / "robot_spec.json", {}, registry);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

TEST_F(IdentityTest, FifosDevicesDirectoriesAndHugeFilesAreRefusedAtOnce) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  {
    std::ofstream big(dir_ / "big.urdf");
    big.seekp(65ll << 20);  // sparse: above the 64 MiB cap without using the disk
    big << '>';
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string fifo = RobotError(dir_, (dir_ / "fifo").string());
  const std::string zero = RobotError(dir_, "/dev/zero");
  const std::string folder = RobotError(dir_, dir_.string());
  const std::string big = RobotError(dir_, (dir_ / "big.urdf").string());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_NE(fifo.find("/robot: expected a robot URDF: a regular file of at most 64 MiB"), std::string::npos) << fifo;
  EXPECT_NE(fifo.find("a FIFO (named pipe)"), std::string::npos) << fifo;
  EXPECT_NE(zero.find("a device, not a regular file"), std::string::npos) << zero;
  EXPECT_NE(folder.find("a directory, not a regular file"), std::string::npos) << folder;
  EXPECT_NE(big.find("above the 64 MiB cap"), std::string::npos) << big;

  // The same for a plugin's file parameter, with its JSON pointer.
  PluginRegistry registry{{dir_ / "plugins"}};
  try {
    LoadSpec(dir_ / "spec.json", {"conditions.1.strategy.params.file=/dev/zero"}, registry);
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/conditions/1/strategy/params/file: expected a regular file of at most 64 MiB"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("a device"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace tracer

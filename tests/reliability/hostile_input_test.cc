// The hostile-input catalogue of the commands beyond the spec
// (docs/reliability.md, "Hostile input on the commands"): each case is what
// a careless or hostile user does, run through the `tracer` binary, with the
// exit code, the exact fragment of the message it must print, and what must
// not have changed on disk.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/sha256.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kTracer = std::string(TRACER_BINARY_DIR) + "/bin/tracer";
const fs::path kSource = TRACER_SOURCE_DIR;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

struct Outcome {
  int rc = -1;
  std::string out;  // stdout and stderr together
};

// `args` run in `cwd` with a shell (so tests can pass environment variables
// and `timeout`); a FIFO must never block, hence the timeout around it.
Outcome Tracer(const std::string& args, const fs::path& cwd, const std::string& env = "") {
  const fs::path log = fs::temp_directory_path() / ("tracer_hostile_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = "cd '" + cwd.string() + "' && " + env + " timeout 120 " + kTracer + " " + args + " > '" +
                          log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  Outcome o{WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(log)};
  fs::remove(log);
  return o;
}

void Sql(const fs::path& db, const std::string& sql) {
  sqlite3* c = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &c), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(c, sql.c_str(), nullptr, nullptr, &err);
  const std::string why = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(c);
  ASSERT_EQ(rc, SQLITE_OK) << why;
}

#define EXPECT_REFUSED(outcome, rc_wanted, fragment)                                   \
  do {                                                                                 \
    const Outcome _o = (outcome);                                                      \
    EXPECT_EQ(_o.rc, rc_wanted) << _o.out;                                             \
    EXPECT_NE(_o.out.find(fragment), std::string::npos) << "want: " << (fragment) << "\ngot: " << _o.out; \
  } while (0)

// One folder for the whole suite: a robot, a tiny joint-PD sweep (two flat
// contexts, Balanced and Motion anchors with a constant Strategy) run twice
// with other seeds: a training and a validation "database".
class HostileInputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tracer_hostile_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(kSource / "experiments/robots/go2.urdf", dir_ / "go2.urdf");
    WriteFile(dir_ / "sweep.json", SweepSpec("go2.urdf").dump(1));
    ASSERT_EQ(Tracer("run sweep.json --db train.sqlite -q", dir_).rc, 0);
    ASSERT_EQ(Tracer("run sweep.json --set seed=6 --db validation.sqlite -q", dir_).rc, 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static json SweepSpec(const std::string& robot) {
    const json beta_bal = {0.3333333333333333, 0.3333333333333333, 0.3333333333333334};
    return {{"name", "hostile"},
            {"seed", 5},
            {"robot", robot},
            {"task", {{"goal_distance_m", 1.0}, {"timeout_s", 0.6}}},
            {"execution", {{"plugin", "joint_pd"}}},
            {"contexts", json::array({{{"name", "a"}, {"terrain", {{"type", "flat"}}}},
                                      {{"name", "b"}, {"terrain", {{"type", "flat"}}}, {"friction", 0.8}}})},
            {"condition_defaults", {{"interaction", {{"plugin", "none"}}}, {"strategy", {{"plugin", "constant"}}}}},
            {"conditions",
             json::array({{{"name", "balanced"}, {"role", "balanced"},
                           {"objective", {{"plugin", "anchor"}, {"params", {{"beta", beta_bal}}}}}},
                          {{"name", "motion"}, {"role", "anchor:motion"},
                           {"objective", {{"plugin", "anchor"}, {"params", {{"beta", {0.7, 0.15, 0.15}}}}}}}})}};
  }

  // A copy of the shipped Go2 whose trunk has one mesh visual `filename`.
  static void RobotWithMesh(const fs::path& urdf, const std::string& filename) {
    std::string text = ReadFile(kSource / "experiments/robots/go2.urdf");
    const std::string open = "<link name=\"base\">";
    text.replace(text.find(open), open.size(),
                 open + "<visual><geometry><mesh filename=\"" + filename + "\"/></geometry></visual>");
    WriteFile(urdf, text);
  }

  static json ObjectiveFit(const std::string& output) {
    return {{"name", "f"}, {"train_db", "train.sqlite"}, {"validation_db", "validation.sqlite"},
            {"output", output}, {"preferences", {{0.7, 0.15, 0.15}}}};
  }

  static fs::path dir_;
};
fs::path HostileInputTest::dir_;

// ---- files a replay page embeds -------------------------------------------

TEST_F(HostileInputTest, AMeshOutsideTheRobotsPackageIsRefusedAtValidation) {
  RobotWithMesh(dir_ / "environ.urdf", "/proc/self/environ");
  WriteFile(dir_ / "environ.json", SweepSpec("environ.urdf").dump());
  EXPECT_REFUSED(Tracer("validate environ.json", dir_), 1,
                 "/robot: expected mesh files inside the robot's package folders, each at most 16 MiB, found "
                 "environ.urdf: mesh '/proc/self/environ': an absolute path outside the robot's package folders");
  RobotWithMesh(dir_ / "escape.urdf", "package://x/../../../../etc/passwd");
  WriteFile(dir_ / "escape.json", SweepSpec("escape.urdf").dump());
  EXPECT_REFUSED(Tracer("validate escape.json", dir_), 1, "mesh 'package://x/../../../../etc/passwd': resolves to");
}

TEST_F(HostileInputTest, AMeshAboveTheCapIsRefused) {
  fs::create_directories(dir_ / "big");
  {
    std::ofstream big(dir_ / "big/huge.stl");
    big.seekp((16 << 20) + 1);
    big.put('x');
  }
  RobotWithMesh(dir_ / "big/robot.urdf", "huge.stl");
  WriteFile(dir_ / "big/spec.json", SweepSpec("robot.urdf").dump());
  EXPECT_REFUSED(Tracer("validate spec.json", dir_ / "big"), 1, "a file of 16 MiB, above the 16 MiB cap");
}

TEST_F(HostileInputTest, AMeshIsPartOfTheInputsAndASwappedOneIsNotReplayed) {
  const fs::path d = dir_ / "mesh";
  fs::create_directories(d / "meshes");
  WriteFile(d / "meshes/trunk.stl", "solid trunk");
  RobotWithMesh(d / "robot.urdf", "meshes/trunk.stl");
  WriteFile(d / "spec.json", SweepSpec("robot.urdf").dump());
  ASSERT_EQ(Tracer("run spec.json --db m.sqlite -q --contexts a --conditions balanced", d).rc, 0);
  ASSERT_EQ(Tracer("replay --db m.sqlite --episode 10000001 --out page", d).rc, 0);
  EXPECT_NE(ReadFile(d / "page/index.html").find("\"meshes/trunk.stl\":\"c29saWQgdHJ1bms=\""), std::string::npos);
  WriteFile(d / "meshes/trunk.stl", "solid other");
  EXPECT_REFUSED(Tracer("replay --db m.sqlite --episode 10000001 --out page2", d), 1,
                 "the input file at /robot mesh meshes/trunk.stl changed since the run");
  EXPECT_FALSE(fs::exists(d / "page2"));
}

// ---- outputs that name inputs ---------------------------------------------

// The counterfactual episodes of a diagnosis go into a database of their
// own: naming the study's (by another spelling too) is refused before
// anything runs, and the study's database is left as it was.
TEST_F(HostileInputTest, ADiagnosisIntoTheStudysOwnDatabaseIsRefused) {
  const std::string before = ReadFile(dir_ / "train.sqlite");
  EXPECT_REFUSED(Tracer("diagnose --db train.sqlite --counterfactual-db ./train.sqlite", dir_), 1,
                 "is the study's own database");
  EXPECT_EQ(ReadFile(dir_ / "train.sqlite"), before);
}

// The rule list's thresholds are scored on labels of the same fault study:
// labels of another study (cases it does not have) are refused, naming the
// file and the case, rather than scored as "not listed"; labels that are no
// diagnosis JSON are refused naming the file.
TEST_F(HostileInputTest, RuleListLabelsOfAnotherStudyAreRefused) {
  WriteFile(dir_ / "labels.json", R"([{"condition": "motion.fault_strategy", "context": "c1", "injected": "strategy",
                                       "injected_status": "lost"}])");
  EXPECT_REFUSED(Tracer("report diagnose-thresholds --db train.sqlite --labels labels.json", dir_), 1,
                 "labels.json: labels case (motion.fault_strategy, c1), which experiment");
  WriteFile(dir_ / "labels_md.json", "# Interventional diagnosis\n");
  EXPECT_REFUSED(Tracer("report diagnose-thresholds --db train.sqlite --labels labels_md.json --choose", dir_), 1,
                 "labels_md.json: expected the JSON list of `tracer diagnose --format json`, found no valid JSON");
}

TEST_F(HostileInputTest, AFitWhoseOutputIsItsTrainingDatabaseIsRefusedAndTheDatabaseKept) {
  const std::string before = Sha256FileHex(dir_ / "train.sqlite");
  WriteFile(dir_ / "fit_self.json", ObjectiveFit("train.sqlite").dump());
  EXPECT_REFUSED(Tracer("fit objective fit_self.json", dir_), 1,
                 "fit_self.json: /output: train.sqlite: refusing to write the model there: it is an input of this "
                 "command (train.sqlite)");
  json interaction = ObjectiveFit("validation.sqlite");
  interaction.erase("preferences");
  WriteFile(dir_ / "fit_self_i.json", interaction.dump());
  EXPECT_REFUSED(Tracer("fit interaction fit_self_i.json", dir_), 1,
                 "refusing to write the model there: it is an input of this command");
  EXPECT_EQ(Sha256FileHex(dir_ / "train.sqlite"), before);
}

TEST_F(HostileInputTest, AFitOutputHoldingAnotherKindOfFileIsRefused) {
  WriteFile(dir_ / "notes.txt", "my notes\n");
  WriteFile(dir_ / "fit_notes.json", ObjectiveFit("notes.txt").dump());
  EXPECT_REFUSED(Tracer("fit objective fit_notes.json", dir_), 1,
                 "refusing to write the model there: it holds another kind of file (not JSON)");
  EXPECT_EQ(ReadFile(dir_ / "notes.txt"), "my notes\n");
  ASSERT_EQ(::mkfifo((dir_ / "out.fifo").c_str(), 0600), 0);
  WriteFile(dir_ / "fit_fifo_out.json", ObjectiveFit("out.fifo").dump());
  EXPECT_REFUSED(Tracer("fit objective fit_fifo_out.json", dir_), 1,
                 "refusing to write the model there: a FIFO (named pipe), not a regular file");
}

TEST_F(HostileInputTest, AFitWhoseValidationIsItsTrainingDatabaseIsRefused) {
  json fit = ObjectiveFit("m.json");
  fit["validation_db"] = "./train.sqlite";
  WriteFile(dir_ / "fit_same.json", fit.dump());
  EXPECT_REFUSED(Tracer("fit objective fit_same.json", dir_), 1,
                 "/validation_db: expected a database other than train_db (choices are made on validation data)");
}

// ---- files that are not regular files ---------------------------------------

TEST_F(HostileInputTest, AFitSpecOrDatabaseThatIsNotARegularFileIsRefusedAtOnce) {
  ASSERT_EQ(::mkfifo((dir_ / "spec.fifo").c_str(), 0600), 0);
  EXPECT_REFUSED(Tracer("fit objective spec.fifo", dir_), 1,
                 "spec.fifo: cannot read the fit spec: a FIFO (named pipe), not a regular file");
  EXPECT_REFUSED(Tracer("fit objective /dev/zero", dir_), 1, "/dev/zero: cannot read the fit spec: a device");
  ASSERT_EQ(::mkfifo((dir_ / "db.fifo").c_str(), 0600), 0);
  json fit = ObjectiveFit("m.json");
  fit["train_db"] = "db.fifo";
  WriteFile(dir_ / "fit_db_fifo.json", fit.dump());
  EXPECT_REFUSED(Tracer("fit objective fit_db_fifo.json", dir_), 1,
                 "db.fifo: expected a calibration sweep's result database (tracer run), found a FIFO (named pipe)");
}

TEST_F(HostileInputTest, AFitSpecThatIsNotJsonSaysWhere) {
  WriteFile(dir_ / "broken_fit.json", "{\"name\": \"f\",\n  \"train_db\": }");
  EXPECT_REFUSED(Tracer("fit objective broken_fit.json", dir_), 1,
                 "broken_fit.json: not JSON (an objective fit spec): parse error at line 2, column 15: syntax error "
                 "while parsing value - unexpected '}'; expected '[', '{', or a literal");
}

TEST_F(HostileInputTest, ARobotNamedOnTheSearchPathMustBeARegularFile) {
  const fs::path robots = dir_ / "robots";
  fs::create_directories(robots);
  json spec = SweepSpec("go2");
  WriteFile(dir_ / "named.json", spec.dump());
  const std::string env = "TRACER_ROBOT_PATH='" + robots.string() + "'";
  ASSERT_EQ(::mkfifo((robots / "go2.urdf").c_str(), 0600), 0);
  EXPECT_REFUSED(Tracer("validate named.json", dir_, env), 1, "go2.urdf): a FIFO (named pipe), not a regular file");
  fs::remove(robots / "go2.urdf");
  fs::create_symlink("/dev/zero", robots / "go2.urdf");
  EXPECT_REFUSED(Tracer("validate named.json", dir_, env), 1, "go2.urdf): a device, not a regular file");
  fs::remove(robots / "go2.urdf");
  fs::create_directories(robots / "go2.urdf");
  EXPECT_REFUSED(Tracer("validate named.json", dir_, env), 1, "go2.urdf): a directory, not a regular file");
  fs::remove_all(robots);
}

TEST_F(HostileInputTest, AnEmptyRobotIsRefusedBeforeAnythingIsWritten) {
  WriteFile(dir_ / "empty_robot.json", SweepSpec("").dump());
  EXPECT_REFUSED(Tracer("validate empty_robot.json", dir_), 1,
                 "/robot: expected a robot URDF path relative to the spec, or a robot name (go2, aliengo), found an "
                 "empty string");
  EXPECT_REFUSED(Tracer("run empty_robot.json --db empty_robot.sqlite", dir_), 1, "found an empty string");
  EXPECT_FALSE(fs::exists(dir_ / "empty_robot.sqlite"));
}

// ---- URDFs shaped to exhaust the stack --------------------------------------

TEST_F(HostileInputTest, DeepOrHugeUrdfsAreRefusedWithoutCrashing) {
  std::string chain = "<robot name=\"chain\">";
  for (int i = 0; i < 10000; ++i) chain += "<link name=\"l" + std::to_string(i) + "\"/>";
  for (int i = 0; i + 1 < 10000; ++i)
    chain += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"l" + std::to_string(i) +
             "\"/><child link=\"l" + std::to_string(i + 1) + "\"/></joint>";
  WriteFile(dir_ / "chain.urdf", chain + "</robot>");
  WriteFile(dir_ / "chain.json", SweepSpec("chain.urdf").dump());
  EXPECT_REFUSED(Tracer("validate chain.json", dir_), 1, "10000 links and 9999 joints, above the limit of 1000 each");
  std::string nested = "<robot name=\"n\">";
  for (int i = 0; i < 100000; ++i) nested += "<a>";
  for (int i = 0; i < 100000; ++i) nested += "</a>";
  WriteFile(dir_ / "nested.urdf", nested + "</robot>");
  WriteFile(dir_ / "nested.json", SweepSpec("nested.urdf").dump());
  EXPECT_REFUSED(Tracer("validate nested.json", dir_), 1, "XML nested deeper than 64 elements (line 1)");
}

// ---- stored values a fit must not trust -------------------------------------

TEST_F(HostileInputTest, NonFiniteOrMissingStoredOutcomesAreRefusedByTheFits) {
  fs::copy_file(dir_ / "train.sqlite", dir_ / "inf.sqlite", fs::copy_options::overwrite_existing);
  Sql(dir_ / "inf.sqlite", "UPDATE decision_response SET r_power_W = 9e999 WHERE step = 1");
  json fit = {{"name", "f"}, {"train_db", "inf.sqlite"}, {"validation_db", "validation.sqlite"}, {"output", "i.json"}};
  WriteFile(dir_ / "fit_inf.json", fit.dump());
  EXPECT_REFUSED(Tracer("fit interaction fit_inf.json", dir_), 1,
                 "step 1: r_power_W: expected a finite number, found +inf");
  EXPECT_FALSE(fs::exists(dir_ / "i.json"));

  fs::copy_file(dir_ / "train.sqlite", dir_ / "null.sqlite", fs::copy_options::overwrite_existing);
  Sql(dir_ / "null.sqlite",
      "UPDATE episode SET outcome = 'goal', success = 1, completion_time_s = 1, attitude_rms_rad = 0.01, "
      "energy_J = 10; UPDATE episode SET energy_J = NULL WHERE episode_id = 10000002");
  json objective = ObjectiveFit("o.json");
  objective["train_db"] = "null.sqlite";
  WriteFile(dir_ / "fit_null.json", objective.dump());
  EXPECT_REFUSED(Tracer("fit objective fit_null.json", dir_), 1,
                 "null.sqlite: episode 10000002 (balanced in b): energy_J: expected a finite number >= 0, found NULL");
}

TEST_F(HostileInputTest, IntegersThatWouldWrapAreRefused) {
  json fit = {{"name", "f"}, {"train_db", "train.sqlite"}, {"validation_db", "validation.sqlite"}, {"output", "i.json"},
              {"candidates", {{"history_intervals", {4294967297}}}}};
  WriteFile(dir_ / "fit_k.json", fit.dump());
  EXPECT_REFUSED(Tracer("fit interaction fit_k.json", dir_), 1,
                 "/candidates/history_intervals/0: expected an integer in [1, 1000], found 4294967297");
  json objective = ObjectiveFit("o.json");
  objective["candidates"] = {{"model_class", {"knn"}}, {"neighbours", {-4294967295}}};
  WriteFile(dir_ / "fit_n.json", objective.dump());
  EXPECT_REFUSED(Tracer("fit objective fit_n.json", dir_), 1,
                 "/candidates/neighbours/0: expected an integer in [1, 100000], found -4294967295");
  EXPECT_REFUSED(Tracer("replay --db train.sqlite --episode 99999999999999999999999 --out p", dir_), 1,
                 "--episode: expected an integer in [1, 9223372036854775807], found '99999999999999999999999'");
  EXPECT_REFUSED(Tracer("report table1 --db train.sqlite --experiment-id 99999999999999999999999", dir_), 2,
                 "--experiment-id: expected a 64-bit integer, found '99999999999999999999999'");
}

// ---- model files a spec names --------------------------------------------------

TEST_F(HostileInputTest, ModelFilesWithBadNumbersAreRefusedWithTheFileAndPointer) {
  json model = json::parse(ReadFile(kSource / "experiments/interaction/models/go2_interaction.json"));
  model["ridge_lambda"] = "abc";
  WriteFile(dir_ / "lambda.json", model.dump());
  json spec = SweepSpec("go2.urdf");
  spec["conditions"][0]["interaction"] = {{"plugin", "history"}, {"params", {{"file", "lambda.json"}}}};
  WriteFile(dir_ / "lambda_spec.json", spec.dump());
  EXPECT_REFUSED(Tracer("validate lambda_spec.json", dir_), 1,
                 "found lambda.json: /ridge_lambda: expected a finite number >= 0, found \"abc\"");

  json regret = json::parse(ReadFile(kSource / "experiments/calibration/models/go2_regret.json"));
  json tiny_scale = regret;
  tiny_scale["feature_scale"][0] = 1e-320;
  WriteFile(dir_ / "scale.json", tiny_scale.dump());
  json huge_k = regret;
  huge_k["neighbours"] = 1e300;
  WriteFile(dir_ / "k.json", huge_k.dump());
  json long_list = regret;
  long_list["feasible"] = json::array();
  for (int i = 0; i < 5000; ++i) long_list["feasible"].push_back(true);
  WriteFile(dir_ / "long.json", long_list.dump());
  for (const auto& [file, fragment] :
       std::vector<std::pair<std::string, std::string>>{
           {"scale.json", "/feature_scale/0: expected a scale in [1e-12, 1e12], found 1e-320"},
           {"k.json", "/neighbours: expected an integer in [1, 100000], found 1e+300"},
           {"long.json", "/feasible: expected 25 booleans (one per candidate), found [true,true,"}}) {
    SCOPED_TRACE(file);
    json s = SweepSpec("go2.urdf");
    s["conditions"][0]["objective"] = {{"plugin", "calibrated"}, {"params", {{"file", file}}}};
    WriteFile(dir_ / ("spec_" + file), s.dump());
    const Outcome o = Tracer("validate spec_" + file, dir_);
    EXPECT_REFUSED(o, 1, fragment);
    EXPECT_LT(o.out.size(), 1500u) << "a message that repeats the whole value";
  }
}

// ---- replays ------------------------------------------------------------------

class HostileReplayTest : public HostileInputTest {
 protected:
  // The faults spec with the fixture Strategy that segfaults, aborts or
  // hangs on purpose: the crashing episodes are stored failed.
  static void SetUpTestSuite() {
    HostileInputTest::SetUpTestSuite();
    fs::copy_file(kSource / "tests/fixtures/specs/faults.json", dir_ / "faults_src.json");
    json spec = json::parse(ReadFile(dir_ / "faults_src.json"));
    spec["robot"] = "go2.urdf";
    for (json& c : spec["conditions"])
      c["strategy"]["path"] = (fs::path(TRACER_BINARY_DIR) / "tests/fixture_plugins/tracer_faulty_strategy.so").string();
    WriteFile(dir_ / "faults.json", spec.dump(1));
    ASSERT_EQ(Tracer("run faults.json --db faults.sqlite -q --episode-budget-s 2", dir_).rc, 1);
  }
};

TEST_F(HostileReplayTest, ACrashingOrHangingEpisodeGivesAMessageNamingIt) {
  EXPECT_REFUSED(Tracer("replay --db faults.sqlite --episode 10000002 --out crash", dir_), 1,
                 "faults.sqlite: episode 10000002 (segfault on flat) cannot be replayed: its re-simulation ended "
                 "failed: worker process killed by signal SIGSEGV (Segmentation fault) while in strategy layer");
  EXPECT_REFUSED(Tracer("replay --db faults.sqlite --episode 10000003 --out crash", dir_), 1,
                 "killed by signal SIGABRT (Aborted)");
  EXPECT_REFUSED(Tracer("replay --db faults.sqlite --episode 10000005 --out crash --episode-budget-s 1", dir_), 1,
                 "episode 10000005 (hang on flat) cannot be replayed: its re-simulation ended timeout: exceeded the "
                 "per-episode wall-clock budget of 1 s");
  EXPECT_FALSE(fs::exists(dir_ / "crash/index.html"));
}

TEST_F(HostileReplayTest, ReportAllFromAnotherFolderWritesTheRestAndSaysWhichReplaysAreMissing) {
  fs::create_directories(dir_ / "elsewhere");
  ASSERT_EQ(Tracer("report all --db ../faults.sqlite --out ../faults_report", dir_ / "elsewhere").rc, 0);
  const std::string html = ReadFile(dir_ / "faults_report/report.html");
  EXPECT_TRUE(fs::exists(dir_ / "faults_report/replay/none_flat/index.html"));  // found through spec_path
  EXPECT_NE(html.find("no replay: stored failed: worker process killed by signal SIGSEGV"), std::string::npos);
  EXPECT_NE(html.find("no replay: stored timeout: exceeded the per-episode wall-clock budget of 2 s"),
            std::string::npos);
}

TEST_F(HostileReplayTest, AReplayWritesOnlyInsideItsFolder) {
  WriteFile(dir_ / "victim.txt", "keep me\n");
  fs::create_directories(dir_ / "planted");
  fs::create_symlink(dir_ / "victim.txt", dir_ / "planted/index.html");
  EXPECT_REFUSED(Tracer("replay --db faults.sqlite --episode 10000001 --out planted", dir_), 1,
                 "planted/index.html: refusing to write the replay page");
  EXPECT_EQ(ReadFile(dir_ / "victim.txt"), "keep me\n");
  // report all with a planted replay folder: the report is written, the
  // replay is not, and the report says why.
  fs::create_directories(dir_ / "planted_report");
  fs::create_directories(dir_ / "victim_dir");
  fs::create_symlink(dir_ / "victim_dir", dir_ / "planted_report/replay");
  ASSERT_EQ(Tracer("report all --db faults.sqlite --out planted_report", dir_).rc, 0);
  EXPECT_TRUE(fs::is_empty(dir_ / "victim_dir"));
  EXPECT_NE(ReadFile(dir_ / "planted_report/report.html").find("through a symbolic link"), std::string::npos);
}

// ---- commands ------------------------------------------------------------------

TEST_F(HostileInputTest, AMistypedCommandGetsDidYouMean) {
  EXPECT_REFUSED(Tracer("rnu sweep.json", dir_), 2, "unknown command 'tracer rnu' (did you mean 'run'?)");
  EXPECT_REFUSED(Tracer("report tabel1 --db train.sqlite", dir_), 2,
                 "unknown command 'tracer report tabel1' (did you mean 'table1'?)");
}

TEST_F(HostileInputTest, AReportOfAStudyWithContextsWithoutEpisodesStillComes) {
  // The study ran only context a; the oracle sweep holds both (its outcomes
  // made goal-reaching, as a calibration sweep's are).
  ASSERT_EQ(Tracer("run sweep.json --db partial.sqlite -q --contexts a", dir_).rc, 0);
  fs::copy_file(dir_ / "validation.sqlite", dir_ / "oracle.sqlite", fs::copy_options::overwrite_existing);
  Sql(dir_ / "oracle.sqlite",
      "UPDATE episode SET outcome = 'goal', success = 1, completion_time_s = 1 + episode_id % 3, "
      "attitude_rms_rad = 0.01, energy_J = 10");
  const Outcome o = Tracer("report calibration --db partial.sqlite --oracle oracle.sqlite", dir_);
  EXPECT_EQ(o.rc, 0) << o.out;
  EXPECT_EQ(o.out.find("internal error"), std::string::npos) << o.out;
}

TEST_F(HostileInputTest, SignalsPerDecisionAreBounded) {
  json spec = SweepSpec("go2.urdf");
  spec["conditions"] = json::array({{{"name", "many"},
                                     {"objective", {{"plugin", "anchor"}}},
                                     {"strategy",
                                      {{"plugin", "signal_strategy"},
                                       {"path", std::string(TRACER_BINARY_DIR) +
                                                    "/tests/fixture_plugins/tracer_signal_strategy.so"},
                                       {"params", {{"extra_signals", 40000}}}}}}});
  WriteFile(dir_ / "signals.json", spec.dump());
  ASSERT_EQ(Tracer("run signals.json --db signals.sqlite -q --contexts a", dir_).rc, 1);
  sqlite3* c = nullptr;
  ASSERT_EQ(sqlite3_open((dir_ / "signals.sqlite").c_str(), &c), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(c, "SELECT failure_reason FROM episode", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  const std::string reason = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  sqlite3_close(c);
  EXPECT_NE(reason.find("more than 64 signals in one decision (the next was 'extra_62')"), std::string::npos)
      << reason;
}

// ---- what the records say ran ---------------------------------------------------

TEST_F(HostileInputTest, ParamRowsHoldTheValuesReadFromAFileAndItsHash) {
  const fs::path command = dir_ / "command.json";
  WriteFile(command, R"({"v_x_mps": 0.2675, "omega_z_radps": -0.01, "body_height_m": 0.2641, "provenance": {}})");
  json spec = SweepSpec("go2.urdf");
  spec["conditions"] = json::array(
      {{{"name", "fixed"}, {"objective", {{"plugin", "anchor"}}},
        {"strategy", {{"plugin", "constant"}, {"params", {{"file", "command.json"}}}}}}});
  WriteFile(dir_ / "fixed.json", spec.dump());
  ASSERT_EQ(Tracer("run fixed.json --db fixed.sqlite -q", dir_).rc, 0);
  sqlite3* c = nullptr;
  ASSERT_EQ(sqlite3_open((dir_ / "fixed.sqlite").c_str(), &c), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(c,
                     "SELECT name, value_json, coalesce(sha256, '') FROM param WHERE scope = "
                     "'condition/fixed/strategy' AND name IN ('file', 'v_x_mps', 'body_height_m') ORDER BY name",
                     -1, &s, nullptr);
  std::map<std::string, std::pair<std::string, std::string>> rows;
  while (sqlite3_step(s) == SQLITE_ROW)
    rows[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] = {
        reinterpret_cast<const char*>(sqlite3_column_text(s, 1)), reinterpret_cast<const char*>(sqlite3_column_text(s, 2))};
  sqlite3_finalize(s);
  sqlite3_close(c);
  EXPECT_EQ(rows["v_x_mps"].first, "0.2675");
  EXPECT_EQ(rows["body_height_m"].first, "0.2641");
  EXPECT_EQ(rows["file"].first, "\"command.json\"");
  EXPECT_EQ(rows["file"].second, Sha256FileHex(command));
}

}  // namespace
}  // namespace tracer

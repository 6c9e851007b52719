#include "core/experiment/spec.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSpecs = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs";

class SpecTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

std::vector<ValidationIssue> IssuesOf(PluginRegistry& r, const fs::path& file,
                                      const std::vector<std::string>& overrides = {}) {
  try {
    LoadSpec(file, overrides, r);
  } catch (const ValidationError& e) {
    return e.issues();
  }
  return {};
}

TEST_F(SpecTest, LoadsValidSpecWithContextDefaultsMerged) {
  const ExperimentSpec spec = LoadSpec(kSpecs / "valid_minimal.json", {}, registry_);
  EXPECT_EQ(spec.name, "minimal");
  ASSERT_EQ(spec.contexts.size(), 2u);
  ASSERT_EQ(spec.conditions.size(), 2u);
  EXPECT_EQ(spec.contexts[0].terrain.terrain.type, "perlin");
  EXPECT_EQ(spec.contexts[1].terrain.terrain.seed, 2);
  EXPECT_DOUBLE_EQ(spec.contexts[1].terrain.friction, 0.6);
  EXPECT_DOUBLE_EQ(spec.contexts[0].terrain.terrain.size_x_m, 4.0);
  EXPECT_EQ(spec.conditions[1].strategy.plugin, "constant");
  EXPECT_EQ(spec.conditions[1].interaction.plugin, "none");
  EXPECT_EQ(spec.conditions[0].interaction.plugin, "none");  // default when absent
  EXPECT_EQ(spec.execution.plugin, "joint_pd");
  EXPECT_EQ(spec.hash.size(), 64u);
  EXPECT_TRUE(fs::exists(spec.robot));
}

// "robot": "go2" names a shipped robot file: the build tree's tracer finds
// it in the source tree's experiments/robots (an installed one in its
// share/tracer/robots, tests/install), TRACER_ROBOT_PATH first.
TEST_F(SpecTest, ARobotGivenByNameIsFoundInTheRobotFolders) {
  const fs::path go2 = fs::path(TRACER_SOURCE_DIR) / "experiments/robots/go2.urdf";
  const ExperimentSpec by_name = LoadSpec(kSpecs / "valid_minimal.json", {"robot=go2"}, registry_);
  EXPECT_EQ(fs::canonical(by_name.robot), fs::canonical(go2));
  const ExperimentSpec by_path = LoadSpec(kSpecs / "valid_minimal.json", {}, registry_);
  ASSERT_EQ(by_name.input_files.front().pointer, "/robot");
  EXPECT_EQ(by_name.input_files.front().sha256, by_path.input_files.front().sha256);

  const std::vector<ValidationIssue> issues = IssuesOf(registry_, kSpecs / "valid_minimal.json", {"robot=go3"});
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].pointer, "/robot");
  EXPECT_EQ(issues[0].found, "'go3'");
  EXPECT_NE(issues[0].expected.find("experiments/robots"), std::string::npos) << issues[0].expected;
  EXPECT_NE(issues[0].expected.find("TRACER_ROBOT_PATH"), std::string::npos) << issues[0].expected;

  // A folder on TRACER_ROBOT_PATH comes first.
  const fs::path dir = fs::temp_directory_path() / ("tracer_robot_path_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(fs::path(TRACER_SOURCE_DIR) / "experiments/robots/aliengo.urdf", dir / "go2.urdf",
                fs::copy_options::overwrite_existing);
  ::setenv("TRACER_ROBOT_PATH", dir.string().c_str(), 1);
  const ExperimentSpec first = LoadSpec(kSpecs / "valid_minimal.json", {"robot=go2"}, registry_);
  ::unsetenv("TRACER_ROBOT_PATH");
  EXPECT_EQ(first.robot, dir / "go2.urdf");
  fs::remove_all(dir);
}

TEST_F(SpecTest, HashIsStableAndChangesWithOverrides) {
  const auto a = LoadSpec(kSpecs / "valid_minimal.json", {}, registry_).hash;
  const auto b = LoadSpec(kSpecs / "valid_minimal.json", {}, registry_).hash;
  const auto c = LoadSpec(kSpecs / "valid_minimal.json", {"task.timeout_s=2"}, registry_).hash;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST_F(SpecTest, OverridesApplyBeforeValidationWithArrayIndices) {
  const ExperimentSpec spec =
      LoadSpec(kSpecs / "valid_minimal.json",
               {"conditions.0.strategy.params.v_x_mps=0.1", "contexts.1.terrain.seed=99", "description=plain text"},
               registry_);
  EXPECT_DOUBLE_EQ(spec.conditions[0].strategy.params["v_x_mps"].get<double>(), 0.1);
  EXPECT_EQ(spec.contexts[1].terrain.terrain.seed, 99);
  EXPECT_EQ(spec.description, "plain text");  // not JSON -> taken as a string
}

TEST_F(SpecTest, OverrideThatBreaksARangeIsReportedAtItsPointer) {
  const auto issues = IssuesOf(registry_, kSpecs / "valid_minimal.json", {"conditions.0.strategy.params.v_x_mps=3"});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/conditions/0/strategy/params/v_x_mps");
}

TEST_F(SpecTest, BadOverridePathsAreReported) {
  const auto issues =
      IssuesOf(registry_, kSpecs / "valid_minimal.json", {"contexts.5.name=x", "seed.inner=1", "novalue"});
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].pointer, "/contexts/5");
  EXPECT_NE(issues[0].expected.find("an index below 2"), std::string::npos);
  EXPECT_EQ(issues[1].pointer, "/seed");
  EXPECT_NE(issues[1].expected.find("object or array to descend into"), std::string::npos);
  EXPECT_NE(issues[2].expected.find("PATH=VALUE"), std::string::npos);
}

// Found by tests/fuzz/fuzz_spec_parser.cc: an override that is not UTF-8
// made dump() throw json::type_error (not an InputError); a 20-digit index
// made std::stoul throw out_of_range.
TEST_F(SpecTest, OverridesThatAreNotUtf8OrHaveHugeIndicesAreReported) {
  const auto issues =
      IssuesOf(registry_, kSpecs / "valid_minimal.json",
               {"conditions\xcb\xcf.strategy=1", "description=\xff", "contexts.99999999999999999999.name=x"});
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].expected, "an override in UTF-8 text");
  EXPECT_EQ(issues[1].expected, "an override in UTF-8 text");
  EXPECT_EQ(issues[2].pointer, "/contexts/99999999999999999999");
  EXPECT_NE(issues[2].expected.find("an index below 2"), std::string::npos);
}

TEST_F(SpecTest, LoadSpecTextValidatesADocumentInMemoryAsIfReadFromTheFile) {
  std::ifstream in(kSpecs / "valid_minimal.json");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path label = kSpecs / "not_on_disk.json";
  const ExperimentSpec spec = LoadSpecText(text.str(), label, {"task.timeout_s=2"}, registry_);
  EXPECT_EQ(spec.file, label.string());
  EXPECT_EQ(spec.hash, LoadSpec(kSpecs / "valid_minimal.json", {"task.timeout_s=2"}, registry_).hash);
  EXPECT_TRUE(fs::exists(spec.robot));  // resolved against the label's folder
  try {
    LoadSpecText("{\"name\": ", label, {}, registry_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not_on_disk.json: not valid JSON at line 1"), std::string::npos) << e.what();
  }
  // Found by tests/fuzz/fuzz_spec_parser.cc: a number too large for a double
  // is json::out_of_range, not parse_error, and escaped as an internal error.
  try {
    LoadSpecText("{\"seed\": 1e999}", label, {}, registry_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not_on_disk.json: not valid JSON: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("number overflow"), std::string::npos) << e.what();
  }
}

TEST_F(SpecTest, ReportsAllErrorsNotOnlyTheFirst) {
  const auto issues = IssuesOf(registry_, kSpecs / "valid_minimal.json",
                               {"seed=\"x\"", "conditions.0.objective.params.beta=[1,1,1]", "contexts.0.friction=-2",
                                "task.bogus=1"});
  EXPECT_EQ(issues.size(), 4u);
}

// The malformed-spec catalogue: each file breaks one rule; expected.json
// names the JSON pointer and a fragment of the message.
TEST_F(SpecTest, EveryMalformedSpecIsRejectedAtItsPointer) {
  const json expected = json::parse(std::ifstream(kSpecs / "bad/expected.json"));
  ASSERT_GE(expected.size(), 40u);
  for (const auto& [name, want] : expected.items()) {
    SCOPED_TRACE(name);
    const fs::path file = kSpecs / "bad" / (name + ".json");
    ASSERT_TRUE(fs::exists(file));
    const std::string fragment = want["message"].get<std::string>();
    try {
      LoadSpec(file, {}, registry_);
      ADD_FAILURE() << "accepted";
    } catch (const ValidationError& e) {
      bool found = false;
      for (const auto& i : e.issues())
        if (i.pointer == want["pointer"].get<std::string>() && i.ToString().find(fragment) != std::string::npos &&
            i.file == file.string())
          found = true;
      EXPECT_TRUE(found) << "want " << want.dump() << "\ngot: " << e.what();
    } catch (const InputError& e) {
      EXPECT_TRUE(want["pointer"].is_null()) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
}

int RunTracer(const std::string& args, std::string* stderr_text) {
  const fs::path err = fs::temp_directory_path() / ("tracer_validate_" + std::to_string(::getpid()) + ".err");
  const std::string cmd = std::string(TRACER_BINARY_DIR) + "/bin/tracer " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  *stderr_text = ss.str();
  fs::remove(err);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ValidateCommandTest, ExitsZeroOnValidSpec) {
  std::string err;
  EXPECT_EQ(RunTracer("validate " + (kSpecs / "valid_minimal.json").string(), &err), 0) << err;
}

TEST(ValidateCommandTest, ExitsOneWithJsonPathOnEveryMalformedSpec) {
  const json expected = json::parse(std::ifstream(kSpecs / "bad/expected.json"));
  for (const auto& [name, want] : expected.items()) {
    SCOPED_TRACE(name);
    std::string err;
    EXPECT_EQ(RunTracer("validate " + (kSpecs / "bad" / (name + ".json")).string(), &err), 1);
    if (want["pointer"].is_string() && !want["pointer"].get<std::string>().empty()) {
      EXPECT_NE(err.find(want["pointer"].get<std::string>() + ":"), std::string::npos) << err;
    }
    EXPECT_NE(err.find(name + ".json"), std::string::npos) << err;
  }
}

TEST(ValidateCommandTest, ExitsTwoOnUsageError) {
  std::string err;
  EXPECT_EQ(RunTracer("validate", &err), 2);
  EXPECT_EQ(RunTracer("validate --no-such-flag x.json", &err), 2);
}

}  // namespace
}  // namespace tracer

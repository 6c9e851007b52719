// Context generators (core/experiment/context_generator.h): contexts drawn
// from stated distributions, deterministically from the experiment seed,
// stored like written ones; and every malformed generator refused at its
// JSON pointer.
#include "core/experiment/context_generator.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/error.h"
#include "core/experiment/spec.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSpec = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/context_generators.json";

class ContextGeneratorTest : public ::testing::Test {
 protected:
  ExperimentSpec Load(const std::vector<std::string>& overrides = {}) { return LoadSpec(kSpec, overrides, registry_); }
  std::vector<ValidationIssue> Issues(const std::vector<std::string>& overrides) {
    try {
      Load(overrides);
    } catch (const ValidationError& e) {
      return e.issues();
    }
    return {};
  }
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

const ContextSpec& Named(const ExperimentSpec& spec, const std::string& name) {
  for (const ContextSpec& c : spec.contexts)
    if (c.name == name) return c;
  throw std::runtime_error("no context " + name);
}

TEST_F(ContextGeneratorTest, ExpandsEachFamilyIntoNamedContextsWithinTheirRanges) {
  const ExperimentSpec spec = Load();
  std::vector<std::string> names;
  for (const ContextSpec& c : spec.contexts) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"written", "slope_1", "slope_2", "slope_3", "ice_1", "ice_2", "patches_1",
                                             "patches_2"}));
  ASSERT_EQ(spec.generated.size(), 7u);
  for (const std::string n : {"slope_1", "slope_2", "slope_3"}) {
    const ContextSpec& c = Named(spec, n);
    EXPECT_EQ(c.terrain.terrain.type, "slope");
    EXPECT_GE(c.terrain.terrain.slope_rad, -0.3);
    EXPECT_LT(c.terrain.terrain.slope_rad, 0.3);
    EXPECT_GE(c.terrain.terrain.roughness_m, 0.0);
    EXPECT_LT(c.terrain.terrain.roughness_m, 0.01);
    EXPECT_EQ(c.terrain.terrain.size_x_m, 4.0) << "context_defaults merge under generated contexts";
  }
  for (const std::string n : {"ice_1", "ice_2"}) {
    EXPECT_GE(Named(spec, n).terrain.friction, 0.12);
    EXPECT_LT(Named(spec, n).terrain.friction, 0.3);
  }
  for (const std::string n : {"patches_1", "patches_2"}) {
    const ContextSpec& c = Named(spec, n);
    ASSERT_EQ(c.terrain.patches.size(), 1u);
    EXPECT_EQ(c.terrain.patches[0].x_from_m, 0.5) << "the generator's fixed context is kept";
    EXPECT_GE(c.terrain.patches[0].contact_stiffness_Npm, 1000.0);
    EXPECT_LT(c.terrain.patches[0].contact_stiffness_Npm, 3000.0);
    EXPECT_GE(c.terrain.terrain.seed, 500);
    EXPECT_LE(c.terrain.terrain.seed, 599);
  }
  // Every generated context has a terrain seed of its own.
  EXPECT_NE(Named(spec, "slope_1").terrain.terrain.seed, Named(spec, "slope_2").terrain.terrain.seed);
  EXPECT_FALSE(spec.effective.contains("context_generators"));
}

TEST_F(ContextGeneratorTest, TheSameSeedGivesTheSameContextsAndAGeneratorsDrawsAreItsOwn) {
  const ExperimentSpec a = Load(), b = Load();
  EXPECT_EQ(a.effective["contexts"], b.effective["contexts"]);
  EXPECT_EQ(a.hash, b.hash);
  const ExperimentSpec other_seed = Load({"seed=12"});
  EXPECT_NE(Named(other_seed, "slope_1").terrain.terrain.slope_rad, Named(a, "slope_1").terrain.terrain.slope_rad);
  // Removing the slope generator leaves the ice contexts as they were.
  const ExperimentSpec without_slope = Load({"context_generators.0.count=1"});
  EXPECT_EQ(Named(without_slope, "ice_1").json, Named(a, "ice_1").json);
  EXPECT_EQ(Named(without_slope, "slope_1").json, Named(a, "slope_1").json) << "a stream per generator, drawn in order";
}

TEST_F(ContextGeneratorTest, ASpecWritingTheExpandedContextsOutIsTheSameExperiment) {
  const ExperimentSpec spec = Load();
  // The expanded document, read as if it were the spec file itself.
  const ExperimentSpec again = LoadSpecText(spec.effective.dump(2), kSpec, {}, registry_);
  EXPECT_EQ(again.hash, spec.hash);
  EXPECT_TRUE(again.generated.empty());
}

TEST_F(ContextGeneratorTest, EveryMalformedGeneratorIsRefusedAtItsPointer) {
  struct Case {
    std::string override_, pointer, expected;
  };
  const std::vector<Case> cases = {
      {"context_generators.0.sample.terrain/slope_rad.uniform=[0.3, -0.3]",
       "/context_generators/0/sample/terrain~1slope_rad/uniform", "inverted range"},
      {"context_generators.0.sample.terrain/slope_rad.uniform=[0.2, 0.2]",
       "/context_generators/0/sample/terrain~1slope_rad/uniform", "empty range"},
      {"context_generators.1.sample.friction.log_uniform=[0, 0.3]", "/context_generators/1/sample/friction/log_uniform",
       "lo > 0"},
      {"context_generators.0.family=\"dunes\"", "/context_generators/0/family", "one of perlin, slope"},
      {"context_generators.0.sample.terrain/step_height_m={\"uniform\": [0.05, 0.1]}",
       "/context_generators/0/sample/terrain~1step_height_m", "a parameter of the slope family"},
      {"context_generators.0.count=0", "/context_generators/0/count", "from 1 to 10000"},
      {"context_generators.0.count=2.5", "/context_generators/0/count", "whole number"},
      {"context_generators.2.sample.terrain/seed={\"uniform\": [1, 9]}",
       "/context_generators/2/sample/terrain~1seed", "integer"},
      {"context_generators.1.sample.friction={\"normal\": [0.2, 0.05]}", "/context_generators/1/sample/friction",
       "one of {\"uniform\""},
      {"context_generators.1.sample={}", "/context_generators/1/sample", "an object of parameter paths"},
      {"context_generators.1.cuont=2", "/context_generators/1/cuont", "one of family, name, count"},
      {"context_generators.1.name=\"slope\"", "/context_generators/1/name", "no other generator"},
      {"context_generators.2.context.patches=[]", "/context_generators/2/sample/patches~10~1contact_stiffness_Npm",
       "a patch 0"},
      {"context_generators=[]", "/context_generators", "non-empty array"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.override_);
    const std::vector<ValidationIssue> issues = Issues({c.override_});
    ASSERT_FALSE(issues.empty()) << "accepted";
    bool found = false;
    for (const ValidationIssue& i : issues)
      if (i.pointer == c.pointer && i.expected.find(c.expected) != std::string::npos) found = true;
    std::string all;
    for (const ValidationIssue& i : issues) all += i.ToString() + "\n";
    EXPECT_TRUE(found) << all;
    EXPECT_NE(all.find(kSpec.string()), std::string::npos) << "the message names the file";
  }
}

TEST_F(ContextGeneratorTest, TheGeneratedNameMayNotCollideWithAWrittenContext) {
  const std::vector<ValidationIssue> issues = Issues({"contexts.0.name=\"slope_2\""});
  ASSERT_FALSE(issues.empty());
}

}  // namespace
}  // namespace tracer

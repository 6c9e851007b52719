#include "core/common/json_params.h"

#include <gtest/gtest.h>

namespace tracer {
namespace {

using nlohmann::json;

struct Sample {
  double gain = 1.0;
  std::int64_t count = 3;
  bool enabled = false;
  std::string mode = "a";
  std::vector<double> offset{0.0, 0.0};
  std::array<double, 3> weights{1.0 / 3, 1.0 / 3, 1.0 / 3};
  double inner = 0.5;
  void Visit(ParamVisitor& v) {
    v.Visit({"gain", "1", "", 0.0, 10.0}, gain);
    v.Visit({"count", "", "", 1, 5}, count);
    v.Visit({.name = "enabled"}, enabled);
    v.Visit({.name = "mode"}, mode, {"a", "bravo"});
    v.Visit({"offset", "m", "", -1.0, 1.0}, offset, 2);
    v.VisitSimplex3({.name = "weights"}, weights);
    v.BeginGroup("group", "");
    v.Visit({"inner", "s", "", 0.0, 1.0}, inner);
    v.EndGroup();
  }
};

std::vector<ValidationIssue> Read(const json& j, Sample& s) {
  std::vector<ValidationIssue> issues;
  JsonParamReader r(&j, "f.json", "/p", &issues);
  s.Visit(r);
  r.ReportUnknownKeys();
  return issues;
}

TEST(JsonParamReaderTest, ReadsEveryTypeIncludingGroups) {
  Sample s;
  const json j = {{"gain", 2.5}, {"count", 4}, {"enabled", true}, {"mode", "bravo"},
                  {"offset", {0.1, -0.2}}, {"weights", {0.5, 0.25, 0.25}}, {"group", {{"inner", 0.75}}}};
  EXPECT_TRUE(Read(j, s).empty());
  EXPECT_DOUBLE_EQ(s.gain, 2.5);
  EXPECT_EQ(s.count, 4);
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.mode, "bravo");
  EXPECT_DOUBLE_EQ(s.offset[1], -0.2);
  EXPECT_DOUBLE_EQ(s.weights[0], 0.5);
  EXPECT_DOUBLE_EQ(s.inner, 0.75);
}

TEST(JsonParamReaderTest, KeepsDefaultsForAbsentKeys) {
  Sample s;
  EXPECT_TRUE(Read(json::object(), s).empty());
  EXPECT_DOUBLE_EQ(s.gain, 1.0);
  EXPECT_EQ(s.mode, "a");
}

TEST(JsonParamReaderTest, ReportsEachProblemWithPointer) {
  Sample s;
  const json j = {{"gain", 11}, {"count", 2.5}, {"enabled", "yes"}, {"mode", "brav"},
                  {"offset", {0.1, 5.0}}, {"weights", {0.5, 0.5, 0.5}}, {"group", {{"iner", 0.1}}}, {"gian", 1}};
  const auto issues = Read(j, s);
  std::vector<std::string> pointers;
  for (const auto& i : issues) pointers.push_back(i.pointer);
  const std::vector<std::string> want = {"/p/gain", "/p/count", "/p/enabled", "/p/mode", "/p/offset/1",
                                         "/p/weights", "/p/group/iner", "/p/gian"};
  EXPECT_EQ(pointers, want);
  EXPECT_EQ(issues[3].hint, "did you mean 'bravo'?");
  EXPECT_EQ(issues[6].hint, "did you mean 'inner'?");
  EXPECT_EQ(issues[7].hint, "did you mean 'gain'?");
  EXPECT_DOUBLE_EQ(s.gain, 1.0);  // a rejected value never replaces the default
}

TEST(JsonParamReaderTest, IntegerAcceptsWholeFloatButNotFraction) {
  Sample s;
  EXPECT_TRUE(Read({{"count", 2.0}}, s).empty());
  EXPECT_EQ(s.count, 2);
  EXPECT_EQ(Read({{"count", 2.5}}, s).size(), 1u);
}

TEST(EditDistanceTest, MatchesHandComputedValues) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("seed", "seed"), 0u);
  EXPECT_EQ(DidYouMean("zzzzzz", {"seed", "name"}), "");
}

TEST(PointerTest, EscapesSlashAndTilde) { EXPECT_EQ(EscapePointerToken("a/b~c"), "a~1b~0c"); }

}  // namespace
}  // namespace tracer

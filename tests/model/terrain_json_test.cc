// A terrain context read from JSON the way the spec reader does it
// (JsonParamReader over TerrainContext::VisitParams, then Validate with the
// context's pointer): families, patches, and every problem with its JSON path.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/common/param_list.h"
#include "core/common/json_params.h"
#include "core/model/terrain.h"

namespace tracer {
namespace {

using nlohmann::json;

struct Read {
  TerrainContext context;
  std::vector<ValidationIssue> issues;
};

/// Reads `doc` as context 3 of spec.json, then validates it if reading
/// found nothing (what spec.cc does).
Read ReadContext(const json& doc) {
  Read r;
  JsonParamReader reader(&doc, "spec.json", "/contexts/3", &r.issues);
  r.context.VisitParams(reader);
  reader.ReportUnknownKeys();
  if (r.issues.empty()) r.context.Validate("spec.json", "/contexts/3", &r.issues);
  return r;
}

std::string Dump(const std::vector<ValidationIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += i.ToString() + "\n";
  return s;
}

TEST(TerrainJsonTest, ReadsEveryFamilyAndThePatches) {
  const Read r = ReadContext(json::parse(R"({
    "name": "mid_path_ice",
    "terrain": {"type": "stairs", "step_height_m": -0.08, "step_depth_m": 0.35, "roughness_m": 0.004, "seed": 9},
    "friction": 0.9,
    "patches": [
      {"x_from_m": 1.0, "x_to_m": 1.6, "friction": 0.1},
      {"x_from_m": 2.0, "x_to_m": 3.0, "contact_stiffness_Npm": 2000, "contact_damping_Nspm": 120}
    ]})"));
  ASSERT_TRUE(r.issues.empty()) << Dump(r.issues);
  const TerrainContext& c = r.context;
  EXPECT_EQ(c.terrain.type, "stairs");
  EXPECT_DOUBLE_EQ(c.terrain.step_height_m, -0.08);
  EXPECT_DOUBLE_EQ(c.terrain.step_depth_m, 0.35);
  EXPECT_DOUBLE_EQ(c.terrain.roughness_m, 0.004);
  ASSERT_EQ(c.patches.size(), 2u);
  EXPECT_DOUBLE_EQ(c.patches[0].friction, 0.1);
  EXPECT_TRUE(std::isnan(c.patches[0].contact_stiffness_Npm));  // not given
  EXPECT_EQ(c.GroundAt(1.2, 0.0), (GroundMaterial{0.1, 0.0, 0.0}));
  EXPECT_EQ(c.GroundAt(2.5, 0.0), (GroundMaterial{0.9, 2000.0, 120.0}));
  for (const char* type : {"flat", "perlin", "slope", "blocks"}) {
    const Read f = ReadContext(json{{"terrain", {{"type", type}}}});
    EXPECT_TRUE(f.issues.empty()) << type << ": " << Dump(f.issues);
    EXPECT_EQ(f.context.terrain.type, type);
  }
}

TEST(TerrainJsonTest, ListedPatchesReadBackToTheSameContext) {
  const Read a = ReadContext(json::parse(R"({
    "terrain": {"type": "slope", "slope_rad": 0.15},
    "patches": [{"x_from_m": -0.5, "x_to_m": 0.75, "contact_stiffness_Npm": 5000}]})"));
  ASSERT_TRUE(a.issues.empty()) << Dump(a.issues);
  TerrainContext copy = a.context;
  ParamLister lister;
  copy.VisitParams(lister);
  json listed = json::object();
  for (const ParamEntry& e : lister.entries()) {
    if (e.path == "patches") listed["patches"] = json::parse(e.value);  // holds nulls for "not given"
  }
  listed["terrain"] = {{"type", "slope"}, {"slope_rad", 0.15}};
  const Read b = ReadContext(listed);
  ASSERT_TRUE(b.issues.empty()) << Dump(b.issues);
  ASSERT_EQ(b.context.patches.size(), 1u);
  EXPECT_EQ(b.context.GroundStrips()[0].material, a.context.GroundStrips()[0].material);
  EXPECT_EQ(b.context.patches[0].x_to_m, 0.75);
}

TEST(TerrainJsonTest, MalformedFamilyParametersNameTheirJsonPath) {
  auto one = [](const json& doc) {
    const Read r = ReadContext(doc);
    EXPECT_EQ(r.issues.size(), 1u) << Dump(r.issues);
    return r.issues.empty() ? ValidationIssue{} : r.issues[0];
  };
  ValidationIssue i = one(json{{"terrain", {{"type", "stairs"}, {"step_depth_m", 0.01}}}});
  EXPECT_EQ(i.file, "spec.json");
  EXPECT_EQ(i.pointer, "/contexts/3/terrain/step_depth_m");
  EXPECT_EQ(i.expected, "a value in [0.05, 5] m");
  EXPECT_EQ(i.found, "0.01");

  i = one(json{{"terrain", {{"type", "stairs"}, {"step_depth_m", 0.06}, {"resolution_m", 0.05}}}});
  EXPECT_EQ(i.pointer, "/contexts/3/terrain/step_depth_m");
  EXPECT_NE(i.expected.find("two grid cells"), std::string::npos) << i.expected;

  i = one(json{{"terrain", {{"type", "slope"}, {"step_height_m", 0.1}}}});
  EXPECT_EQ(i.pointer, "/contexts/3/terrain/step_height_m");
  EXPECT_EQ(i.found, "0.1 with type \"slope\"");

  i = one(json{{"terrain", {{"type", "stair"}}}});
  EXPECT_EQ(i.pointer, "/contexts/3/terrain/type");
  EXPECT_EQ(i.hint, "did you mean 'stairs'?");

  i = one(json{{"terrain", {{"type", "blocks"}, {"block_heigth_m", 0.1}}}});
  EXPECT_EQ(i.pointer, "/contexts/3/terrain/block_heigth_m");
  EXPECT_EQ(i.hint, "did you mean 'block_height_m'?");

  i = one(json{{"terrain", {{"type", "slope"}, {"slope_rad", "steep"}}}});
  EXPECT_EQ(i.pointer, "/contexts/3/terrain/slope_rad");
  EXPECT_EQ(i.expected, "a number");
}

TEST(TerrainJsonTest, MalformedPatchesNameTheirJsonPath) {
  auto issues = [](const char* patches) {
    return ReadContext(json::parse(std::string(R"({"terrain": {"type": "flat"}, "patches": )") + patches + "}"))
        .issues;
  };
  auto only = [](const std::vector<ValidationIssue>& v) {
    EXPECT_EQ(v.size(), 1u) << Dump(v);
    return v.empty() ? ValidationIssue{} : v[0];
  };
  ValidationIssue i = only(issues(R"([{"x_from_m": 1, "x_to_m": 2, "frction": 0.1}])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/0/frction");
  EXPECT_EQ(i.hint, "did you mean 'friction'?");

  i = only(issues(R"([{"x_from_m": 1, "friction": 0.1}])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/0/x_to_m");
  EXPECT_EQ(i.expected, "required key 'x_to_m'");

  i = only(issues(R"([{"x_from_m": 1, "x_to_m": 2, "friction": 7}])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/0/friction");
  EXPECT_EQ(i.expected, "a value in [0, 5]");

  i = only(issues(R"({"x_from_m": 1})"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches");
  EXPECT_EQ(i.expected, "an array of objects");

  i = only(issues(R"([{"x_from_m": 1, "x_to_m": 2, "friction": 0.2}, 5])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/1");
  EXPECT_EQ(i.expected, "an object");

  // Cross-field problems, found by Validate after reading.
  i = only(issues(R"([{"x_from_m": 1, "x_to_m": 2, "friction": 0.2}, {"x_from_m": 1.5, "x_to_m": 3, "friction": 0.4}])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/1/x_from_m");
  i = only(issues(R"([{"x_from_m": 2, "x_to_m": 1, "friction": 0.2}])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/0/x_to_m");
  i = only(issues(R"([{"x_from_m": 0, "x_to_m": 1, "contact_damping_Nspm": 20}])"));
  EXPECT_EQ(i.pointer, "/contexts/3/patches/0/contact_damping_Nspm");

  json many = json::array();
  for (int k = 0; k < 65; ++k) many.push_back({{"x_from_m", k}, {"x_to_m", k + 0.5}, {"friction", 0.5}});
  i = only(issues(many.dump().c_str()));
  EXPECT_EQ(i.pointer, "/contexts/3/patches");
  EXPECT_EQ(i.expected, "an array of 0 to 64 objects");
}

}  // namespace
}  // namespace tracer

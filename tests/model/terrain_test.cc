#include "core/model/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/model/perlin_noise.h"
#include "core/model/portable_random.h"

namespace tracer {
namespace {

TerrainContext Perlin(std::int64_t seed) {
  TerrainContext c;
  c.name = "test";
  c.terrain.seed = seed;
  return c;
}

TEST(TerrainTest, DifferentSeedsGiveDifferentFields) {
  const TerrainMap a = TerrainMap::FromContext(Perlin(1));
  const TerrainMap b = TerrainMap::FromContext(Perlin(2));
  ASSERT_EQ(a.heights_m().size(), b.heights_m().size());
  double max_diff = 0.0;
  for (std::size_t i = 0; i < a.heights_m().size(); ++i) {
    max_diff = std::max(max_diff, std::abs(a.heights_m()[i] - b.heights_m()[i]));
  }
  EXPECT_GT(max_diff, 0.03);
}

TEST(TerrainTest, SameSeedGivesBitIdenticalFields) {
  const TerrainMap a = TerrainMap::FromContext(Perlin(123456789));
  const TerrainMap b = TerrainMap::FromContext(Perlin(123456789));
  ASSERT_EQ(a.heights_m().size(), b.heights_m().size());
  EXPECT_EQ(std::memcmp(a.heights_m().data(), b.heights_m().data(), a.heights_m().size() * sizeof(double)), 0);
}

TEST(TerrainTest, SeedMovesFeaturesNotJustTheirOrder) {
  // Not a permutation of the same values: the sorted height lists differ.
  std::vector<double> a = TerrainMap::FromContext(Perlin(5)).heights_m();
  std::vector<double> b = TerrainMap::FromContext(Perlin(6)).heights_m();
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_NE(a, b);
}

TEST(TerrainTest, PerlinNoiseIsPortable) {
  // Golden values: the generator uses only exact IEEE operations, so these
  // hold bit for bit on any platform. A change here changes every terrain.
  // (Needs no FMA contraction: the build uses -std=c++20, i.e.
  // -ffp-contract=off, and no -ffast-math.)
  const PerlinNoise2D n(2024);
  EXPECT_EQ(n(0.0, 0.0), 0.0);  // zero on the lattice
  EXPECT_EQ(n(0.3, 0.7), -0x1.30b0555609736p-1);
  EXPECT_EQ(n(12.25, -3.5), -0x1.024873403a343p-1);
  TerrainContext c;
  c.terrain.seed = 7;
  const TerrainMap m = TerrainMap::FromContext(c);
  EXPECT_EQ(m.NodeHeight(0, 0), -0x1.7aa57278d62e3p-7);
  EXPECT_EQ(m.NodeHeight(250, 250), 0x1.5e12f0fd1dfd8p-6);
  EXPECT_EQ(m.NodeHeight(123, 456), 0x1.49b1e8d1f9e2bp-7);
  SplitMix64 g(0);
  EXPECT_EQ(g.Next(), 0xE220A8397B1DCDAFULL);  // published SplitMix64 output for seed 0
}

TEST(TerrainTest, DefaultFieldIsRoughButTrottable) {
  for (std::int64_t seed = 0; seed < 9; ++seed) {
    const TerrainMap m = TerrainMap::FromContext(Perlin(seed));
    const double p2t = m.max_height_m() - m.min_height_m();
    EXPECT_GE(p2t, 0.06) << "seed " << seed;
    EXPECT_LE(p2t, 0.10) << "seed " << seed;
    // Centimetre roughness: height differences over 0.1 m are not negligible,
    // while slopes stay walkable.
    double sum2 = 0.0, max_slope = 0.0;
    int n = 0;
    for (int iy = 0; iy < m.ny(); iy += 7) {
      for (int ix = 0; ix + 5 < m.nx(); ix += 7) {
        const double d = m.NodeHeight(ix + 5, iy) - m.NodeHeight(ix, iy);
        sum2 += d * d;
        ++n;
        max_slope = std::max(max_slope, std::abs(m.NodeHeight(ix + 1, iy) - m.NodeHeight(ix, iy)) / m.spacing_m());
      }
    }
    const double rms_10cm = std::sqrt(sum2 / n);
    EXPECT_GT(rms_10cm, 0.004) << "seed " << seed;
    EXPECT_LT(max_slope, 0.35) << "seed " << seed;
  }
}

TEST(TerrainTest, GridIsCentredAndSizedFromTheContext) {
  const TerrainMap m = TerrainMap::FromContext(Perlin(0));
  EXPECT_EQ(m.nx(), 501);
  EXPECT_EQ(m.ny(), 501);
  EXPECT_DOUBLE_EQ(m.origin_W_m().x(), -5.0);
  EXPECT_DOUBLE_EQ(m.max_corner_W_m().y(), 5.0);
  EXPECT_TRUE(m.Contains(4.99, -4.99));
  EXPECT_FALSE(m.Contains(5.01, 0.0));
}

TEST(TerrainTest, HeightAtReturnsNodeHeightsExactly) {
  const TerrainMap m = TerrainMap::FromContext(Perlin(3));
  for (int k = 0; k < 50; ++k) {
    const int ix = (k * 37) % m.nx(), iy = (k * 91) % m.ny();
    const double x = m.origin_W_m().x() + ix * m.spacing_m();
    const double y = m.origin_W_m().y() + iy * m.spacing_m();
    EXPECT_NEAR(m.HeightAt(x, y), m.NodeHeight(ix, iy), 1e-15);
  }
}

TEST(TerrainTest, CellsSplitAlongBulletsDefaultDiagonal) {
  // One raised corner (1, 1): on Bullet's diagonal (1,0)-(0,1) the height is
  // 0; with the other diagonal it would be 0.5 at the cell centre.
  const TerrainMap m(2, 2, 1.0, Eigen::Vector2d(0, 0), {0.0, 0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(m.HeightAt(0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(m.HeightAt(0.25, 0.25), 0.0);
  EXPECT_DOUBLE_EQ(m.HeightAt(0.75, 0.75), 0.5);
  EXPECT_DOUBLE_EQ(m.HeightAt(1.0, 1.0), 1.0);
  EXPECT_TRUE(m.NormalAt(0.2, 0.2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(m.NormalAt(0.8, 0.8).isApprox(Eigen::Vector3d(-1, -1, 1).normalized()));
}

TEST(TerrainTest, NormalIsPerpendicularToTheLocalSurface) {
  const TerrainMap m = TerrainMap::FromContext(Perlin(4));
  SplitMix64 rng(11);
  const double h = 1e-5;
  for (int k = 0; k < 200; ++k) {
    // Sample the interior of a cell, away from its edges and diagonal, so the
    // finite differences stay on one triangle.
    const int ix = 10 + static_cast<int>(rng.UniformBelow(400));
    const int iy = 10 + static_cast<int>(rng.UniformBelow(400));
    const double u = 0.1 + 0.3 * rng.Uniform01(), v = 0.1 + 0.3 * rng.Uniform01();
    const bool upper = rng.Uniform01() < 0.5;
    const double x = m.origin_W_m().x() + (ix + (upper ? 1 - u : u)) * m.spacing_m();
    const double y = m.origin_W_m().y() + (iy + (upper ? 1 - v : v)) * m.spacing_m();
    const Eigen::Vector3d tx(2 * h, 0, m.HeightAt(x + h, y) - m.HeightAt(x - h, y));
    const Eigen::Vector3d ty(0, 2 * h, m.HeightAt(x, y + h) - m.HeightAt(x, y - h));
    const Eigen::Vector3d n = m.NormalAt(x, y);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_GT(n.z(), 0.0);
    EXPECT_NEAR(n.dot(tx.normalized()), 0.0, 1e-9);
    EXPECT_NEAR(n.dot(ty.normalized()), 0.0, 1e-9);
  }
}

TEST(TerrainTest, QueriesOutsideTheGridClampToTheEdge) {
  const TerrainMap m = TerrainMap::FromContext(Perlin(8));
  EXPECT_DOUBLE_EQ(m.HeightAt(100.0, 0.0), m.HeightAt(m.max_corner_W_m().x(), 0.0));
  EXPECT_TRUE(std::isfinite(m.NormalAt(-100.0, 100.0).z()));
}

TEST(TerrainTest, FlatTerrainIsZeroEverywhere) {
  TerrainContext c;
  c.terrain.type = "flat";
  const TerrainMap m = TerrainMap::FromContext(c);
  EXPECT_TRUE(m.is_flat());
  EXPECT_EQ(m.HeightAt(123.0, -45.0), 0.0);
  EXPECT_EQ(m.NormalAt(1.0, 2.0), Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(m.Contains(1e6, 1e6));
  EXPECT_TRUE(TerrainMap::Flat().is_flat());
}

TEST(TerrainTest, ExplicitGridRejectsInconsistentData) {
  EXPECT_THROW(TerrainMap(3, 3, 0.1, Eigen::Vector2d::Zero(), std::vector<double>(8, 0.0)), InputError);
  EXPECT_THROW(TerrainMap(1, 3, 0.1, Eigen::Vector2d::Zero(), std::vector<double>(3, 0.0)), InputError);
  EXPECT_THROW(TerrainMap(2, 2, 0.0, Eigen::Vector2d::Zero(), std::vector<double>(4, 0.0)), InputError);
  EXPECT_THROW(TerrainMap(2, 2, 0.1, Eigen::Vector2d::Zero(), {0.0, NAN, 0.0, 0.0}), InputError);
}

TEST(TerrainContextTest, ValidateRejectsContradictionsAndHugeGrids) {
  TerrainContext c = Perlin(0);
  c.contact_damping_Nspm = 100.0;  // without a stiffness
  EXPECT_THROW(c.Validate(), InputError);
  TerrainContext d = Perlin(0);
  d.terrain.size_x_m = d.terrain.size_y_m = 1000.0;
  d.terrain.resolution_m = 0.01;
  EXPECT_THROW(TerrainMap::FromContext(d), InputError);
}

TEST(TerrainContextTest, FeaturesDescribeTheContext) {
  TerrainContext c = Perlin(0);
  c.name = "heldout_1";
  c.friction = 0.5;
  c.payload_kg = 3.0;
  c.contact_stiffness_Npm = 2e4;
  const ContextFeatures f = c.Features();
  EXPECT_EQ(f.name, "heldout_1");
  EXPECT_DOUBLE_EQ(f.terrain_amplitude_m, c.terrain.amplitude_m);
  EXPECT_DOUBLE_EQ(f.friction, 0.5);
  EXPECT_DOUBLE_EQ(f.payload_kg, 3.0);
  EXPECT_TRUE(f.compliant_ground);
  c.terrain.type = "flat";
  EXPECT_DOUBLE_EQ(c.Features().terrain_amplitude_m, 0.0);
}

/// Records every visited parameter with its JSON path; can also write values.
class RecordingVisitor : public ParamVisitor {
 public:
  std::map<std::string, ParamSpec> specs;
  std::map<std::string, double> set_numbers;  // path -> value to write
  void Visit(const ParamSpec& s, double& v) override { Record(s, &v); }
  void Visit(const ParamSpec& s, std::int64_t& v) override {
    const std::string p = Record(s, nullptr);
    if (set_numbers.count(p)) v = static_cast<std::int64_t>(set_numbers[p]);
  }
  void Visit(const ParamSpec& s, bool&) override { Record(s, nullptr); }
  void Visit(const ParamSpec& s, std::string& v, const std::vector<std::string>& choices) override {
    Record(s, nullptr);
    if (!choices.empty()) {
      EXPECT_NE(std::find(choices.begin(), choices.end(), v), choices.end()) << s.name;
    }
  }
  void Visit(const ParamSpec& s, std::vector<double>&, std::size_t) override { Record(s, nullptr); }
  void VisitSimplex3(const ParamSpec& s, std::array<double, 3>&) override { Record(s, nullptr); }
  void Visit(const ParamSpec& s, std::optional<double>&) override { Record(s, nullptr); }
  void BeginGroup(const std::string& name, const std::string&) override { prefix_.push_back(name); }
  void EndGroup() override { prefix_.pop_back(); }
  /// Records the array, then the element schema under /name/*/.
  void VisitObjectArray(const ParamSpec& s, ParamObjectArray& items) override {
    Record(s, nullptr);
    prefix_.push_back(s.name);
    prefix_.push_back("*");
    items.VisitPrototype(*this);
    prefix_.pop_back();
    prefix_.pop_back();
  }

 private:
  std::string Record(const ParamSpec& s, double* v) {
    std::string p;
    for (const auto& g : prefix_) p += "/" + g;
    p += "/" + s.name;
    EXPECT_EQ(specs.count(p), 0u) << "visited twice: " << p;
    specs[p] = s;
    if (v && set_numbers.count(p)) *v = set_numbers[p];
    return p;
  }
  std::vector<std::string> prefix_;
};

TEST(TerrainContextTest, VisitorSeesEveryFieldWithUnitsAndRanges) {
  TerrainContext c;
  RecordingVisitor v;
  c.VisitParams(v);
  const std::set<std::string> expected = {
      "/name", "/terrain/type", "/terrain/seed", "/terrain/amplitude_m", "/terrain/base_wavelength_m",
      "/terrain/octaves", "/terrain/persistence", "/terrain/lacunarity", "/terrain/size_x_m",
      "/terrain/size_y_m", "/terrain/resolution_m", "/terrain/roughness_m", "/terrain/start_landing_m",
      "/terrain/slope_rad", "/terrain/step_height_m", "/terrain/step_depth_m", "/terrain/block_height_m",
      "/terrain/block_size_m", "/friction", "/contact_stiffness_Npm", "/contact_damping_Nspm", "/payload_kg",
      "/patches", "/patches/*/x_from_m", "/patches/*/x_to_m", "/patches/*/x_shift_m", "/patches/*/friction",
      "/patches/*/contact_stiffness_Npm", "/patches/*/contact_damping_Nspm", "/perturbation/start_xy_m",
      "/perturbation/start_yaw_rad", "/perturbation/redraw_terrain", "/perturbation/state_noise/position_m",
      "/perturbation/state_noise/orientation_rad", "/perturbation/state_noise/linear_velocity_mps",
      "/perturbation/state_noise/angular_velocity_radps", "/perturbation/state_noise/joint_position_rad",
      "/perturbation/state_noise/joint_velocity_radps"};
  std::set<std::string> seen;
  for (const auto& [path, spec] : v.specs) {
    seen.insert(path);
    EXPECT_FALSE(spec.description.empty()) << path;
    if (path != "/name" && path != "/terrain/type" && path != "/terrain/seed" && path != "/patches" &&
        path != "/perturbation/redraw_terrain") {  // a label, a choice, an integer, an array, a boolean
      EXPECT_FALSE(spec.unit.empty()) << path;
      EXPECT_TRUE(std::isfinite(spec.min) && std::isfinite(spec.max)) << path;
    }
  }
  EXPECT_EQ(seen, expected);
}

TEST(TerrainContextTest, VisitorWritesReachTheFields) {
  TerrainContext c;
  RecordingVisitor v;
  v.set_numbers = {{"/terrain/seed", 77}, {"/friction", 0.4}, {"/payload_kg", 2.5}};
  c.VisitParams(v);
  EXPECT_EQ(c.terrain.seed, 77);
  EXPECT_DOUBLE_EQ(c.friction, 0.4);
  EXPECT_DOUBLE_EQ(c.payload_kg, 2.5);
}

}  // namespace
}  // namespace tracer

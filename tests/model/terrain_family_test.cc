// Terrain families (flat, perlin, slope, stairs, blocks), the Perlin overlay,
// ground patches, the sinkage bound and context validation with JSON
// pointers. The perlin regression values were computed by running the
// generator of main at commit 2fb6cb7 (before the families existed).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/common/sha256.h"
#include "core/model/portable_random.h"
#include "core/model/terrain.h"

namespace tracer {
namespace {

TerrainContext Family(const std::string& type) {
  TerrainContext c;
  c.name = type;
  c.terrain.type = type;
  return c;
}

/// A context of `type` with its difficulty parameter set to `difficulty`
/// (a slope in rad, a step or block height in m).
TerrainContext Family(const std::string& type, double difficulty) {
  TerrainContext c = Family(type);
  if (type == "slope") c.terrain.slope_rad = difficulty;
  if (type == "stairs") c.terrain.step_height_m = difficulty;
  if (type == "blocks") c.terrain.block_height_m = difficulty;
  return c;
}

std::string HeightsSha256(const TerrainMap& m) {
  return Sha256Hex(std::string_view(reinterpret_cast<const char*>(m.heights_m().data()),
                                    m.heights_m().size() * sizeof(double)));
}

/// Issues of ctx.Validate under base "/contexts/3" in file "spec.json".
std::vector<ValidationIssue> Issues(const TerrainContext& c) {
  std::vector<ValidationIssue> issues;
  c.Validate("spec.json", "/contexts/3", &issues);
  return issues;
}

const ValidationIssue* Find(const std::vector<ValidationIssue>& issues, const std::string& pointer) {
  for (const auto& i : issues)
    if (i.pointer == pointer) return &i;
  return nullptr;
}

std::string Dump(const std::vector<ValidationIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += i.ToString() + "\n";
  return s;
}

// ---------------------------------------------------------------------------
// perlin: bit-identical to the generator before the families

TEST(TerrainFamilyTest, PerlinFieldIsBitIdenticalToTheGeneratorBeforeTheFamilies) {
  struct Golden {
    int ix, iy;
    double h;
  };
  auto check = [](const TerrainContext& c, int nx, int ny, std::initializer_list<Golden> nodes, double at_a,
                  double at_b, double sum, double lo, double hi) {
    const TerrainMap m = TerrainMap::FromContext(c);
    ASSERT_EQ(m.nx(), nx);
    ASSERT_EQ(m.ny(), ny);
    for (const Golden& g : nodes) EXPECT_EQ(m.NodeHeight(g.ix, g.iy), g.h) << g.ix << ", " << g.iy;
    EXPECT_EQ(m.HeightAt(0.1234, -0.4321), at_a);
    EXPECT_EQ(m.HeightAt(0.9, 0.35), at_b);
    double s = 0.0;
    for (double h : m.heights_m()) s += h;
    EXPECT_EQ(s, sum);
    EXPECT_EQ(m.min_height_m(), lo);
    EXPECT_EQ(m.max_height_m(), hi);
  };
  TerrainContext d0;
  check(d0, 501, 501,
        {{0, 0, 0x1.6f69760a55912p-8}, {1, 499, 0x1.be633933ca4aap-8}, {167, 125, 0x1.d19612eaf9082p-9},
         {250, 500, 0x1.2c6d5bc13058ep-9}, {500, 250, -0x1.8ab2f2220d24ep-6}},
        0x1.3cf80949b9615p-6, 0x1.cda88909d4f6dp-6, 0x1.f50c500ae88ddp+7, -0x1.3e1497f6e77e3p-5,
        0x1.694d15eb2c5fdp-5);
  TerrainContext d101;
  d101.terrain.seed = 101;
  check(d101, 501, 501,
        {{0, 0, 0x1.0c9f9b77c574fp-6}, {1, 499, 0x1.5f9c10669a823p-9}, {167, 125, -0x1.07a99166a78acp-6},
         {250, 500, -0x1.30c3fa049fca6p-8}, {500, 250, -0x1.005dce484eaf1p-9}},
        -0x1.f68fbd75ff8a4p-8, 0x1.5fa13b857ebdcp-8, 0x1.07f6ab366037p+8, -0x1.2e9aab9aa6a7ap-5,
        0x1.3d811c24c25eep-5);
  TerrainContext big;
  big.terrain.seed = 1234567890123LL;
  big.terrain.octaves = 1;
  big.terrain.amplitude_m = 0.2;
  check(big, 501, 501,
        {{0, 0, -0x1.df25de13c86ep-7}, {1, 499, 0x1.4727d99bce3a9p-5}, {167, 125, 0x1.331d65ee91a25p-4},
         {250, 500, -0x1.1c6eb9a5cdcd7p-5}, {500, 250, 0x1.9779363436c28p-5}},
        -0x1.e2cb46a3e3b8p-5, -0x1.9511a0fcd09cap-4, -0x1.c8d056bd80196p+8, -0x1.4629f302c95e5p-3,
        0x1.3cf290b52769bp-3);
  TerrainContext odd;
  odd.terrain.seed = 42;
  odd.terrain.octaves = 12;
  odd.terrain.persistence = 0.9;
  odd.terrain.lacunarity = 1.7;
  odd.terrain.base_wavelength_m = 0.7;
  odd.terrain.size_x_m = 3.0;
  odd.terrain.size_y_m = 2.0;
  odd.terrain.resolution_m = 0.013;
  check(odd, 232, 155,
        {{0, 0, -0x1.3f53efd8fdc5ap-7}, {1, 153, -0x1.cb26740ddfb48p-7}, {77, 38, -0x1.527b442f5b348p-6},
         {116, 154, 0x1.e973acc9c42fbp-6}, {231, 77, 0x1.0f47e82fd459ap-9}},
        0x1.f02b2e73a04bep-6, -0x1.258dda852d8f8p-6, -0x1.046ca485e2c16p+3, -0x1.7901bb493148bp-4,
        0x1.773bdee34a20fp-4);
  TerrainContext coarse;
  coarse.terrain.seed = 9;
  coarse.terrain.size_x_m = 4.0;
  coarse.terrain.size_y_m = 6.0;
  coarse.terrain.resolution_m = 0.05;
  coarse.terrain.amplitude_m = 0.08;
  check(coarse, 81, 121,
        {{0, 0, 0x1.692a3074c050cp-7}, {1, 119, 0x1.ffa1fdac53866p-7}, {27, 30, -0x1.c93f30f07ed8bp-5},
         {40, 120, 0x1.dfed5535d4334p-10}, {80, 60, 0x1.9787b73a0034ep-9}},
        -0x1.4de4c25ea1541p-9, -0x1.fe73c8578d865p-6, 0x1.6b0255e01b8f5p+3, -0x1.5a384de984e17p-4,
        0x1.39473adc0549p-4);

  // Every node, bit for bit: SHA-256 of the height buffers (little-endian
  // IEEE doubles, as on every machine the project runs on).
  if constexpr (std::endian::native == std::endian::little) {
    EXPECT_EQ(HeightsSha256(TerrainMap::FromContext(d0)),
              "1d9f00ab9e0a82fcc511cd0ff24e22d8f8e3bfb4c67df1aa5e4b945f73e31189");
    EXPECT_EQ(HeightsSha256(TerrainMap::FromContext(d101)),
              "5409098a77463c1716fb5bb44027e117490daa02ba754046d2adfde255ebb4f9");
    EXPECT_EQ(HeightsSha256(TerrainMap::FromContext(odd)),
              "455c4c9a43207211d9325914f7ec8600b1b753c43178611056e53dbc37cf96ee");
    EXPECT_EQ(HeightsSha256(TerrainMap::FromContext(coarse)),
              "84854921ebaffa8c7a8c3313f6535d6b175a96ab77bf000300b1764c19fb967d");
  }
}

TEST(TerrainFamilyTest, PerlinFeatureHeightIsTheNodeHeight) {
  TerrainContext c;
  c.terrain.seed = 5;
  c.terrain.size_x_m = c.terrain.size_y_m = 2.0;
  const TerrainMap m = TerrainMap::FromContext(c);
  for (int k = 0; k < 20; ++k) {
    const int ix = (k * 13) % m.nx(), iy = (k * 29) % m.ny();
    EXPECT_EQ(c.terrain.FeatureHeightAt(m.origin_W_m().x() + ix * m.spacing_m(), m.origin_W_m().y() + iy * m.spacing_m()),
              m.NodeHeight(ix, iy));
  }
}

// ---------------------------------------------------------------------------
// slope

TEST(TerrainFamilyTest, SlopeRisesAtTanSlopeBeyondTheLanding) {
  for (double theta : {0.2, -0.35}) {
    TerrainContext c = Family("slope");
    c.terrain.slope_rad = theta;
    const TerrainMap m = TerrainMap::FromContext(c);
    const double L = c.terrain.start_landing_m, res = c.terrain.resolution_m;
    EXPECT_EQ(L, 0.5);
    SplitMix64 rng(1);
    for (int k = 0; k < 200; ++k) {
      const double x = L + 1.01 * res + (4.4 - 1.01 * res) * rng.Uniform01();
      const double y = -4.9 + 9.8 * rng.Uniform01();
      EXPECT_NEAR(m.HeightAt(x, y), (x - L) * std::tan(theta), 1e-12) << x;
      EXPECT_TRUE(m.NormalAt(x, y).isApprox(Eigen::Vector3d(-std::sin(theta), 0.0, std::cos(theta)), 1e-12));
      const double xl = -4.9 + (L - res + 4.9) * rng.Uniform01();  // the landing
      EXPECT_EQ(m.HeightAt(xl, y), 0.0) << xl;
    }
    // Uphill along +x for positive slopes, downhill for negative ones.
    EXPECT_EQ(m.HeightAt(4.0, 0.0) > 0.0, theta > 0.0);
    EXPECT_NEAR(m.HeightAt(4.5, 0.0), 4.0 * std::tan(theta), 1e-12);
  }
}

// ---------------------------------------------------------------------------
// stairs

TEST(TerrainFamilyTest, StairRisersSitAtTheDocumentedPositionsWithTheDocumentedHeights) {
  for (double rise : {0.1, -0.07}) {
    TerrainContext c = Family("stairs");
    c.terrain.step_height_m = rise;
    c.terrain.step_depth_m = 0.3;
    const TerrainMap m = TerrainMap::FromContext(c);
    const double L = c.terrain.start_landing_m, d = c.terrain.step_depth_m, res = c.terrain.resolution_m;
    int risers = 0;
    for (int k = 0; L + (k + 1) * d < 4.9; ++k) {
      const double riser = L + k * d;  // riser k lifts the ground from k * rise to (k + 1) * rise
      EXPECT_DOUBLE_EQ(m.HeightAt(riser - 1.01 * res, 0.3), rise * k) << "before riser " << k;
      EXPECT_DOUBLE_EQ(m.HeightAt(riser + 1.01 * res, -0.2), rise * (k + 1)) << "after riser " << k;
      // The whole tread is level at (k + 1) * rise.
      for (double f : {0.1, 0.5, 0.9}) {
        const double x = riser + 1.01 * res + f * (d - 2.02 * res);
        EXPECT_DOUBLE_EQ(m.HeightAt(x, 1.7), rise * (k + 1)) << x;
        EXPECT_TRUE(m.NormalAt(x, 1.7).isApprox(Eigen::Vector3d::UnitZ()));
      }
      // The riser is a ramp across one grid cell: within [riser - res, riser + res].
      const double mid = m.HeightAt(riser, 0.0);
      EXPECT_GE(mid * (rise > 0 ? 1 : -1), std::abs(rise) * k - 1e-12);
      EXPECT_LE(mid * (rise > 0 ? 1 : -1), std::abs(rise) * (k + 1) + 1e-12);
      ++risers;
    }
    EXPECT_EQ(risers, 14);
    for (double x : {-4.9, -0.33, 0.0, 0.33, L - 1.01 * res}) EXPECT_EQ(m.HeightAt(x, 0.1), 0.0) << x;
  }
}

// ---------------------------------------------------------------------------
// blocks

TEST(TerrainFamilyTest, BlockHeightsAreReproducibleFromTheSeedAndWithinRange) {
  TerrainContext c = Family("blocks");
  c.terrain.seed = 3;
  c.terrain.block_height_m = 0.08;
  c.terrain.block_size_m = 0.3;
  const TerrainMap m = TerrainMap::FromContext(c);
  const double L = c.terrain.start_landing_m, s = c.terrain.block_size_m, res = c.terrain.resolution_m;
  // Every block is level at BlockHeight_m(i, j) over its footprint.
  for (int i = 0; i < 14; ++i) {
    for (int j = -15; j <= 15; ++j) {
      const double h = c.terrain.BlockHeight_m(i, j);
      for (double fx : {0.0, 0.5, 1.0}) {
        for (double fy : {0.0, 0.5, 1.0}) {
          const double x = L + i * s + 1.01 * res + fx * (s - 2.02 * res);
          const double y = (j - 0.5) * s + 1.01 * res + fy * (s - 2.02 * res);
          ASSERT_EQ(m.HeightAt(x, y), h) << "block " << i << ", " << j;
        }
      }
    }
  }
  // Heights within [0, block_height_m), spread over the range.
  double lo = 1.0, hi = -1.0, sum = 0.0;
  int n = 0;
  for (int i = 0; i < 40; ++i) {
    for (int j = -20; j < 20; ++j) {
      const double h = c.terrain.BlockHeight_m(i, j);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
      sum += h;
      ++n;
    }
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 0.08);
  EXPECT_LT(lo, 0.004);
  EXPECT_GT(hi, 0.076);
  EXPECT_NEAR(sum / n, 0.04, 0.003);  // uniform: mean H / 2 (σ of the mean ≈ 0.0006)
  for (double h : m.heights_m()) {
    EXPECT_GE(h, 0.0);
    EXPECT_LE(h, 0.08);
  }
  // Same seed: same blocks, also on a different grid; another seed: others.
  TerrainContext fine = c;
  fine.terrain.resolution_m = 0.01;
  fine.terrain.size_x_m = fine.terrain.size_y_m = 4.0;
  const TerrainMap mf = TerrainMap::FromContext(fine);
  EXPECT_EQ(mf.HeightAt(L + 2.5 * s, 0.0), m.HeightAt(L + 2.5 * s, 0.0));
  EXPECT_EQ(mf.HeightAt(L + 4.5 * s, -2.0 * s), m.HeightAt(L + 4.5 * s, -2.0 * s));
  EXPECT_EQ(std::memcmp(TerrainMap::FromContext(c).heights_m().data(), m.heights_m().data(),
                        m.heights_m().size() * sizeof(double)),
            0);
  TerrainContext other = c;
  other.terrain.seed = 4;
  int differ = 0;
  for (int i = 0; i < 10; ++i) differ += other.terrain.BlockHeight_m(i, 0) != c.terrain.BlockHeight_m(i, 0);
  EXPECT_EQ(differ, 10);
  // Scaling block_height_m scales every block (same uniform draws).
  TerrainContext taller = c;
  taller.terrain.block_height_m = 0.16;
  EXPECT_DOUBLE_EQ(taller.terrain.BlockHeight_m(3, -2), 2.0 * c.terrain.BlockHeight_m(3, -2));
}

// ---------------------------------------------------------------------------
// all families

TEST(TerrainFamilyTest, EveryFamilyStartsOnAFlatLanding) {
  for (const char* type : {"slope", "stairs", "blocks"}) {
    for (double landing : {0.35, 0.5, 1.2}) {
      TerrainContext c = Family(type, std::string(type) == "slope" ? 0.3 : 0.12);
      c.terrain.start_landing_m = landing;
      const TerrainMap m = TerrainMap::FromContext(c);
      ASSERT_FALSE(m.is_flat());
      for (int ix = 0; m.origin_W_m().x() + ix * m.spacing_m() < landing - m.spacing_m() - 1e-9; ++ix) {
        for (int iy = 0; iy < m.ny(); iy += 7) ASSERT_EQ(m.NodeHeight(ix, iy), 0.0) << type << " node " << ix;
      }
      // Under the start: at least x in [-0.33, 0.33], every y.
      for (double x = -0.33; x <= 0.33; x += 0.011) EXPECT_EQ(m.HeightAt(x, 0.123), 0.0) << type;
      // ... and the features do begin.
      EXPECT_NE(m.HeightAt(landing + 0.2, 0.0), 0.0) << type;
    }
  }
}

TEST(TerrainFamilyTest, ZeroRoughnessLeavesEveryFieldUnchanged) {
  for (const char* type : {"slope", "stairs", "blocks"}) {
    TerrainContext c = Family(type, std::string(type) == "slope" ? 0.1 : 0.05);
    ASSERT_EQ(c.terrain.roughness_m, 0.0);
    const TerrainMap m = TerrainMap::FromContext(c);
    for (int iy = 0; iy < m.ny(); iy += 11) {
      for (int ix = 0; ix < m.nx(); ix += 3) {
        const double x = m.origin_W_m().x() + ix * m.spacing_m(), y = m.origin_W_m().y() + iy * m.spacing_m();
        ASSERT_EQ(m.NodeHeight(ix, iy), c.terrain.FeatureHeightAt(x, y)) << type;
      }
    }
  }
  // flat stays the unbounded plane.
  EXPECT_TRUE(TerrainMap::FromContext(Family("flat")).is_flat());
}

TEST(TerrainFamilyTest, RoughnessAddsThePerlinFieldOfThatAmplitude) {
  const double r = 0.015;
  TerrainContext perlin;  // the field the overlay must be
  perlin.terrain.seed = 21;
  perlin.terrain.amplitude_m = r;
  perlin.terrain.base_wavelength_m = 0.5;
  const TerrainMap noise = TerrainMap::FromContext(perlin);
  for (const char* type : {"flat", "slope", "stairs", "blocks"}) {
    TerrainContext c = Family(type, std::string(type) == "slope" ? -0.1 : 0.05);
    c.terrain.seed = 21;
    c.terrain.base_wavelength_m = 0.5;
    TerrainContext smooth = c;
    c.terrain.roughness_m = r;
    const TerrainMap rough = TerrainMap::FromContext(c);
    const TerrainMap base = TerrainMap::FromContext(smooth);
    ASSERT_EQ(rough.heights_m().size(), noise.heights_m().size()) << type;
    double max_overlay = 0.0;
    for (std::size_t i = 0; i < noise.heights_m().size(); ++i) {
      const double b = base.is_flat() ? 0.0 : base.heights_m()[i];
      ASSERT_EQ(rough.heights_m()[i], b + noise.heights_m()[i]) << type << " node " << i;
      max_overlay = std::max(max_overlay, std::abs(noise.heights_m()[i]));
    }
    EXPECT_GT(max_overlay, 0.3 * r);
    EXPECT_LT(max_overlay, 2.5 * r);
    EXPECT_DOUBLE_EQ(c.Features().terrain_amplitude_m, r);
  }
}

// ---------------------------------------------------------------------------
// patches, GroundAt, sinkage

TerrainContext WithIceAndMud() {
  TerrainContext c = Family("flat");
  c.friction = 0.8;
  GroundPatch mud;
  mud.x_from_m = 2.0;
  mud.x_to_m = 2.5;
  mud.contact_stiffness_Npm = 2e3;
  mud.contact_damping_Nspm = 150.0;
  GroundPatch ice;
  ice.x_from_m = 1.0;
  ice.x_to_m = 1.5;
  ice.friction = 0.1;
  c.patches = {mud, ice};
  return c;
}

TEST(GroundPatchTest, GroundAtAppliesEachPatchExactlyInItsStrip) {
  const TerrainContext c = WithIceAndMud();
  const GroundMaterial base{0.8, 0.0, 0.0};
  EXPECT_EQ(c.BaseGround(), base);
  EXPECT_EQ(c.GroundAt(0.999999, 3.0), base);
  EXPECT_EQ(c.GroundAt(1.0, -3.0), (GroundMaterial{0.1, 0.0, 0.0}));  // from inclusive
  EXPECT_EQ(c.GroundAt(1.4999, 0.0), (GroundMaterial{0.1, 0.0, 0.0}));
  EXPECT_EQ(c.GroundAt(1.5, 0.0), base);                               // to exclusive
  EXPECT_EQ(c.GroundAt(2.2, 7.0), (GroundMaterial{0.8, 2e3, 150.0}));  // inherits μ
  EXPECT_EQ(c.GroundAt(2.5, 0.0), base);
  // Resolved and sorted along x, for drawing.
  const std::vector<GroundStrip> strips = c.GroundStrips();
  ASSERT_EQ(strips.size(), 2u);
  EXPECT_EQ(strips[0].x_from_m, 1.0);
  EXPECT_EQ(strips[0].material, (GroundMaterial{0.1, 0.0, 0.0}));
  EXPECT_EQ(strips[1].x_to_m, 2.5);
  EXPECT_EQ(strips[1].material, (GroundMaterial{0.8, 2e3, 150.0}));
  // A patch may make compliant ground rigid again.
  TerrainContext soft = Family("flat");
  soft.contact_stiffness_Npm = 5e3;
  soft.contact_damping_Nspm = 50.0;
  GroundPatch rock;
  rock.x_from_m = -1.0;
  rock.x_to_m = 1.0;
  rock.contact_stiffness_Npm = 0.0;
  soft.patches = {rock};
  EXPECT_TRUE(soft.GroundAt(0.0, 0.0).rigid());
  EXPECT_FALSE(soft.GroundAt(1.0, 0.0).rigid());
  EXPECT_TRUE(Issues(soft).empty()) << Dump(Issues(soft));
  // Features stay the context's own: patches are hidden properties.
  EXPECT_DOUBLE_EQ(c.Features().friction, 0.8);
  EXPECT_FALSE(c.Features().compliant_ground);
}

TEST(GroundPatchTest, SinkageBoundFollowsTheSpringLawWithTheSafetyFactor) {
  const GroundMaterial rigid{1.0, 0.0, 0.0};
  EXPECT_EQ(StaticSinkageBound_m(rigid, 15.0), 0.0);
  const GroundMaterial soft{1.0, 2e3, 100.0};
  // Defaults: two supporting feet, safety factor 2 -> m g / k.
  EXPECT_DOUBLE_EQ(StaticSinkageBound_m(soft, 15.205), 15.205 * 9.81 / 2e3);
  SinkageBoundOptions o;
  o.min_support_feet = 4;
  o.safety_factor = 1.0;
  EXPECT_DOUBLE_EQ(StaticSinkageBound_m(soft, 20.0, o), 20.0 * 9.81 / (4 * 2e3));
  const TerrainContext c = WithIceAndMud();
  EXPECT_EQ(c.StaticSinkageBoundAt_m(0.0, 0.0, 15.0), 0.0);
  EXPECT_EQ(c.StaticSinkageBoundAt_m(1.2, 0.0, 15.0), 0.0);
  EXPECT_DOUBLE_EQ(c.StaticSinkageBoundAt_m(2.2, 0.0, 15.0), 15.0 * 9.81 / 2e3);
  EXPECT_DOUBLE_EQ(c.MaxStaticSinkageBound_m(15.0), 15.0 * 9.81 / 2e3);
}

TEST(GroundPatchTest, ListerWritesThePatchesAsJsonAndTheElementSchema) {
  TerrainContext c = WithIceAndMud();
  ParamLister lister;
  c.VisitParams(lister);
  const ParamEntry* patches = nullptr;
  for (const ParamEntry& e : lister.entries())
    if (e.path == "patches") patches = &e;
  ASSERT_NE(patches, nullptr);
  EXPECT_EQ(patches->type, "object[]");
  EXPECT_EQ(patches->value,
            "[{\"x_from_m\":2,\"x_to_m\":2.5,\"friction\":null,\"contact_stiffness_Npm\":2000,"
            "\"contact_damping_Nspm\":150,\"x_shift_m\":0},"
            "{\"x_from_m\":1,\"x_to_m\":1.5,\"friction\":0.1,\"contact_stiffness_Npm\":null,"
            "\"contact_damping_Nspm\":null,\"x_shift_m\":0}]");
  ASSERT_EQ(patches->fields.size(), 6u);
  EXPECT_EQ(patches->fields[0].path, "x_from_m");
  EXPECT_EQ(patches->fields[0].unit, "m");
  EXPECT_EQ(patches->fields[2].path, "friction");
  EXPECT_EQ(patches->fields[2].value, "null");  // not given: the context's
  EXPECT_DOUBLE_EQ(patches->max, 64.0);
  for (const ParamEntry& e : lister.entries()) EXPECT_EQ(e.path.find("patches/"), std::string::npos) << e.path;
  TerrainContext none;
  ParamLister empty;
  none.VisitParams(empty);
  const auto no_patches = std::find_if(empty.entries().begin(), empty.entries().end(),
                                       [](const ParamEntry& e) { return e.path == "patches"; });
  ASSERT_NE(no_patches, empty.entries().end());
  EXPECT_EQ(no_patches->value, "[]");
}

// ---------------------------------------------------------------------------
// validation: every problem with the JSON pointer of its field

TEST(TerrainValidationTest, DefaultsOfEveryFamilyAreValid) {
  for (const char* type : {"flat", "perlin", "slope", "stairs", "blocks"}) {
    EXPECT_TRUE(Issues(Family(type)).empty()) << type << ": " << Dump(Issues(Family(type)));
    EXPECT_NO_THROW(TerrainMap::FromContext(Family(type))) << type;
  }
  EXPECT_TRUE(Issues(WithIceAndMud()).empty()) << Dump(Issues(WithIceAndMud()));
}

TEST(TerrainValidationTest, MalformedFamilyParametersNameTheirJsonPath) {
  {  // a tread narrower than two grid cells
    TerrainContext c = Family("stairs", 0.1);
    c.terrain.resolution_m = 0.04;
    c.terrain.step_depth_m = 0.07;
    const auto issues = Issues(c);
    ASSERT_EQ(issues.size(), 1u) << Dump(issues);
    EXPECT_EQ(issues[0].file, "spec.json");
    EXPECT_EQ(issues[0].pointer, "/contexts/3/terrain/step_depth_m");
    EXPECT_NE(issues[0].expected.find("two grid cells"), std::string::npos);
    EXPECT_EQ(issues[0].found, "0.07");
  }
  {  // out of the declared range (a context built in code)
    TerrainContext c = Family("stairs");
    c.terrain.step_height_m = 0.4;
    const auto issues = Issues(c);
    ASSERT_EQ(issues.size(), 1u) << Dump(issues);
    EXPECT_EQ(issues[0].pointer, "/contexts/3/terrain/step_height_m");
    EXPECT_EQ(issues[0].expected, "a value in [-0.25, 0.25] m");
    EXPECT_EQ(issues[0].found, "0.4");
  }
  {  // a parameter of another family (here: "type" forgotten, default perlin)
    TerrainContext c;
    c.terrain.step_height_m = 0.1;
    const auto issues = Issues(c);
    ASSERT_EQ(issues.size(), 1u) << Dump(issues);
    EXPECT_EQ(issues[0].pointer, "/contexts/3/terrain/step_height_m");
    EXPECT_NE(issues[0].expected.find("used by type \"stairs\" only"), std::string::npos);
    EXPECT_EQ(issues[0].found, "0.1 with type \"perlin\"");
  }
  {
    TerrainContext c = Family("slope");
    c.terrain.block_size_m = 0.5;
    c.terrain.amplitude_m = 0.05;
    const auto issues = Issues(c);
    EXPECT_EQ(issues.size(), 2u) << Dump(issues);
    EXPECT_NE(Find(issues, "/contexts/3/terrain/block_size_m"), nullptr);
    EXPECT_NE(Find(issues, "/contexts/3/terrain/amplitude_m"), nullptr);
  }
  {  // the overlay is not for perlin
    TerrainContext c;
    c.terrain.roughness_m = 0.01;
    const auto issues = Issues(c);
    ASSERT_EQ(issues.size(), 1u) << Dump(issues);
    EXPECT_EQ(issues[0].pointer, "/contexts/3/terrain/roughness_m");
  }
  {  // features off the grid, blocks smaller than two cells, unknown type
    TerrainContext c = Family("blocks");
    c.terrain.size_x_m = 1.0;
    c.terrain.block_size_m = 0.05;
    c.terrain.resolution_m = 0.03;
    auto issues = Issues(c);
    EXPECT_NE(Find(issues, "/contexts/3/terrain/start_landing_m"), nullptr) << Dump(issues);
    EXPECT_NE(Find(issues, "/contexts/3/terrain/block_size_m"), nullptr) << Dump(issues);
    c.terrain.type = "steps";
    issues = Issues(c);
    ASSERT_NE(Find(issues, "/contexts/3/terrain/type"), nullptr) << Dump(issues);
    EXPECT_EQ(Find(issues, "/contexts/3/terrain/type")->found, "\"steps\"");
  }
  {  // a grid family with a grid that is too fine
    TerrainContext c = Family("slope");
    c.terrain.size_x_m = c.terrain.size_y_m = 1000.0;
    c.terrain.resolution_m = 0.01;
    EXPECT_NE(Find(Issues(c), "/contexts/3/terrain/resolution_m"), nullptr);
    // ...is fine on flat ground, which has no grid.
    c.terrain.type = "flat";
    EXPECT_TRUE(Issues(c).empty()) << Dump(Issues(c));
  }
  {  // damping without stiffness
    TerrainContext c = Family("flat");
    c.contact_damping_Nspm = 10.0;
    EXPECT_NE(Find(Issues(c), "/contexts/3/contact_damping_Nspm"), nullptr);
  }
}

TEST(TerrainValidationTest, MalformedPatchesNameTheirJsonPath) {
  TerrainContext c = WithIceAndMud();
  c.patches[0].x_to_m = 1.9;  // before its x_from_m
  auto issues = Issues(c);
  ASSERT_EQ(issues.size(), 1u) << Dump(issues);
  EXPECT_EQ(issues[0].pointer, "/contexts/3/patches/0/x_to_m");
  EXPECT_EQ(issues[0].found, "1.9");

  c = WithIceAndMud();
  c.patches[0].x_from_m = 1.4;  // overlaps the ice [1, 1.5)
  issues = Issues(c);
  ASSERT_EQ(issues.size(), 1u) << Dump(issues);
  EXPECT_EQ(issues[0].pointer, "/contexts/3/patches/0/x_from_m");
  EXPECT_NE(issues[0].expected.find("not overlapping patch 1"), std::string::npos) << issues[0].expected;

  c = WithIceAndMud();
  c.patches[1].friction = std::numeric_limits<double>::quiet_NaN();  // changes nothing
  issues = Issues(c);
  ASSERT_EQ(issues.size(), 1u) << Dump(issues);
  EXPECT_EQ(issues[0].pointer, "/contexts/3/patches/1");

  c = WithIceAndMud();
  c.patches[1].contact_damping_Nspm = 30.0;  // on rigid ground
  issues = Issues(c);
  ASSERT_EQ(issues.size(), 1u) << Dump(issues);
  EXPECT_EQ(issues[0].pointer, "/contexts/3/patches/1/contact_damping_Nspm");

  c = WithIceAndMud();
  c.patches[1].x_from_m = std::numeric_limits<double>::quiet_NaN();  // required
  c.patches[0].friction = -0.2;
  issues = Issues(c);
  ASSERT_EQ(issues.size(), 2u) << Dump(issues);
  EXPECT_EQ(Find(issues, "/contexts/3/patches/1/x_from_m")->expected, "required key 'x_from_m'");
  EXPECT_EQ(Find(issues, "/contexts/3/patches/0/friction")->expected, "a value in [0, 5]");
}

TEST(TerrainValidationTest, ValidateWithoutArgumentsThrowsEveryIssueRelativeToTheContext) {
  TerrainContext c = Family("stairs");
  c.name = "steep";
  c.terrain.resolution_m = 0.04;
  c.terrain.step_depth_m = 0.07;
  c.contact_damping_Nspm = 5.0;
  try {
    c.Validate();
    FAIL() << "no exception";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].pointer, "/terrain/step_depth_m");
    EXPECT_EQ(e.issues()[1].pointer, "/contact_damping_Nspm");
    EXPECT_EQ(e.issues()[0].file, "context 'steep'");
    EXPECT_NE(std::string(e.what()).find("context 'steep': /terrain/step_depth_m: expected"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(TerrainMap::FromContext(c), InputError);  // ValidationError is an InputError
}

}  // namespace
}  // namespace tracer

#include "core/sim/terrain_probe.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/model/portable_random.h"
#include "tests/sim/sim_test_util.h"

namespace tracer {
namespace {

/// Where TerrainMap says a vertical-only sphere comes to rest.
double PredictedCentre(const TerrainMap& t, double x, double y, double r) {
  return t.HeightAt(x, y) + r / t.NormalAt(x, y).z();
}

TEST(TerrainProbeTest, SphereRestsAtTheQueriedHeightOnPerlinTerrain) {
  const TerrainContext c = test::PerlinContext(17);
  const TerrainMap t = TerrainMap::FromContext(c);
  SplitMix64 rng(2718);
  const double r = 0.022;  // a Go2 foot
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double x = -4.0 + 8.0 * rng.Uniform01();
    const double y = -4.0 + 8.0 * rng.Uniform01();
    const SphereRest rest = DropProbeSphere(t, c, x, y, r);
    ASSERT_TRUE(rest.touching) << "point " << k;
    const double err = rest.z_centre_m - PredictedCentre(t, x, y, r);
    EXPECT_LT(std::abs(err), 0.002) << "at (" << x << ", " << y << ")";
    worst = std::max(worst, std::abs(err));
  }
  RecordProperty("worst_error_mm", std::to_string(worst * 1e3));
}

TEST(TerrainProbeTest, PhysicsUsesTheSameCellDiagonalAsHeightAt) {
  // A coarse 3 x 3 grid whose cells differ by centimetres between the two
  // possible diagonals: only the right triangulation passes.
  std::vector<double> h = {0.00, 0.10, 0.00,  //
                           0.10, 0.00, 0.10,  //
                           0.00, 0.10, 0.00};
  const TerrainMap t(3, 3, 0.5, Eigen::Vector2d(-0.5, -0.5), h);
  TerrainContext c = test::PerlinContext(0);  // friction etc.; the map above is what is used
  const double r = 0.02;
  int checked = 0;
  for (double fx : {0.3, 0.7}) {
    for (double fy : {0.35, 0.6}) {
      for (int cx = 0; cx < 2; ++cx) {
        for (int cy = 0; cy < 2; ++cy) {
          const double x = -0.5 + 0.5 * (cx + fx), y = -0.5 + 0.5 * (cy + fy);
          // Height with the other diagonal, (0,0)-(1,1), for comparison.
          const double h00 = t.NodeHeight(cx, cy), h10 = t.NodeHeight(cx + 1, cy);
          const double h01 = t.NodeHeight(cx, cy + 1), h11 = t.NodeHeight(cx + 1, cy + 1);
          const double other = fx >= fy ? h00 + fx * (h10 - h00) + fy * (h11 - h10)
                                        : h00 + fy * (h01 - h00) + fx * (h11 - h01);
          if (std::abs(other - t.HeightAt(x, y)) < 0.01) continue;  // diagonals agree here
          const SphereRest rest = DropProbeSphere(t, c, x, y, r);
          EXPECT_NEAR(rest.z_centre_m, PredictedCentre(t, x, y, r), 0.002) << x << ", " << y;
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(checked, 8);
}

TEST(TerrainProbeTest, SphereRestsOnFlatGround) {
  const TerrainContext c = test::FlatContext();
  const SphereRest rest = DropProbeSphere(TerrainMap::Flat(), c, 3.0, -7.0, 0.05);
  EXPECT_NEAR(rest.z_centre_m, 0.05, 0.001);
  EXPECT_TRUE(rest.touching);
  EXPECT_LT(std::abs(rest.speed_mps), 1e-3);
}

}  // namespace
}  // namespace tracer

// The full closed-loop grids (not registered with ctest: about a
// minute of wall clock). Run:
//   build/tests/nmpc_closed_loop_grid            all grids
//   build/tests/nmpc_closed_loop_grid --gtest_filter='*Flat*'
// The plugin README lists the last measured results.

#include <gtest/gtest.h>

#include "closed_loop_cases.h"
#include "core/sim/world.h"

namespace tracer::nmpc {
namespace {

using testing::ExpectTracksOnFlatGround;
using testing::ExpectWalksOnRoughTerrain;
using testing::Rough;

struct FlatCase {
  double v_x, omega_z, height;
};

class FlatGroundGrid : public ::testing::TestWithParam<FlatCase> {};

TEST_P(FlatGroundGrid, TracksTheCommandForTenSecondsAfterSettling) {
  const FlatCase c = GetParam();
  ExpectTracksOnFlatGround("go2", c.v_x, c.omega_z, c.height);
}

std::vector<FlatCase> AllFlatCases() {
  std::vector<FlatCase> cases;
  for (double v : {0.0, 0.1, 0.2, 0.3, 0.4})
    for (double w : {-0.5, 0.0, 0.5})
      for (double h : {0.24, 0.28}) cases.push_back({v, w, h});
  return cases;
}

std::string FlatName(const ::testing::TestParamInfo<FlatCase>& info) {
  const auto s = [](double x) {
    std::string t = std::to_string(static_cast<int>(std::lround(x * 100)));
    return x < 0 ? "m" + t.substr(1) : t;
  };
  return "vx" + s(info.param.v_x) + "_wz" + s(info.param.omega_z) + "_h" + s(info.param.height);
}

INSTANTIATE_TEST_SUITE_P(AllCases, FlatGroundGrid, ::testing::ValuesIn(AllFlatCases()), FlatName);

class RoughTerrainGrid : public ::testing::TestWithParam<int> {};

TEST_P(RoughTerrainGrid, WalksThreeMetres) { ExpectWalksOnRoughTerrain("go2", Rough(GetParam())); }
TEST_P(RoughTerrainGrid, WalksThreeMetresWithFrictionHalf) {
  ExpectWalksOnRoughTerrain("go2", Rough(GetParam(), 0.5));
}
TEST_P(RoughTerrainGrid, WalksThreeMetresWithAThreeKilogramPayload) {
  ExpectWalksOnRoughTerrain("go2", Rough(GetParam(), 1.0, 3.0));
}
TEST_P(RoughTerrainGrid, AliengoWalksThreeMetres) { ExpectWalksOnRoughTerrain("aliengo", Rough(GetParam())); }

INSTANTIATE_TEST_SUITE_P(NineSeeds, RoughTerrainGrid, ::testing::Range(1, 10));

TEST(AliengoFlatGround, TracksTheCommand) { ExpectTracksOnFlatGround("aliengo", 0.3, 0.5, 0.28); }

// What binds on low-friction ground (docs/heterogeneous.md, "Where it still
// stops"): over 10 s of a 0.3 m/s walk on uniform μ, stance feet in
// established contact, compare the force the NMPC commanded with the
// ground's reaction the simulator applied. The planned forces stay inside
// the cone (the inscribed pyramid guarantees it); the printed figures say
// how often feet slide anyway and how far the applied tangential force is
// from the commanded one.
class LowFrictionForceTracking : public ::testing::TestWithParam<double> {};
TEST_P(LowFrictionForceTracking, CommandedForcesStayInsideTheConeAndThePrintedErrorSaysWhySlidingRemains) {
  TerrainContext c = testing::Flat();
  c.friction = GetParam();
  long samples = 0, over_cone = 0, sliding = 0;
  double error_sum = 0.0;
  WalkOptions w;
  w.command.v_x_mps = 0.3;
  w.command.body_height_m = 0.28;
  w.duration_s = 11.0;
  w.on_step = [&](const World& world, const NmpcController& controller) {
    if (world.time_s() < 1.0) return;  // from standing
    const ControllerSnapshot& plan = controller.snapshot();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const FootSensing& foot = world.Feet()[static_cast<std::size_t>(leg)];
      const Eigen::Vector3d& f = plan.force_W[leg];
      if (!plan.stance[leg] || !foot.established || f.z() <= 1.0) continue;
      ++samples;
      over_cone += f.head<2>().norm() > c.friction * f.z() ? 1 : 0;
      sliding += foot.slip_speed_mps > 0.02 ? 1 : 0;
      error_sum += (foot.f_W_N - f).head<2>().norm() / f.z();
    }
  };
  RunWalk(testing::Robot("go2"), c, {}, w);  // a fall would end the walk early: fewer samples
  ASSERT_GT(samples, 1000);
  std::printf("mu %.2f: %ld stance samples; commanded |f_t|/f_n > mu in %.1f %%; sliding > 2 cm/s in %.1f %%; "
              "mean |f_t applied - f_t commanded| / f_n = %.3f\n",
              c.friction, samples, 100.0 * over_cone / samples, 100.0 * sliding / samples, error_sum / samples);
  EXPECT_EQ(over_cone, 0) << "a planned force outside the friction cone";
}
INSTANTIATE_TEST_SUITE_P(Friction, LowFrictionForceTracking, ::testing::Values(0.1, 0.2, 1.0));

}  // namespace
}  // namespace tracer::nmpc

// The full closed-loop grids (not registered with ctest: about a
// minute of wall clock). Run:
//   build/tests/nmpc_closed_loop_grid            all grids
//   build/tests/nmpc_closed_loop_grid --gtest_filter='*Flat*'
// The plugin README lists the last measured results.

#include <gtest/gtest.h>

#include "closed_loop_cases.h"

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

}  // namespace
}  // namespace tracer::nmpc

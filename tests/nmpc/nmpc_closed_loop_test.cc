// A representative subset of the closed-loop grid's checks, short enough for
// every ctest run. The full grids are in nmpc_closed_loop_grid.cc.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop_cases.h"

namespace tracer::nmpc {
namespace {

using testing::ExpectTracksOnFlatGround;
using testing::ExpectWalksOnRoughTerrain;
using testing::Flat;
using testing::Robot;
using testing::Rough;

TEST(NmpcClosedLoopTest, TracksATurningCommandOnFlatGround) {
  ExpectTracksOnFlatGround("go2", 0.3, 0.5, 0.24, /*duration_s=*/5.0);
}

TEST(NmpcClosedLoopTest, StandsStillAtTheTallHeight) { ExpectTracksOnFlatGround("go2", 0.0, 0.0, 0.28, 4.0); }

TEST(NmpcClosedLoopTest, WalksThreeMetresOnRoughTerrain) { ExpectWalksOnRoughTerrain("go2", Rough(1)); }

TEST(NmpcClosedLoopTest, WalksOnRoughTerrainWithFrictionHalf) {
  ExpectWalksOnRoughTerrain("go2", Rough(2, /*friction=*/0.5), 1.5);
}

TEST(NmpcClosedLoopTest, WalksOnRoughTerrainWithAThreeKilogramPayload) {
  ExpectWalksOnRoughTerrain("go2", Rough(3, 1.0, /*payload_kg=*/3.0), 1.5);
}

// Every terrain family at a moderate difficulty, inside the envelope that
// experiments/hetero/capability.json measures (docs/heterogeneous.md: each
// of these levels, or a harder one, reached the goal in every repeat there):
// the nominal command walks 1.5 m without a fall. Patches lie across that
// path; stairs and blocks begin at the 0.5 m landing.
TerrainContext Family(const std::string& family) {
  TerrainContext c;
  c.name = family;
  c.terrain.type = "flat";
  c.terrain.seed = 7;
  if (family == "perlin") {
    c.terrain.type = "perlin";
    c.terrain.amplitude_m = 0.12;
  } else if (family == "slope_up" || family == "slope_down") {
    c.terrain.type = "slope";
    c.terrain.slope_rad = family == "slope_up" ? 0.3 : -0.3;
  } else if (family == "stairs_up" || family == "stairs_down") {
    c.terrain.type = "stairs";
    c.terrain.step_height_m = family == "stairs_up" ? 0.10 : -0.10;
  } else if (family == "blocks") {
    c.terrain.type = "blocks";
    c.terrain.block_height_m = 0.08;
  } else if (family == "friction") {
    c.friction = 0.2;
  } else if (family == "compliance") {
    c.contact_stiffness_Npm = 2e3;
    c.contact_damping_Nspm = 100.0;
  } else if (family == "payload") {
    c.payload_kg = 20.0;
  } else if (family == "ice_patch" || family == "mud_patch") {
    GroundPatch p;
    p.x_from_m = 0.5;
    p.x_to_m = 1.2;
    if (family == "ice_patch") p.friction = 0.2;
    else p.contact_stiffness_Npm = 1e3, p.contact_damping_Nspm = 100.0;
    c.patches = {p};
  }
  return c;
}

class NmpcFamilyWalkTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NmpcFamilyWalkTest, WalksModerateDifficulty) { ExpectWalksOnRoughTerrain("go2", Family(GetParam()), 1.5); }

INSTANTIATE_TEST_SUITE_P(EveryFamily, NmpcFamilyWalkTest,
                         ::testing::Values("perlin", "slope_up", "slope_down", "stairs_up", "stairs_down", "blocks",
                                           "friction", "compliance", "payload", "ice_patch", "mud_patch"));

// Θ's gait components reach the physics: a constant command with a
// non-nominal period and duty factor gives, in the simulator's foot contacts
// (not the controller's plan), touchdowns one period apart and a contact
// fraction near the duty factor. Both ends of the gait action space
// (policy::ActionSpace::Gait) are walked.
TEST(NmpcClosedLoopTest, ThetaGaitPeriodAndDutyFactorSetTheSimulatedStanceSchedule) {
  struct Case {
    double period_s, duty;
  };
  for (const Case& k : {Case{0.35, 0.55}, Case{0.65, 0.75}}) {
    WalkOptions w;
    w.command.v_x_mps = 0.2;
    w.command.body_height_m = 0.27;
    w.command.gait_period_s = k.period_s;
    w.command.duty_factor = k.duty;
    w.command.swing_height_m = 0.08;
    w.duration_s = 4.0;
    const WalkResult r = RunWalk(Robot("go2"), Flat(), {}, w);
    ASSERT_FALSE(r.fell) << r.fall_reason;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const std::vector<double>& t = r.touchdowns_s[static_cast<std::size_t>(leg)];
      // Skip the first second (start from standing); the rest is periodic.
      std::vector<double> intervals;
      for (std::size_t i = 1; i < t.size(); ++i)
        if (t[i - 1] > 1.0) intervals.push_back(t[i] - t[i - 1]);
      ASSERT_GE(intervals.size(), 3u) << "leg " << leg << ", period " << k.period_s;
      std::sort(intervals.begin(), intervals.end());
      EXPECT_NEAR(intervals[intervals.size() / 2], k.period_s, 0.02) << "leg " << leg;
      const double contact_fraction = static_cast<double>(r.contact_steps[static_cast<std::size_t>(leg)]) / r.steps;
      EXPECT_NEAR(contact_fraction, k.duty, 0.08) << "leg " << leg << ", period " << k.period_s;
    }
  }
}

TEST(NmpcClosedLoopTest, AliengoWalksWithTheSameParameters) { ExpectWalksOnRoughTerrain("aliengo", Rough(4), 1.5); }

TEST(NmpcClosedLoopTest, CrawlWalksOnFlatGround) {
  NmpcParams p;
  p.gait = "crawl";
  WalkOptions w;
  w.command.v_x_mps = 0.2;
  w.duration_s = 4.0;
  const WalkResult r = RunWalk(Robot("go2"), Flat(), p, w);
  EXPECT_FALSE(r.fell) << r.fall_reason;
  EXPECT_GT(r.distance_m, 0.5);
}

TEST(NmpcClosedLoopTest, MumpsRemainsSelectableAndWalks) {
  NmpcParams p;
  p.linear_solver = "mumps";
  WalkOptions w;
  w.command.v_x_mps = 0.3;
  w.duration_s = 2.0;
  const WalkResult r = RunWalk(Robot("go2"), Flat(), p, w);
  EXPECT_FALSE(r.fell) << r.fall_reason;
  EXPECT_GT(r.distance_m, 0.4);
}

TEST(NmpcClosedLoopTest, TheSameWalkTwiceGivesTheSameTrajectory) {
  WalkOptions w;
  w.command.v_x_mps = 0.3;
  w.command.omega_z_radps = 0.2;
  w.duration_s = 1.5;
  const WalkResult a = RunWalk(Robot("go2"), Rough(5), {}, w);
  const WalkResult b = RunWalk(Robot("go2"), Rough(5), {}, w);
  ASSERT_EQ(a.solves.size(), b.solves.size());
  EXPECT_EQ(a.distance_m, b.distance_m);
  for (std::size_t i = 0; i < a.solves.size(); ++i) {
    EXPECT_EQ(a.solves[i].iterations, b.solves[i].iterations) << i;
    EXPECT_EQ(a.solves[i].cost, b.solves[i].cost) << i;
  }
}

TEST(NmpcBenchTest, ReportsSaneStatisticsOnAShortWalk) {
  const NmpcBenchResult r = RunNmpcBench(Robot("go2"), {}, /*walk_s=*/1.0, /*repeats=*/1);
  EXPECT_GT(r.solves, 40);
  EXPECT_GT(r.median_ms, 0.0);
  EXPECT_GE(r.p99_ms, r.median_ms);
  EXPECT_GT(r.median_cpu_ms, 0.0);
  EXPECT_GE(r.p99_cpu_ms, r.median_cpu_ms);
  EXPECT_GT(r.mean_iterations, 0.5);
  EXPECT_GE(r.converged_fraction, 0.99);
  EXPECT_NEAR(r.horizon_s, 0.24, 1e-12);
  const ClosedLoopBenchResult c = RunClosedLoopBench(Robot("go2"), {}, /*sim_s=*/1.0);
  EXPECT_FALSE(c.fell);
  EXPECT_NEAR(c.mpc_hz, 50.0, 1.0);
  EXPECT_GT(c.realtime_factor, 0.0);
}

// Slip handled where it happens: crossing a μ 0.12 strip in μ 1 ground
// (x ∈ [1, 2) m), the friction the NMPC plans with drops below the strip's
// once the feet slide there, and returns towards the nominal on the far
// side; the robot crosses without a fall. (Without the estimate the same
// walk falls on the strip: docs/heterogeneous.md, "Terrain-aware
// Execution".)
TEST(NmpcClosedLoopTest, PlansWithTheFrictionOfAnIceStripOnceItsFeetSlideThere) {
  TerrainContext c = Flat();
  GroundPatch ice;
  ice.x_from_m = 1.0;
  ice.x_to_m = 2.0;
  ice.friction = 0.12;
  c.patches = {ice};
  WalkOptions w;
  w.command.v_x_mps = 0.3;
  w.command.body_height_m = 0.28;
  w.duration_s = 16.0;
  w.stop_after_distance_m = 3.3;
  const NmpcParams params;
  const double nominal = std::min(params.friction_coefficient, params.friction_safety * c.friction);
  double lowest_on_strip = nominal, last = nominal;
  const WalkResult r = RunWalk(Robot("go2"), c, params, w, [&](const NlpData& d, const SolveOutcome&) {
    const double mu_cone = d.friction_coefficient * std::sqrt(2.0);  // the inscribed pyramid's cone
    const double x = d.x0(StateIndex::kPos);
    if (x > 1.0 && x < 2.2) lowest_on_strip = std::min(lowest_on_strip, mu_cone);
    last = mu_cone;
  });
  EXPECT_FALSE(r.fell) << r.fall_reason << " at t = " << r.sim_time_s;
  EXPECT_GE(r.distance_m, 3.3);
  EXPECT_LT(lowest_on_strip, ice.friction) << "planned with more than the strip carries";
  EXPECT_GT(last, 0.5 * nominal) << "no recovery after the strip";
}

}  // namespace
}  // namespace tracer::nmpc

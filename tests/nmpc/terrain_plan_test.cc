// The nmpc Execution's terrain awareness on synthetic height maps whose
// answers are known in closed form: a step edge, a pit, a plane and a
// staircase; and the slip estimator on feet with a known force ratio.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/terrain.h"
#include "plugins/execution/nmpc/slip_estimator.h"
#include "plugins/execution/nmpc/swing.h"
#include "plugins/execution/nmpc/terrain_plan.h"

namespace tracer::nmpc {
namespace {

constexpr double kCell = 0.02;
constexpr double kFootRadius = 0.022;

// A 4 m × 2 m grid starting at (−1, −1) whose node heights are f(x, y).
template <typename F>
TerrainMap Grid(F f) {
  const int nx = 201, ny = 101;
  std::vector<double> h(static_cast<std::size_t>(nx) * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) h[static_cast<std::size_t>(iy) * nx + ix] = f(-1.0 + ix * kCell, -1.0 + iy * kCell);
  return TerrainMap(nx, ny, kCell, Eigen::Vector2d(-1.0, -1.0), std::move(h));
}

// A 0.10 m step up at x = 1.0 (a one-cell ramp from node 0.98 to node 1.00).
TerrainMap Step() {
  return Grid([](double x, double) { return x >= 1.0 - 1e-9 ? 0.10 : 0.0; });
}

TEST(FootholdSearchTest, KeepsTheNominalFootholdOnAPlane) {
  const TerrainMap plane = Grid([](double x, double y) { return 0.3 * x - 0.1 * y; });
  const FootholdSearchParams p;
  const Eigen::Vector2d nominal(0.513, 0.207);
  EXPECT_NEAR(SupportUnevenness_m(plane, nominal, p), 0.0, 1e-12);
  EXPECT_EQ(SearchFoothold(plane, nominal, p), nominal);
}

TEST(FootholdSearchTest, MovesAFootOffAStepEdgeToTheNearerEvenSide) {
  const TerrainMap step = Step();
  const FootholdSearchParams p;
  // Nominal just before the ramp: the nearest even support is further back,
  // with the whole support disc on the lower level.
  for (const double x0 : {0.97, 0.99, 1.01}) {
    const Eigen::Vector2d nominal(x0, 0.3);
    EXPECT_GT(SupportUnevenness_m(step, nominal, p), 0.05) << x0;
    const Eigen::Vector2d chosen = SearchFoothold(step, nominal, p);
    EXPECT_LE(SupportUnevenness_m(step, chosen, p), p.flatness_tolerance_m) << x0;
    // The disc lies wholly on one level: clear of the ramp [0.98, 1.00].
    EXPECT_TRUE(chosen.x() + p.support_radius_m <= 0.98 + 1e-9 || chosen.x() - p.support_radius_m >= 1.0 - 1e-9)
        << x0 << " -> " << chosen.x();
    // The nearest such candidate on the grid: no more than one step further.
    const double needed = std::min(std::abs(0.98 - p.support_radius_m - x0), std::abs(1.0 + p.support_radius_m - x0));
    EXPECT_LE((chosen - nominal).norm(), needed + p.grid_step_m + 1e-9) << x0;
    EXPECT_NEAR(chosen.y(), nominal.y(), 1e-12) << "an edge along y moves the foot along x only";
  }
}

TEST(FootholdSearchTest, StepsOutOfAPitOntoTheNearestRim) {
  // A 0.08 m square pit, 0.05 m deep, centred at (0.5, 0).
  const TerrainMap pit = Grid([](double x, double y) {
    return (std::abs(x - 0.5) < 0.04 + 1e-9 && std::abs(y) < 0.04 + 1e-9) ? -0.05 : 0.0;
  });
  const FootholdSearchParams p;
  const Eigen::Vector2d nominal(0.51, 0.0);
  const Eigen::Vector2d chosen = SearchFoothold(pit, nominal, p);
  EXPECT_GT(SupportUnevenness_m(pit, nominal, p), 0.04);
  EXPECT_LE(SupportUnevenness_m(pit, chosen, p), p.flatness_tolerance_m);
  // The foot itself is clear of the pit and its one-cell border (the box
  // |x − 0.5|, |y| ≤ 0.06): its contact disc does not reach it.
  const double dx = std::max(0.0, std::abs(chosen.x() - 0.5) - 0.06);
  const double dy = std::max(0.0, std::abs(chosen.y()) - 0.06);
  EXPECT_GE(std::hypot(dx, dy), kFootRadius) << chosen.transpose();
  EXPECT_LE((chosen - nominal).norm(), p.search_radius_m + 1e-12);
}

TEST(FootholdSearchTest, KeepsTheNominalWhenNothingNearbyIsBetter) {
  // Steps every 0.04 m: no even disc within reach; the nominal stays.
  const TerrainMap saw = Grid([](double x, double) { return 0.05 * std::floor(x / 0.04); });
  FootholdSearchParams p;
  p.search_radius_m = 0.02;
  const Eigen::Vector2d nominal(0.5, 0.1);
  const double u0 = SupportUnevenness_m(saw, nominal, p);
  const Eigen::Vector2d chosen = SearchFoothold(saw, nominal, p);
  EXPECT_LE(SupportUnevenness_m(saw, chosen, p), u0);
}

// The swing's sphere bottom over the ground along the whole path.
double LowestClearance(const TerrainMap& t, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const SwingShape& shape, double skip_near_ends_m) {
  double lowest = 1e9;
  for (int i = 0; i <= 400; ++i) {
    const SwingSample s = SwingTrajectory(p0, p1, shape.apex_m, 0.2, i / 400.0, shape.lift_fraction);
    const Eigen::Vector2d xy = s.p_m.head<2>();
    if ((xy - p0.head<2>()).norm() < skip_near_ends_m || (xy - p1.head<2>()).norm() < skip_near_ends_m) continue;
    lowest = std::min(lowest, s.p_m.z() - kFootRadius - MaxHeightInDisc_m(t, xy, kFootRadius));
  }
  return lowest;
}

TEST(SwingClearanceTest, KeepsTheCommandedSwingOnFlatGround) {
  const TerrainMap flat = Grid([](double, double) { return 0.0; });
  const Eigen::Vector3d p0(0.2, 0.1, kFootRadius), p1(0.45, 0.1, kFootRadius);
  const SwingShape s = PlanSwingShape(flat, p0, p1, 0.07, kFootRadius, {});
  EXPECT_EQ(s.apex_m, 0.07);
  EXPECT_EQ(s.lift_fraction, 0.0);
}

TEST(SwingClearanceTest, ClearsARiserBetweenLiftOffAndTouchdown) {
  const TerrainMap step = Step();
  const SwingClearanceParams p;
  // From the lower tread over the 0.10 m riser onto the upper one: the
  // plain path with a 0.02 m apex runs into the riser.
  const Eigen::Vector3d p0(0.82, 0.1, kFootRadius), p1(1.2, 0.1, 0.10 + kFootRadius);
  const double skip = kFootRadius + kCell;
  EXPECT_LT(LowestClearance(step, p0, p1, SwingShape{0.02, 0.0}, skip), 0.0);
  const SwingShape s = PlanSwingShape(step, p0, p1, 0.02, kFootRadius, p);
  EXPECT_GT(s.apex_m, 0.02);
  EXPECT_LE(s.apex_m, p.max_apex_m);
  EXPECT_EQ(s.lift_fraction, p.lift_fraction);
  // The planned path keeps the margin over every point it was checked on,
  // and (to the sampling) over the whole path.
  EXPECT_GT(LowestClearance(step, p0, p1, s, skip), p.margin_m - 0.01);
}

TEST(SwingClearanceTest, RaisesAPathThatPassesTooCloseToTheEdge) {
  // Landing just past the riser with a 0.05 m apex: the plain path passes
  // the edge closer than the margin; the planned one keeps it.
  const TerrainMap step = Step();
  const SwingClearanceParams p;
  const Eigen::Vector3d p0(0.82, 0.1, kFootRadius), p1(1.08, 0.1, 0.10 + kFootRadius);
  const double skip = kFootRadius + kCell;
  EXPECT_LT(LowestClearance(step, p0, p1, SwingShape{0.05, 0.0}, skip), p.margin_m);
  const SwingShape s = PlanSwingShape(step, p0, p1, 0.05, kFootRadius, p);
  EXPECT_GT(LowestClearance(step, p0, p1, s, skip), p.margin_m - 0.01);
}

TEST(SwingClearanceTest, LiftsBeforeMovingForward) {
  const Eigen::Vector3d p0(0.0, 0.0, 0.0), p1(0.3, 0.0, 0.1);
  const double a = 0.15;
  const SwingSample early = SwingTrajectory(p0, p1, 0.1, 0.2, 0.1, a);
  EXPECT_DOUBLE_EQ(early.p_m.x(), 0.0) << "no forward motion inside the lift share";
  EXPECT_GT(early.p_m.z(), 0.0);
  const SwingSample late = SwingTrajectory(p0, p1, 0.1, 0.2, 0.9, a);
  EXPECT_DOUBLE_EQ(late.p_m.x(), 0.3) << "over the touchdown point before the descent ends";
  // The horizontal velocity is the derivative of the position (central
  // differences), also with the delay.
  const double h = 1e-6, tau = 0.4;
  const SwingSample m = SwingTrajectory(p0, p1, 0.1, 0.2, tau - h, a);
  const SwingSample pl = SwingTrajectory(p0, p1, 0.1, 0.2, tau + h, a);
  const SwingSample c = SwingTrajectory(p0, p1, 0.1, 0.2, tau, a);
  EXPECT_NEAR(c.v_mps.x(), (pl.p_m.x() - m.p_m.x()) / (2 * h) / 0.2, 1e-6);
  EXPECT_NEAR(c.a_mps2.x(), (pl.v_mps.x() - m.v_mps.x()) / (2 * h) / 0.2, 1e-4);
  EXPECT_NEAR(c.v_mps.z(), (pl.p_m.z() - m.p_m.z()) / (2 * h) / 0.2, 1e-6);
}

TEST(TerrainPlaneTest, RecoversAPlaneExactly) {
  const TerrainMap plane = Grid([](double x, double y) { return 0.05 + 0.3 * x - 0.1 * y; });
  const TerrainPlane fit = FitTerrainPlane(plane, Eigen::Vector2d(0.5, 0.1), 0.4, 0.2, 0.1);
  EXPECT_NEAR(fit.height_m, 0.05 + 0.15 - 0.01, 1e-12);
  EXPECT_NEAR(fit.gradient.x(), 0.3, 1e-12);
  EXPECT_NEAR(fit.gradient.y(), -0.1, 1e-12);
  // Uphill along +x: the trunk pitches nose-up (negative pitch).
  EXPECT_NEAR(PitchAlongPlane_rad(fit, 0.0, 1.0, 1.0), -std::atan(0.3), 1e-12);
  EXPECT_NEAR(PitchAlongPlane_rad(fit, 0.0, 1.0, 0.2), -0.2, 1e-12);
  EXPECT_NEAR(PitchAlongPlane_rad(fit, M_PI, 0.5, 1.0), 0.5 * std::atan(0.3), 1e-12);
}

TEST(TerrainPlaneTest, AveragesAStaircaseIntoItsIncline) {
  // 0.15 m risers every 0.30 m: mean incline 0.5.
  const TerrainMap stairs = Grid([](double x, double) { return 0.15 * std::floor(x / 0.3); });
  for (const double x : {0.3, 0.4, 0.5, 0.6}) {
    const TerrainPlane fit = FitTerrainPlane(stairs, Eigen::Vector2d(x, 0.0), 0.0, 0.2, 0.1);
    EXPECT_NEAR(fit.gradient.x(), 0.5, 0.2) << x;
    EXPECT_NEAR(fit.gradient.y(), 0.0, 1e-12) << x;
    // Between the treads the plane passes: within one riser of the ground.
    EXPECT_NEAR(fit.height_m, stairs.HeightAt(x, 0.0), 0.15) << x;
  }
}

StanceFootSample Foot(double x_m, double tangential_N, double normal_N) {
  StanceFootSample f;
  f.stance = true;
  f.time_in_stance_s = 0.1;
  f.p_W_foot_m = Eigen::Vector3d(x_m, 0.0, 0.02);
  f.f_W_cmd_N = Eigen::Vector3d(tangential_N, 0.0, normal_N);
  return f;
}

TEST(SlipEstimatorTest, DropsToTheMarginTimesTheRatioThatSlidAndRecovers) {
  SlipParams p;
  p.margin = 0.7;
  p.recovery_time_s = 1.0;
  p.slip_distance_m = 0.03;
  SlipEstimator est(p);
  est.Reset(0.8);
  std::array<StanceFootSample, kNumLegs> feet{};
  feet[0] = Foot(0.0, 10.0, 100.0);
  feet[1] = Foot(1.0, 20.0, 100.0);
  EXPECT_FALSE(est.Update(0.002, feet));  // references taken
  // Foot 0 rolls 1 cm (no slide); foot 1 slides 4 cm at a commanded ratio
  // 0.2: the ground held less than 0.2, plan with 0.7 × 0.2.
  feet[0].p_W_foot_m.x() = 0.01;
  feet[1].p_W_foot_m.x() = 1.04;
  EXPECT_TRUE(est.Update(0.002, feet));
  EXPECT_NEAR(est.friction(), 0.14, 1e-12);
  // The reference moved with the foot: standing there is no new slide, and
  // the estimate relaxes: after one time constant 1 − e⁻¹ of the way back.
  for (int i = 0; i < 500; ++i) EXPECT_FALSE(est.Update(0.002, feet));
  const double expected = 0.8 - (0.8 - 0.14) * std::pow(1.0 - 0.002, 500);
  EXPECT_NEAR(est.friction(), expected, 1e-12);
  EXPECT_NEAR(est.friction(), 0.8 - 0.66 * std::exp(-1.0), 2e-3);
}

TEST(SlipEstimatorTest, SlidingAlongTheNormalIsNotSlip) {
  // On a 45° plane a foot sinking into compliant ground moves along the
  // normal: no tangential travel, no slip.
  SlipEstimator est;
  est.Reset(0.5);
  std::array<StanceFootSample, kNumLegs> feet{};
  feet[0] = Foot(0.0, 10.0, 100.0);
  feet[0].n_W = Eigen::Vector3d(-1.0, 0.0, 1.0).normalized();
  feet[0].f_W_cmd_N = 100.0 * feet[0].n_W;
  est.Update(0.002, feet);
  feet[0].p_W_foot_m += 0.05 * feet[0].n_W;
  EXPECT_FALSE(est.Update(0.002, feet));
  EXPECT_DOUBLE_EQ(est.friction(), 0.5);
}

TEST(SlipEstimatorTest, IgnoresLandingFeetSwingLegsAndForcesItNeverCommanded) {
  SlipEstimator est;
  est.Reset(0.5);
  std::array<StanceFootSample, kNumLegs> feet{};
  for (auto& f : feet) f = Foot(0.0, 20.0, 100.0);
  feet[0].time_in_stance_s = 0.0;  // still settling: never referenced
  feet[2].f_W_cmd_N.setZero();     // no force: nothing to learn
  feet[3].f_W_cmd_N = Eigen::Vector3d(0.0, 0.0, -5.0);
  est.Update(0.002, feet);
  feet[1].stance = false;  // lifted off: its reference is dropped
  for (auto& f : feet) f.p_W_foot_m.x() = 0.1;
  EXPECT_FALSE(est.Update(0.002, feet));
  EXPECT_DOUBLE_EQ(est.friction(), 0.5);
  // The floor holds whatever the ratio.
  feet[1] = Foot(0.1, 0.1, 100.0);
  est.Update(0.002, feet);
  feet[1].p_W_foot_m.x() = 0.2;
  EXPECT_TRUE(est.Update(0.002, feet));
  EXPECT_DOUBLE_EQ(est.friction(), est.params().min_friction);
}

}  // namespace
}  // namespace tracer::nmpc

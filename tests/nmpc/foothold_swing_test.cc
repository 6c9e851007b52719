#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "core/model/terrain.h"
#include "plugins/execution/nmpc/foothold.h"
#include "plugins/execution/nmpc/leg_control.h"
#include "plugins/execution/nmpc/swing.h"

namespace tracer::nmpc {
namespace {

FootholdQuery StandingQuery() {
  FootholdQuery q;
  q.p_W_base_xy_m = Eigen::Vector2d(1.0, 2.0);
  q.p_B_hip_xy_m = Eigen::Vector2d(0.19, 0.14);
  q.stance_duration_s = 0.3;
  q.height_m = 0.28;
  q.foot_radius_m = 0.022;
  return q;
}

TEST(FootholdTest, StandingStillLandsUnderTheHip) {
  const FootholdPlanner planner;
  const Eigen::Vector2d p = planner.PlanXY(StandingQuery());
  EXPECT_NEAR(p.x(), 1.19, 1e-12);
  EXPECT_NEAR(p.y(), 2.14, 1e-12);
}

TEST(FootholdTest, RaibertTermIsHalfTheStanceAtTheCommandedSpeed) {
  const FootholdPlanner planner;
  FootholdQuery q = StandingQuery();
  q.v_x_ref_mps = 0.3;
  q.v_W_xy_mps = Eigen::Vector2d(0.3, 0.0);  // tracking: no capture-point term
  q.time_to_touchdown_s = 0.1;
  const Eigen::Vector2d p = planner.PlanXY(q);
  // Hip travels 0.03 m before touchdown; Raibert adds 0.3 × 0.3 / 2.
  EXPECT_NEAR(p.x(), 1.19 + 0.03 + 0.045, 1e-12);
  EXPECT_NEAR(p.y(), 2.14, 1e-12);
}

TEST(FootholdTest, CapturePointStepsIntoAVelocityErrorAndIsClipped) {
  FootholdParams params;
  params.max_capture_offset_m = 0.05;
  const FootholdPlanner planner(params);
  FootholdQuery q = StandingQuery();
  q.v_W_xy_mps = Eigen::Vector2d(0.0, 0.1);  // drifting left
  const double expected = std::sqrt(0.28 / 9.81) * 0.1;
  EXPECT_NEAR(planner.PlanXY(q).y() - 2.14, expected, 1e-12);
  q.v_W_xy_mps = Eigen::Vector2d(0.0, 2.0);
  EXPECT_NEAR(planner.PlanXY(q).y() - 2.14, 0.05, 1e-12);
}

TEST(FootholdTest, TotalOffsetFromTheHipIsClipped) {
  FootholdParams params;
  params.max_step_offset_m = 0.1;
  const FootholdPlanner planner(params);
  FootholdQuery q = StandingQuery();
  q.v_x_ref_mps = 2.0;
  q.v_W_xy_mps = Eigen::Vector2d(2.0, 0.0);
  EXPECT_NEAR((planner.PlanXY(q) - Eigen::Vector2d(1.19, 2.14)).norm(), 0.1, 1e-12);
}

TEST(FootholdTest, TurningRotatesTheHipAboutTheTrunk) {
  const FootholdPlanner planner;
  FootholdQuery q = StandingQuery();
  q.omega_z_ref_radps = 0.5;
  q.time_to_touchdown_s = 0.2;
  q.stance_duration_s = 0.0;  // isolate the hip rotation
  const Eigen::Vector2d p = planner.PlanXY(q) - q.p_W_base_xy_m;
  EXPECT_NEAR(std::atan2(p.y(), p.x()) - std::atan2(0.14, 0.19), 0.1, 1e-12);
  EXPECT_NEAR(p.norm(), q.p_B_hip_xy_m.norm(), 1e-12);
}

TEST(FootholdTest, ProjectsOntoTheTerrainAlongItsNormal) {
  // A plane rising 0.2 m per metre along x.
  std::vector<double> h;
  const int n = 21;
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) h.push_back(0.2 * (ix * 0.5 - 5.0));
  const TerrainMap slope(n, n, 0.5, Eigen::Vector2d(-5.0, -5.0), h);
  const FootholdPlanner planner;
  const Foothold f = planner.Plan(StandingQuery(), slope);
  EXPECT_NEAR(f.p_W_ground_m.z(), 0.2 * 1.19, 1e-9);
  const Eigen::Vector3d n_expected = Eigen::Vector3d(-0.2, 0.0, 1.0).normalized();
  EXPECT_LT((f.n_W - n_expected).norm(), 1e-9);
  EXPECT_LT((f.p_W_foot_m - (f.p_W_ground_m + 0.022 * n_expected)).norm(), 1e-12);
}

TEST(SwingTest, StartsAndEndsAtRestOnTheEndPoints) {
  const Eigen::Vector3d p0(0.0, 0.1, 0.02), p1(0.12, 0.1, 0.05);
  const SwingSample a = SwingTrajectory(p0, p1, 0.07, 0.2, 0.0);
  const SwingSample b = SwingTrajectory(p0, p1, 0.07, 0.2, 1.0);
  EXPECT_LT((a.p_m - p0).norm(), 1e-12);
  EXPECT_LT((b.p_m - p1).norm(), 1e-12);
  EXPECT_LT(a.v_mps.norm(), 1e-12);
  EXPECT_LT(b.v_mps.norm(), 1e-12);
}

TEST(SwingTest, ApexIsTheRequestedHeightAboveTheLineAtMidSwing) {
  // The "line" between the end points is traversed with the same blend as
  // the horizontal motion; the foot rises above it by at most the apex.
  const Eigen::Vector3d p0(0.0, 0.0, 0.0), p1(0.1, 0.0, 0.04);
  const SwingSample mid = SwingTrajectory(p0, p1, 0.07, 0.2, 0.5);
  EXPECT_NEAR(mid.p_m.z(), 0.02 + 0.07, 1e-12);
  EXPECT_NEAR(mid.p_m.x(), 0.05, 1e-12);
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    const SwingSample s = SwingTrajectory(p0, p1, 0.07, 0.2, t);
    const double line_z = p0.z() + (s.p_m.x() - p0.x()) / (p1.x() - p0.x()) * (p1.z() - p0.z());
    EXPECT_LE(s.p_m.z() - line_z, 0.07 + 1e-12);
    EXPECT_GE(s.p_m.z() - line_z, 0.0);
  }
}

TEST(SwingTest, VelocityAndAccelerationAreTheDerivativesOfPosition) {
  const Eigen::Vector3d p0(0.0, 0.1, 0.02), p1(0.12, 0.05, 0.05);
  const double T = 0.25, h = 1e-6;
  for (double t = 0.05; t < 1.0; t += 0.1) {
    const SwingSample s = SwingTrajectory(p0, p1, 0.06, T, t);
    const SwingSample sp = SwingTrajectory(p0, p1, 0.06, T, t + h / T);
    const SwingSample sm = SwingTrajectory(p0, p1, 0.06, T, t - h / T);
    EXPECT_LT((s.v_mps - (sp.p_m - sm.p_m) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((s.a_mps2 - (sp.v_mps - sm.v_mps) / (2 * h)).norm(), 1e-4);
  }
}

TEST(LegControlTest, StanceTorqueIsTheVirtualWorkOfMinusTheForce) {
  // τᵀ q̇ must equal the power the leg delivers to the ground, −f · v_foot,
  // for any joint rate (virtual work), with the force given in the world.
  Eigen::Matrix3d J;
  J << 0.0, -0.2, -0.1, 0.25, 0.0, 0.0, -0.05, 0.1, 0.2;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.5, 1.0).normalized()).toRotationMatrix();
  const Eigen::Vector3d f_W(5.0, -3.0, 60.0);
  const Eigen::Vector3d tau = StanceTorque(J, R, f_W);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d qd = Eigen::Vector3d::Unit(k);
    const Eigen::Vector3d v_W = R * (J * qd);  // foot velocity relative to the trunk, in W
    EXPECT_NEAR(tau.dot(qd), -f_W.dot(v_W), 1e-12);
  }
}

TEST(LegControlTest, SwingTorqueIsTaskSpacePdPlusFeedForward) {
  const Eigen::Matrix3d J = Eigen::Vector3d(0.2, 0.3, 0.25).asDiagonal();
  SwingGains g;
  g.kp_Npm = 400.0;
  g.kd_Nspm = 8.0;
  g.feedforward_mass_kg = 0.5;
  const Eigen::Vector3d tau = SwingTorque(J, Eigen::Vector3d(0.1, 0.1, -0.25), Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d(0.11, 0.1, -0.25), Eigen::Vector3d(0.0, 0.0, 0.1),
                                          Eigen::Vector3d(0.0, 0.0, 2.0), g);
  EXPECT_NEAR(tau.x(), 0.2 * 400.0 * 0.01, 1e-12);
  EXPECT_NEAR(tau.y(), 0.0, 1e-12);
  EXPECT_NEAR(tau.z(), 0.25 * (8.0 * 0.1 + 0.5 * 2.0), 1e-12);
}

TEST(LegControlTest, JointGuardClipsEffortAndPushesBackNearLimits) {
  JointGuard guard;
  guard.lower_rad = Eigen::Vector3d(-1.0, -1.0, -1.0);
  guard.upper_rad = Eigen::Vector3d(1.0, 1.0, 1.0);
  guard.effort_Nm = Eigen::Vector3d(10.0, 10.0, 10.0);
  const Eigen::VectorXd tau = guard.Apply(Eigen::Vector3d(50.0, -3.0, 3.0), Eigen::Vector3d(0.0, -0.98, 0.99),
                                          Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(tau(0), 10.0);  // clipped
  EXPECT_GT(tau(1), 0.0);          // pushed away from the lower limit despite −3 commanded
  EXPECT_LT(tau(2), 0.0);          // pushed away from the upper limit despite +3 commanded
  const Eigen::VectorXd free = guard.Apply(Eigen::Vector3d(2.0, -3.0, 3.0), Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero());
  EXPECT_EQ(free, Eigen::Vector3d(2.0, -3.0, 3.0));  // untouched inside the margins
}

}  // namespace
}  // namespace tracer::nmpc

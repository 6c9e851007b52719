#include "core/sim/world.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/model/portable_random.h"
#include "tests/sim/sim_test_util.h"

namespace tracer {
namespace {

using test::Aliengo;
using test::FlatContext;
using test::Go2;
using test::PerlinContext;
using test::StandTorques;

constexpr double kG = 9.81;

JointTorques Zero(const World& w) { return JointTorques{Eigen::VectorXd::Zero(w.model().num_joints())}; }

void Stand(World& w, int steps) {
  const Eigen::VectorXd q = w.model().home_q_rad();
  for (int i = 0; i < steps; ++i) w.Step(StandTorques(w, w.TrueState(), q));
}

double NormalForceSum(const World& w) {
  double s = 0.0;
  for (const FootSensing& f : w.Feet()) s += f.normal_force_N;
  return s;
}

TEST(WorldTest, FreeFallMatchesGravity) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d(0, 0, 2.0), 0.0, Go2().home_q_rad());  // 2 m clearance: no contact in 0.5 s
  const double z0 = w.TrueState().p_W_base_m.z();
  const int steps = static_cast<int>(std::lround(0.5 / w.dt_s()));
  for (int i = 0; i < steps; ++i) w.Step(Zero(w));
  const double t = w.time_s();
  ASSERT_NEAR(t, 0.5, 1e-12);
  const RobotState x = w.TrueState();
  const double g_from_velocity = -x.v_W_base_mps.z() / t;
  const double g_from_drop = 2.0 * (z0 - x.p_W_base_m.z()) / (t * t);
  EXPECT_NEAR(g_from_velocity, kG, 0.005 * kG);
  // Semi-implicit Euler drops 1 + dt/t times the exact distance (0.4 % here).
  EXPECT_NEAR(g_from_drop, kG, 0.005 * kG);
  EXPECT_LT(x.v_W_base_mps.head<2>().norm(), 1e-9);
  for (const FootSensing& f : w.Feet()) EXPECT_FALSE(f.contact);
}

TEST(WorldTest, HomePoseSettlesAtTheKinematicHeight) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 1000);  // 2 s
  EXPECT_NEAR(w.TrueState().p_W_base_m.z(), Go2().nominal_standing_height_m(), 0.01);
  EXPECT_LT(w.RollPitchYaw().head<2>().cwiseAbs().maxCoeff(), 0.01);
}

TEST(WorldTest, ContactNormalForcesSumToTheWeight) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 1000);
  const double mg = Go2().total_mass_kg() * kG;
  double mean = 0.0, worst = 0.0;
  const int n = 250;
  for (int i = 0; i < n; ++i) {
    Stand(w, 1);
    const double s = NormalForceSum(w);
    mean += s / n;
    worst = std::max(worst, std::abs(s - mg) / mg);
    for (const FootSensing& f : w.Feet()) ASSERT_TRUE(f.established);
  }
  EXPECT_NEAR(mean, mg, 0.02 * mg);
  EXPECT_LT(worst, 0.05);
}

TEST(WorldTest, PayloadAddsToTheSupportedWeight) {
  TerrainContext c = FlatContext();
  c.payload_kg = 3.0;
  World w(Go2(), c);
  EXPECT_NEAR(w.model().total_mass_kg(), Go2().total_mass_kg() + 3.0, 1e-12);
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 1000);
  double mean = 0.0;
  for (int i = 0; i < 100; ++i) {
    Stand(w, 1);
    mean += NormalForceSum(w) / 100;
  }
  EXPECT_NEAR(mean, (Go2().total_mass_kg() + 3.0) * kG, 0.02 * (Go2().total_mass_kg() + 3.0) * kG);
}

TEST(WorldTest, AliengoLoadsAndStands) {
  World w(Aliengo(), FlatContext());
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Aliengo().home_q_rad());
  Stand(w, 1000);
  EXPECT_NEAR(w.TrueState().p_W_base_m.z(), Aliengo().nominal_standing_height_m(), 0.01);
  double mean = 0.0;
  for (int i = 0; i < 100; ++i) {
    Stand(w, 1);
    mean += NormalForceSum(w) / 100;
  }
  const double mg = Aliengo().total_mass_kg() * kG;
  EXPECT_NEAR(mean, mg, 0.02 * mg);
}

TEST(WorldTest, CompliantGroundActsAsASpring) {
  TerrainContext c = FlatContext();
  c.contact_stiffness_Npm = 2e4;
  c.contact_damping_Nspm = 500.0;
  World w(Go2(), c);
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 1500);
  for (const FootSensing& f : w.Feet()) {
    const double sink = Go2().foot_radius_m(0) - f.p_W_foot_m.z();
    EXPECT_NEAR(sink, f.normal_force_N / c.contact_stiffness_Npm, 0.05 * sink);
  }
  // Rigid ground (the default) barely yields under the same load.
  World rigid(Go2(), FlatContext());
  rigid.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(rigid, 500);
  for (const FootSensing& f : rigid.Feet()) EXPECT_LT(Go2().foot_radius_m(0) - f.p_W_foot_m.z(), 2e-4);
}

TEST(WorldTest, ResetPlacesTheFeetOnRoughTerrain) {
  World w(Go2(), PerlinContext(3));
  w.Reset(Eigen::Vector3d(1.0, -0.5, 0.0), 0.7, Go2().home_q_rad());
  // Lowest clearance of the foot spheres is ~0 (touching), none below ground.
  double min_gap = 1.0;
  for (const FootSensing& f : w.Feet()) {
    const double h = w.terrain().HeightAt(f.p_W_foot_m.x(), f.p_W_foot_m.y());
    const double gap = f.p_W_foot_m.z() - Go2().foot_radius_m(0) - h;
    EXPECT_GT(gap, -1e-3);
    min_gap = std::min(min_gap, gap);
  }
  EXPECT_LT(min_gap, 2e-3);
  EXPECT_NEAR(w.RollPitchYaw().z(), 0.7, 1e-12);
  Stand(w, 500);
  for (const FootSensing& f : w.Feet()) EXPECT_TRUE(f.established);
  EXPECT_LT(w.RollPitchYaw().head<2>().cwiseAbs().maxCoeff(), 0.1);
}

TEST(WorldTest, SameTorquesGiveBitIdenticalTrajectories) {
  auto run = [](World& w) {
    w.Reset(Eigen::Vector3d::Zero(), 0.3, Go2().home_q_rad());
    SplitMix64 rng(99);
    std::vector<double> trace;
    for (int i = 0; i < 500; ++i) {
      JointTorques u = StandTorques(w, w.TrueState(), Go2().home_q_rad());
      for (int j = 0; j < u.tau_Nm.size(); ++j) u.tau_Nm[j] += 8.0 * (rng.Uniform01() - 0.5);
      w.Step(u);
      const RobotState x = w.TrueState();
      trace.insert(trace.end(), x.q_rad.data(), x.q_rad.data() + x.q_rad.size());
      trace.insert(trace.end(), x.qd_radps.data(), x.qd_radps.data() + x.qd_radps.size());
      trace.insert(trace.end(), x.p_W_base_m.data(), x.p_W_base_m.data() + 3);
      trace.insert(trace.end(), x.q_WB.coeffs().data(), x.q_WB.coeffs().data() + 4);
      for (const FootSensing& f : w.Feet()) trace.push_back(f.normal_force_N);
    }
    return trace;
  };
  World a(Go2(), PerlinContext(1));
  World b(Go2(), PerlinContext(1));
  const std::vector<double> ta = run(a);
  const std::vector<double> tb = run(b);
  ASSERT_EQ(ta.size(), tb.size());
  EXPECT_EQ(std::memcmp(ta.data(), tb.data(), ta.size() * sizeof(double)), 0);
  // Reset rebuilds the scene: a second episode on the same World replays too.
  const std::vector<double> ta2 = run(a);
  EXPECT_EQ(std::memcmp(ta.data(), ta2.data(), ta.size() * sizeof(double)), 0);
}

TEST(WorldTest, SlidingFootReportsTheSlidingSpeed) {
  // On frictionless ground nothing slows a standing robot pushed sideways:
  // every foot slides at the imposed speed.
  World w(Go2(), FlatContext(/*friction=*/0.0));
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 250);
  const double v = 0.3;
  w.SetBaseVelocity(Eigen::Vector3d(v, 0.2, 0), Eigen::Vector3d::Zero());
  const double speed = std::hypot(v, 0.2);
  Stand(w, 25);
  for (int i = 0; i < 50; ++i) {
    Stand(w, 1);
    for (const FootSensing& f : w.Feet()) {
      ASSERT_TRUE(f.established);
      EXPECT_NEAR(f.slip_speed_mps, speed, 0.05 * speed);
      EXPECT_GT(f.v_W_slip_mps.normalized().dot(Eigen::Vector3d(v, 0.2, 0).normalized()), 0.99);
    }
  }
}

TEST(WorldTest, PlantedFootReportsNoSlip) {
  World w(Go2(), PerlinContext(2));
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 500);
  for (int i = 0; i < 250; ++i) {
    Stand(w, 1);
    for (const FootSensing& f : w.Feet()) {
      ASSERT_TRUE(f.established);
      EXPECT_LT(f.slip_speed_mps, 0.005);
    }
  }
}

TEST(WorldTest, SlipCountsOnlyAtEstablishedContacts) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d(0, 0, 0.01), 0.0, Go2().home_q_rad());  // 1 cm drop
  const int need = w.options().established_contact_steps;
  bool saw_touchdown = false;
  for (int i = 0; i < 100; ++i) {
    Stand(w, 1);
    for (const FootSensing& f : w.Feet()) {
      EXPECT_EQ(f.established, f.contact && f.contact_steps >= need);
      if (!f.established) {
        EXPECT_EQ(f.slip_speed_mps, 0.0);
      }
      if (f.contact && f.contact_steps == 1) saw_touchdown = true;
    }
  }
  EXPECT_TRUE(saw_touchdown);
}

TEST(WorldTest, FrictionForceOpposesSlidingAndIsBoundedByTheCone) {
  const double mu = 0.3;
  World w(Go2(), FlatContext(mu));
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  Stand(w, 250);
  w.SetBaseVelocity(Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d::Zero());
  Stand(w, 10);
  for (const FootSensing& f : w.Feet()) {
    ASSERT_TRUE(f.established);
    ASSERT_GT(f.slip_speed_mps, 0.05);
    const Eigen::Vector3d ft = f.f_W_N - f.f_W_N.dot(f.n_W) * f.n_W;
    EXPECT_LT(ft.dot(f.v_W_slip_mps), 0.0);                    // opposes the slip
    EXPECT_NEAR(ft.norm(), mu * f.normal_force_N, 0.1 * mu * f.normal_force_N);  // sliding: on the cone
  }
}

TEST(WorldTest, TorquesAreClippedToTheEffortLimitAndCounted) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d(0, 0, 0.5), 0.0, Go2().home_q_rad());
  JointTorques u{Eigen::VectorXd::Constant(12, 100.0)};
  u.tau_Nm[0] = -100.0;
  u.tau_Nm[4] = 5.0;
  w.Step(u);
  const StepMeter& m = w.LastStep();
  EXPECT_EQ(m.n_torque_clipped, 11);
  EXPECT_DOUBLE_EQ(m.tau_applied_Nm[0], -23.7);
  EXPECT_DOUBLE_EQ(m.tau_applied_Nm[2], 45.43);
  EXPECT_DOUBLE_EQ(m.tau_applied_Nm[4], 5.0);
  EXPECT_DOUBLE_EQ(m.tau_commanded_Nm[1], 100.0);
}

TEST(WorldTest, SpeedLimitRemovesDrivingTorqueOnly) {
  // In the air, full knee torque spins the light shank up to its 15.7 rad/s
  // limit within a few steps; from then on driving torque is cut.
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d(0, 0, 1.0), 0.0, Go2().home_q_rad());
  JointTorques u = Zero(w);
  const int knee = Go2().JointIndex(RobotModel::kFL, 2);
  u.tau_Nm[knee] = 45.0;  // towards the upper limit (-0.84 rad)
  int clipped = 0;
  for (int i = 0; i < 20; ++i) {
    const double qd_before = w.TrueState().qd_radps[knee];
    w.Step(u);
    const double applied = w.LastStep().tau_applied_Nm[knee];
    if (qd_before >= 15.7) {
      EXPECT_EQ(applied, 0.0);
    } else {
      EXPECT_EQ(applied, 45.0);
    }
    clipped += w.LastStep().n_speed_clipped;
  }
  EXPECT_GT(clipped, 0);
  // Braking (negative) torque is still applied above the limit.
  World b(Go2(), FlatContext());
  b.Reset(Eigen::Vector3d(0, 0, 1.0), 0.0, Go2().home_q_rad());
  for (int i = 0; i < 4; ++i) b.Step(u);
  ASSERT_GE(b.TrueState().qd_radps[knee], 15.7);
  JointTorques brake = Zero(b);
  brake.tau_Nm[knee] = -10.0;
  b.Step(brake);
  EXPECT_EQ(b.LastStep().tau_applied_Nm[knee], -10.0);
  EXPECT_EQ(b.LastStep().n_speed_clipped, 0);
}

TEST(WorldTest, JointLimitsAreEnforced) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d(0, 0, 1.0), 0.0, Go2().home_q_rad());
  JointTorques u = Zero(w);
  const int knee = Go2().JointIndex(RobotModel::kRR, 2);
  u.tau_Nm[knee] = -20.0;  // fold the knee against its lower limit
  double q_min = 0.0;
  for (int i = 0; i < 200; ++i) {
    w.Step(u);
    q_min = std::min(q_min, w.TrueState().q_rad[knee]);
  }
  const double lower = Go2().joint(knee).limits.lower_rad;
  EXPECT_GT(q_min, lower - 0.05);
  EXPECT_NEAR(w.TrueState().q_rad[knee], lower, 0.01);
}

TEST(WorldTest, MeterReportsAbsoluteMechanicalPower) {
  World w(Go2(), PerlinContext(4));
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  SplitMix64 rng(3);
  for (int i = 0; i < 50; ++i) {
    JointTorques u = StandTorques(w, w.TrueState(), Go2().home_q_rad());
    for (int j = 0; j < 12; ++j) u.tau_Nm[j] += 20.0 * (rng.Uniform01() - 0.5);
    w.Step(u);
    const RobotState x = w.TrueState();
    double p = 0.0;
    for (int j = 0; j < 12; ++j) p += std::abs(w.LastStep().tau_applied_Nm[j] * x.qd_radps[j]);
    EXPECT_DOUBLE_EQ(w.LastStep().mechanical_power_W, p);
    EXPECT_DOUBLE_EQ(w.LastStep().abs_work_J, p * w.dt_s());
  }
  EXPECT_GT(w.LastStep().mechanical_power_W, 0.0);
}

TEST(WorldTest, StateNoiseIsSeededAndLeavesTheTruthAlone) {
  WorldOptions noisy;
  noisy.state_noise.enabled = true;
  noisy.state_noise.seed = 5;
  noisy.state_noise.position_m = 0.01;
  noisy.state_noise.joint_velocity_radps = 0.1;
  World a(Go2(), FlatContext(), noisy), b(Go2(), FlatContext(), noisy), clean(Go2(), FlatContext());
  for (World* w : {&a, &b, &clean}) w->Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  double sum2 = 0.0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    // Control from the truth so all three see the same torques.
    for (World* w : {&a, &b, &clean}) w->Step(StandTorques(*w, w->TrueState(), Go2().home_q_rad()));
    EXPECT_EQ(a.State().p_W_base_m, b.State().p_W_base_m);
    EXPECT_EQ(a.State().qd_radps, b.State().qd_radps);
    EXPECT_EQ(a.TrueState().q_rad, clean.TrueState().q_rad);
    EXPECT_EQ(clean.State().p_W_base_m, clean.TrueState().p_W_base_m);
    sum2 += (a.State().p_W_base_m - a.TrueState().p_W_base_m).squaredNorm() / 3.0;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.002);
}

TEST(WorldTest, NonFiniteStateIsReportedOnceAndStopsStepping) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d(0, 0, 1.0), 0.0, Go2().home_q_rad());
  int calls = 0;
  std::string what;
  w.SetNonFiniteCallback([&](const NonFiniteEvent& e) {
    ++calls;
    what = e.what;
  });
  w.SetBaseVelocity(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e200, 1e200, 0));
  for (int i = 0; i < 5 && w.state_finite(); ++i) w.Step(Zero(w));
  EXPECT_FALSE(w.state_finite());
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(what.empty());
  EXPECT_NE(w.non_finite_reason().find("non-finite"), std::string::npos);
  EXPECT_THROW(w.Step(Zero(w)), InvariantError);
  // Reset recovers.
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  EXPECT_TRUE(w.state_finite());
  EXPECT_NO_THROW(w.Step(Zero(w)));
}

TEST(WorldTest, CollapsedRobotReportsBodyContacts) {
  World w(Go2(), FlatContext());
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  bool any = false;
  for (int i = 0; i < 1000 && !any; ++i) {
    w.Step(Zero(w));
    any = w.body_contacts().trunk || w.body_contacts().other_links > 0;
  }
  EXPECT_TRUE(any);
}

TEST(WorldTest, RejectsMisuse) {
  World w(Go2(), FlatContext());
  EXPECT_THROW(w.Step(Zero(w)), InvariantError);  // before Reset
  EXPECT_THROW(w.Reset(Eigen::Vector3d::Zero(), 0.0, Eigen::VectorXd::Zero(3)), InvariantError);
  w.Reset(Eigen::Vector3d::Zero(), 0.0, Go2().home_q_rad());
  EXPECT_THROW(w.Step(JointTorques{Eigen::VectorXd::Zero(11)}), InvariantError);
  JointTorques nan = Zero(w);
  nan.tau_Nm[3] = NAN;
  EXPECT_THROW(w.Step(nan), InvariantError);
  WorldOptions bad;
  bad.dt_s = 0.0;
  EXPECT_THROW(World(Go2(), FlatContext(), bad), InputError);
}

}  // namespace
}  // namespace tracer

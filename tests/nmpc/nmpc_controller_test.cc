#include "plugins/execution/nmpc/nmpc_controller.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"

namespace tracer::nmpc {
namespace {

const RobotModel& Go2() {
  static const RobotModel model = RobotModel::FromUrdfFile(TRACER_SOURCE_DIR "/experiments/robots/go2.urdf");
  return model;
}

const RobotModel& Aliengo() {
  static const RobotModel model = RobotModel::FromUrdfFile(TRACER_SOURCE_DIR "/experiments/robots/aliengo.urdf");
  return model;
}

// The robot standing in its home pose on flat ground, as the controller sees it.
RobotState StandingState(const RobotModel& model) {
  RobotState x;
  x.p_W_base_m = Eigen::Vector3d(0.0, 0.0, model.nominal_standing_height_m());
  x.q_rad = model.home_q_rad();
  x.qd_radps = Eigen::VectorXd::Zero(model.num_joints());
  x.foot_contact = {true, true, true, true};
  return x;
}

struct Configured {
  NmpcController controller;
  TerrainMap flat = TerrainMap::Flat();
  explicit Configured(const RobotModel& model, const std::function<void(NmpcParams&)>& tweak = nullptr) {
    if (tweak) tweak(controller.params());
    LayerConfig config;
    config.robot = &model;
    controller.Configure(config);
    EpisodeSetup setup;
    setup.terrain = &flat;
    controller.Reset(setup);
  }
};

TEST(NmpcControllerTest, EveryParameterHasAUnitDescriptionAndARangeHoldingItsDefault) {
  NmpcController c;
  ParamLister lister;
  c.VisitParams(lister);
  ASSERT_GE(lister.entries().size(), 35u);
  for (const ParamEntry& e : lister.entries()) {
    EXPECT_FALSE(e.description.empty()) << e.path;
    if (e.type == "real" || e.type == "integer") {
      EXPECT_FALSE(e.unit.empty()) << e.path << " has no unit";
      ASSERT_TRUE(e.has_range) << e.path;
      const double v = std::stod(e.value);
      EXPECT_LE(e.min, v) << e.path;
      EXPECT_GE(e.max, v) << e.path;
    }
  }
}

TEST(NmpcControllerTest, ConfigureRejectsAnUnknownGait) {
  NmpcController c;
  c.params().gait = "gallop";
  LayerConfig config;
  config.robot = &Go2();
  EXPECT_THROW(c.Configure(config), InputError);
}

TEST(NmpcControllerTest, ControlBeforeResetIsAnInvariantViolation) {
  NmpcController c;
  EXPECT_THROW(c.Control(StandingState(Go2()), StrategyAction{}), InvariantError);
}

TEST(NmpcControllerTest, ResolvesAtTheConfiguredRateAndRecordsEverySolve) {
  for (const double rate : {50.0, 100.0}) {
    Configured c(Go2(), [&](NmpcParams& p) { p.mpc_rate_hz = rate; });
    const RobotState x = StandingState(Go2());
    for (int i = 0; i < 100; ++i) c.controller.Control(x, StrategyAction{});  // 0.2 s at 2 ms
    const std::vector<SolveRecord> records = c.controller.TakeSolveRecords();
    EXPECT_EQ(records.size(), static_cast<std::size_t>(std::lround(0.2 * rate))) << rate << " Hz";
    for (const SolveRecord& r : records) {
      EXPECT_TRUE(r.converged);
      EXPECT_FALSE(r.used_fallback);
      EXPECT_GT(r.solve_time_ms, 0.0);
    }
    EXPECT_GT(records.front().iterations, 0) << "the cold start iterates";
    EXPECT_TRUE(c.controller.TakeSolveRecords().empty()) << "records are moved out";
  }
}

TEST(NmpcControllerTest, StandingStillCommandsTheWeightThroughTheStanceLegs) {
  Configured c(Go2());
  const RobotState x = StandingState(Go2());
  StrategyAction stand;
  stand.body_height_m = Go2().nominal_standing_height_m();  // already there: no vertical correction
  const JointTorques u = c.controller.Control(x, stand);
  ASSERT_EQ(u.tau_Nm.size(), Go2().num_joints());
  double fz = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_TRUE(c.controller.snapshot().stance[leg]);  // a trot starts with all four down
    fz += c.controller.snapshot().force_W[leg].z();
  }
  EXPECT_NEAR(fz, Go2().total_mass_kg() * 9.81, 0.1 * Go2().total_mass_kg() * 9.81);
  EXPECT_TRUE((u.tau_Nm.array().abs() <= Go2().effort_limits_Nm().array()).all());
}

TEST(NmpcControllerTest, OptionalThetaFieldsOverrideTheNominalGait) {
  // Count stance ticks of one leg over a cycle with and without Θ's duty factor.
  const auto stance_fraction = [](const std::optional<double>& duty) {
    Configured c(Go2());
    RobotState x = StandingState(Go2());
    StrategyAction theta;
    theta.duty_factor = duty;
    theta.gait_period_s = 0.4;
    int stance = 0;
    for (int i = 0; i < 200; ++i) {  // one 0.4 s cycle
      c.controller.Control(x, theta);
      stance += c.controller.snapshot().stance[0] ? 1 : 0;
    }
    return stance / 200.0;
  };
  EXPECT_NEAR(stance_fraction(std::nullopt), NominalTiming(GaitKind::kTrot).duty_factor, 0.011);
  EXPECT_NEAR(stance_fraction(0.8), 0.8, 0.011);
}

TEST(NmpcControllerTest, OnlyModelDerivedQuantitiesDifferBetweenRobots) {
  const SrbParams go2 = SrbParamsFor(Go2(), 0.0);
  const SrbParams aliengo = SrbParamsFor(Aliengo(), 0.0);
  EXPECT_NEAR(go2.mass_kg, Go2().total_mass_kg(), 1e-9);
  EXPECT_NEAR(aliengo.mass_kg, Aliengo().total_mass_kg(), 1e-9);
  EXPECT_GT(aliengo.inertia_B_kgm2(0, 0), go2.inertia_B_kgm2(0, 0));
  // Same parameters drive both.
  Configured a(Go2()), b(Aliengo());
  ParamLister la, lb;
  a.controller.VisitParams(la);
  b.controller.VisitParams(lb);
  ASSERT_EQ(la.entries().size(), lb.entries().size());
  for (std::size_t i = 0; i < la.entries().size(); ++i) EXPECT_EQ(la.entries()[i].value, lb.entries()[i].value);
  EXPECT_EQ(b.controller.Control(StandingState(Aliengo()), StrategyAction{}).tau_Nm.size(), Aliengo().num_joints());
}

TEST(NmpcControllerTest, PayloadAddsToTheModelMassLikeTheSimulator) {
  const SrbParams plain = SrbParamsFor(Go2(), 0.0);
  const SrbParams loaded = SrbParamsFor(Go2(), 3.0);
  EXPECT_NEAR(loaded.mass_kg - plain.mass_kg, 3.0, 1e-9);
  EXPECT_GT(loaded.inertia_B_kgm2.trace(), plain.inertia_B_kgm2.trace());
}

TEST(NmpcControllerTest, LumpedInertiaIsTheTrunkPlusLegMassesAtTheHips) {
  const RigidBodyInertia lumped = SrbInertiaLumpedAtHips(Go2());
  EXPECT_NEAR(lumped.mass_kg, Go2().total_mass_kg(), 1e-9);
  // Legs at the hips sit much closer to the CoM than the home-pose legs:
  // far less roll inertia than the composite, more than the trunk alone.
  const double trunk_xx = Go2().bodies()[0].inertial.I_com_L_kgm2(0, 0);
  EXPECT_GT(lumped.I_com_B_kgm2(0, 0), trunk_xx);
  EXPECT_LT(lumped.I_com_B_kgm2(0, 0), 0.5 * Go2().HomeCompositeInertia_B().I_com_B_kgm2(0, 0));
  // Symmetric and positive definite.
  EXPECT_LT((lumped.I_com_B_kgm2 - lumped.I_com_B_kgm2.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(lumped.I_com_B_kgm2).eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace tracer::nmpc

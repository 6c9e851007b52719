#include "core/model/robot_model.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/model/model_test_util.h"
#include "core/model/portable_random.h"

namespace tracer {
namespace {

using testing::InputErrorOf;
using testing::kAliengo;
using testing::kGo2;
using testing::ReadText;
using testing::Replace;

const RobotModel& Go2() {
  static const RobotModel m = RobotModel::FromUrdfFile(kGo2);
  return m;
}

Eigen::Vector3d RandomLegQ(const RobotModel& m, int leg, SplitMix64& rng) {
  Eigen::Vector3d q;
  for (int k = 0; k < 3; ++k) {
    const JointLimits& l = m.joint(m.JointIndex(leg, k)).limits;
    q[k] = l.lower_rad + (0.05 + 0.9 * rng.Uniform01()) * (l.upper_rad - l.lower_rad);
  }
  return q;
}

TEST(RobotModelTest, Go2HasTwelveJointsInLegOrder) {
  const RobotModel& m = Go2();
  ASSERT_EQ(m.num_joints(), 12);
  const char* legs[4] = {"FL", "FR", "RL", "RR"};
  const char* parts[3] = {"hip", "thigh", "calf"};
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(m.leg(leg).name, legs[leg]);
    EXPECT_EQ(m.leg(leg).foot_link, std::string(legs[leg]) + "_foot");
    EXPECT_DOUBLE_EQ(m.foot_radius_m(leg), 0.022);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.JointIndex(leg, k), 3 * leg + k);
      EXPECT_EQ(m.joint(3 * leg + k).name, std::string(legs[leg]) + "_" + parts[k] + "_joint");
    }
  }
}

TEST(RobotModelTest, Go2LimitsMatchTheModelFile) {
  const RobotModel& m = Go2();
  const Eigen::VectorXd tau = m.effort_limits_Nm(), vel = m.velocity_limits_radps();
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_DOUBLE_EQ(tau[3 * leg + 0], 23.7);
    EXPECT_DOUBLE_EQ(tau[3 * leg + 1], 23.7);
    EXPECT_DOUBLE_EQ(tau[3 * leg + 2], 45.43);
    EXPECT_DOUBLE_EQ(vel[3 * leg + 2], 15.7);
    EXPECT_DOUBLE_EQ(m.joint(3 * leg + 2).limits.lower_rad, -2.7227);
  }
  EXPECT_DOUBLE_EQ(m.joint(1).limits.upper_rad, 3.4907);  // front thigh
  EXPECT_DOUBLE_EQ(m.joint(7).limits.upper_rad, 4.5379);  // rear thigh
}

TEST(RobotModelTest, Go2MassIsTheSumOfTheFigures) {
  EXPECT_NEAR(Go2().total_mass_kg(), 6.921 + 4 * (0.678 + 1.152 + 0.241), 1e-12);
}

TEST(RobotModelTest, FixedFootLinkIsMergedIntoTheCalfBody) {
  const RobotModel& m = Go2();
  EXPECT_EQ(m.num_bodies(), 13);
  const BodyData& calf = m.bodies()[m.leg(0).foot_body];
  EXPECT_EQ(calf.name, "FL_calf");
  ASSERT_EQ(calf.shapes.size(), 2u);  // shin capsule + foot sphere
  EXPECT_EQ(calf.shapes[0].type, CollisionShape::Type::kCapsule);
  EXPECT_EQ(calf.shapes[1].type, CollisionShape::Type::kSphere);
  EXPECT_TRUE(m.leg(0).p_L_foot_m.isApprox(Eigen::Vector3d(0, 0, -0.213)));
}

TEST(RobotModelTest, PrincipalAxesReproduceEachInertiaTensor) {
  for (const BodyData& b : Go2().bodies()) {
    const InertialData& in = b.inertial;
    EXPECT_NEAR(in.R_L_P.determinant(), 1.0, 1e-12) << b.name;
    const Eigen::Matrix3d I = in.R_L_P * in.principal_moments_kgm2.asDiagonal() * in.R_L_P.transpose();
    EXPECT_LT((I - in.I_com_L_kgm2).norm(), 1e-12 * in.I_com_L_kgm2.norm()) << b.name;
    // Matched to the nearest body axes, so R is close to the identity.
    EXPECT_GT(in.R_L_P.diagonal().minCoeff(), 0.9) << b.name;
  }
  // The trunk tensor is not diagonal in the file: the rotation is not trivial.
  EXPECT_GT((Go2().bodies()[0].inertial.R_L_P - Eigen::Matrix3d::Identity()).norm(), 1e-3);
}

TEST(RobotModelTest, ZeroPoseFootHangsStraightBelowTheThighJoint) {
  const RobotModel& m = Go2();
  for (int leg = 0; leg < 4; ++leg) {
    const double sy = (leg == 0 || leg == 2) ? 1.0 : -1.0;
    const Eigen::Vector3d expect = m.HipPosition_B(leg) + Eigen::Vector3d(0, sy * 0.0955, -0.426);
    EXPECT_LT((m.FootPosition_B(leg, Eigen::Vector3d::Zero()) - expect).norm(), 1e-12) << leg;
  }
  EXPECT_TRUE(m.HipPosition_B(RobotModel::kRR).isApprox(Eigen::Vector3d(-0.1934, -0.0465, 0)));
}

TEST(RobotModelTest, NominalStandingHeightFollowsFromTheKinematics) {
  // Thigh and calf 0.213 m at 0.9 / -0.9 rad from vertical, plus the foot radius.
  EXPECT_NEAR(Go2().nominal_standing_height_m(), 2 * 0.213 * std::cos(0.9) + 0.022, 1e-12);
  for (int leg = 0; leg < 4; ++leg) {
    // Home pose puts each foot directly under its thigh joint.
    const Eigen::Vector3d p = Go2().NominalFootPosition_B(leg);
    EXPECT_NEAR(p.x(), Go2().HipPosition_B(leg).x(), 1e-12);
  }
}

TEST(RobotModelTest, FootJacobianMatchesCentralDifferences) {
  const RobotModel& m = Go2();
  SplitMix64 rng(42);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const int leg = trial % 4;
    const Eigen::Vector3d q = RandomLegQ(m, leg, rng);
    const Eigen::Matrix3d J = m.FootJacobian_B(leg, q);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const Eigen::Vector3d fd = (m.FootPosition_B(leg, qp) - m.FootPosition_B(leg, qm)) / (2 * h);
      EXPECT_LT((J.col(k) - fd).norm(), 1e-8) << "leg " << leg << " joint " << k;
    }
  }
}

TEST(RobotModelTest, LegIkReachesRandomReachableTargets) {
  const RobotModel& m = Go2();
  SplitMix64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int leg = trial % 4;
    Eigen::Vector3d q = m.home_q_leg_rad(leg);
    // Targets within the working range of a walking controller.
    q += Eigen::Vector3d(0.4 * (rng.Uniform01() - 0.5), 0.8 * (rng.Uniform01() - 0.5),
                         0.8 * (rng.Uniform01() - 0.5));
    const Eigen::Vector3d target = m.FootPosition_B(leg, q);
    const LegIkResult r = m.LegInverseKinematics(leg, target);
    EXPECT_TRUE(r.converged) << "trial " << trial << " residual " << r.residual_m;
    EXPECT_LT((m.FootPosition_B(leg, r.q_leg_rad) - target).norm(), 1e-6);
  }
}

TEST(RobotModelTest, LegIkReportsUnreachableTargets) {
  const LegIkResult r = Go2().LegInverseKinematics(0, Eigen::Vector3d(0.2, 0.14, -1.0));
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.residual_m, 0.5);
}

TEST(RobotModelTest, CompositeCoMMovesWithTheLegMasses) {
  const RobotModel& m = Go2();
  Eigen::VectorXd q = m.home_q_rad();
  const RigidBodyInertia a = m.CompositeInertia_B(q);
  EXPECT_NEAR(a.mass_kg, m.total_mass_kg(), 1e-12);
  // Swing the FL thigh: the CoM shift is the mass-weighted shift of the
  // thigh and calf bodies.
  const std::vector<Eigen::Isometry3d> T0 = m.BodyPoses_B(q);
  q[1] += 0.5;
  const std::vector<Eigen::Isometry3d> T1 = m.BodyPoses_B(q);
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  for (int b : {2, 3}) {
    const InertialData& in = m.bodies()[b].inertial;
    shift += in.mass_kg * (T1[b] * in.p_L_com_m - T0[b] * in.p_L_com_m);
  }
  const RigidBodyInertia c = m.CompositeInertia_B(q);
  EXPECT_LT((c.p_B_com_m - a.p_B_com_m - shift / a.mass_kg).norm(), 1e-12);
}

TEST(RobotModelTest, HomeCompositeInertiaIsSymmetricPositiveDefinite) {
  const RigidBodyInertia& I = Go2().HomeCompositeInertia_B();
  EXPECT_LT((I.I_com_B_kgm2 - I.I_com_B_kgm2.transpose()).norm(), 1e-15);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I.I_com_B_kgm2);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.01);  // legs add well above the trunk's 0.024
  EXPECT_LT(std::abs(I.p_B_com_m.y()), 1e-3);     // near-symmetric robot
}

TEST(RobotModelTest, PayloadAddsTrunkMassAndScalesItsInertia) {
  const RobotModel p = Go2().WithTrunkPayload(3.0);
  EXPECT_NEAR(p.total_mass_kg(), Go2().total_mass_kg() + 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.payload_kg(), 3.0);
  const double ratio = (6.921 + 3.0) / 6.921;
  EXPECT_LT((p.bodies()[0].inertial.I_com_L_kgm2 - ratio * Go2().bodies()[0].inertial.I_com_L_kgm2).norm(),
            1e-12);
  EXPECT_GT(p.HomeCompositeInertia_B().mass_kg, Go2().HomeCompositeInertia_B().mass_kg);
  EXPECT_FALSE(InputErrorOf([] { (void)Go2().WithTrunkPayload(-1.0); }).empty());
}

TEST(RobotModelTest, AliengoLoadsThroughTheSameReader) {
  const RobotModel m = RobotModel::FromUrdfFile(kAliengo);
  EXPECT_EQ(m.num_joints(), 12);
  EXPECT_NEAR(m.total_mass_kg(), 11.644 + 4 * (1.993 + 0.639 + 0.207 + 0.06), 1e-12);
  EXPECT_TRUE(m.HipPosition_B(RobotModel::kFR).isApprox(Eigen::Vector3d(0.2407, -0.051, 0)));
  // Home pose comes from the model's <tracer> element.
  EXPECT_DOUBLE_EQ(m.home_q_rad()[1], 0.8);
  EXPECT_DOUBLE_EQ(m.home_q_rad()[2], -1.6);
  EXPECT_NEAR(m.nominal_standing_height_m(), 0.5 * std::cos(0.8) + 0.0265, 1e-12);
}

TEST(RobotModelTest, TracerExtensionSetsPerLegHomePoseAndDamping) {
  const std::string text = Replace(ReadText(kGo2), "<home_pose q_leg_rad=\"0 0.9 -1.8\"/>",
                                   "<home_pose q_leg_rad=\"0 0.9 -1.8\"/>\n"
                                   "    <home_pose leg=\"RR\" q_leg_rad=\"0.1 1.0 -2.0\"/>\n"
                                   "    <body_damping linear=\"0.01\" angular=\"0.02\"/>");
  const RobotModel m = RobotModel::FromUrdfString(text, "ext.urdf");
  EXPECT_TRUE(m.home_q_leg_rad(RobotModel::kRR).isApprox(Eigen::Vector3d(0.1, 1.0, -2.0)));
  EXPECT_TRUE(m.home_q_leg_rad(RobotModel::kFL).isApprox(Eigen::Vector3d(0.0, 0.9, -1.8)));
  EXPECT_DOUBLE_EQ(m.body_linear_damping(), 0.01);
  EXPECT_DOUBLE_EQ(m.body_angular_damping(), 0.02);
  EXPECT_DOUBLE_EQ(Go2().body_linear_damping(), 0.0);
}

// ---- Errors -----------------------------------------------------------------

TEST(RobotModelErrorTest, MissingFileNamesThePath) {
  const std::string msg = InputErrorOf([] { (void)RobotModel::FromUrdfFile("/nonexistent/robot.urdf"); });
  EXPECT_NE(msg.find("/nonexistent/robot.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, MalformedXmlReportsTheLine) {
  const std::string bad = Replace(ReadText(kGo2), "</robot>", "<link name=\"oops\">\n</robot>");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "bad.urdf"); });
  EXPECT_NE(msg.find("bad.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed XML at line"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, UrdfdomErrorsAreCapturedInTheMessage) {
  const std::string bad = Replace(ReadText(kGo2), "<parent link=\"FL_hip\"/>", "<parent link=\"nope\"/>");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_NE(msg.find("invalid URDF"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nope"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, BodyWithoutMassIsRejected) {
  std::string text = ReadText(kGo2);
  const auto a = text.find("<link name=\"FR_thigh\">");
  const auto b = text.find("<inertial>", a);
  const auto c = text.find("</inertial>", b);
  text.erase(b, c + std::string("</inertial>").size() - b);
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(text, "x.urdf"); });
  EXPECT_NE(msg.find("FR_thigh"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no mass"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, NonPhysicalInertiaIsRejected) {
  const std::string bad = Replace(ReadText(kGo2), "ixx=\"0.02448\"", "ixx=\"0.5\"");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_NE(msg.find("triangle inequality"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, PrismaticJointIsRejected) {
  const std::string bad = Replace(ReadText(kGo2), "name=\"RL_calf_joint\" type=\"revolute\"",
                                  "name=\"RL_calf_joint\" type=\"prismatic\"");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_NE(msg.find("RL_calf_joint"), std::string::npos) << msg;
  EXPECT_NE(msg.find("only revolute"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, MissingFootSphereIsRejected) {
  std::string text = ReadText(kGo2);
  const auto a = text.find("<link name=\"RR_foot\">");
  text = text.substr(0, a) + Replace(text.substr(a), "<sphere radius=\"0.022\"/>", "<box size=\"0.04 0.04 0.04\"/>");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(text, "x.urdf"); });
  EXPECT_NE(msg.find("leg RR"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no sphere"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, HomePoseOutsideLimitsIsRejected) {
  const std::string bad = Replace(ReadText(kGo2), "q_leg_rad=\"0 0.9 -1.8\"", "q_leg_rad=\"0 0.9 -0.1\"");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_NE(msg.find("FL_calf_joint"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside its limits"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, UnknownLegInTheExtensionIsRejected) {
  const std::string bad = Replace(ReadText(kGo2), "<home_pose q_leg_rad=\"0 0.9 -1.8\"/>",
                                  "<home_pose leg=\"XX\" q_leg_rad=\"0 0.9 -1.8\"/>");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_NE(msg.find("unknown leg"), std::string::npos) << msg;
}

TEST(RobotModelErrorTest, CapsuleWithoutLengthIsRejected) {
  const std::string bad = Replace(ReadText(kGo2), "<capsule radius=\"0.02\" length=\"0.11\"/>",
                                  "<capsule radius=\"0.02\"/>");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_NE(msg.find("<capsule> needs numeric radius and length"), std::string::npos) << msg;
}

}  // namespace
}  // namespace tracer

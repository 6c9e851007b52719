// The URDF reader accepts robot files as vendors export them (massless sensor
// frames, links without <inertial>, mesh visuals, simulator tags) and still
// refuses what the physics cannot run, naming the file and the element.
// Fixtures: tests/fixtures/robots/go2_*.urdf, each experiments/robots/go2.urdf
// with one feature added, so every accepted file must give the same robot.

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/model/model_test_util.h"
#include "core/model/robot_model.h"

namespace tracer {
namespace {

using testing::InputErrorOf;
using testing::kAliengo;
using testing::kGo2;
using testing::ReadText;
using testing::Replace;
const std::string kFixtures = std::string(TRACER_SOURCE_DIR) + "/tests/fixtures/robots/";

std::string LoadError(const std::string& fixture) {
  return InputErrorOf([&] { (void)RobotModel::FromUrdfFile(kFixtures + fixture); });
}

const RobotModel& Go2() {
  static const RobotModel m = RobotModel::FromUrdfFile(kGo2);
  return m;
}

// Every number the physics and the controllers read. The fixtures only add
// massless or non-physical content, so the figures agree to round-off (in
// practice bit for bit: the same pieces are combined in the same order).
constexpr double kTol = 1e-12;

void ExpectSameIsometry(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const std::string& what) {
  EXPECT_LT((a.matrix() - b.matrix()).norm(), kTol) << what;
}

void ExpectSamePhysics(const RobotModel& m, const RobotModel& ref) {
  ASSERT_EQ(m.num_bodies(), ref.num_bodies());
  ASSERT_EQ(m.num_joints(), ref.num_joints());
  // Joint order, names and limits.
  for (int j = 0; j < ref.num_joints(); ++j) {
    const JointData& a = m.joint(j);
    const JointData& b = ref.joint(j);
    EXPECT_EQ(a.name, b.name) << j;
    EXPECT_EQ(a.body, b.body) << b.name;
    EXPECT_EQ(a.leg, b.leg) << b.name;
    EXPECT_EQ(a.index_in_leg, b.index_in_leg) << b.name;
    EXPECT_EQ(a.limits.has_position_limits, b.limits.has_position_limits) << b.name;
    EXPECT_EQ(a.limits.lower_rad, b.limits.lower_rad) << b.name;
    EXPECT_EQ(a.limits.upper_rad, b.limits.upper_rad) << b.name;
    EXPECT_EQ(a.limits.effort_Nm, b.limits.effort_Nm) << b.name;
    EXPECT_EQ(a.limits.velocity_radps, b.limits.velocity_radps) << b.name;
    EXPECT_EQ(a.limits.damping_Nmsprad, b.limits.damping_Nmsprad) << b.name;
  }
  // Bodies: tree, joint frames, mass properties, collision shapes. The trunk
  // may be named after a dummy root link; every moving body keeps its name.
  for (int i = 0; i < ref.num_bodies(); ++i) {
    const BodyData& a = m.bodies()[i];
    const BodyData& b = ref.bodies()[i];
    if (i > 0) {
      EXPECT_EQ(a.name, b.name);
    }
    EXPECT_EQ(a.parent, b.parent) << b.name;
    EXPECT_EQ(a.joint, b.joint) << b.name;
    ExpectSameIsometry(a.T_P_J, b.T_P_J, b.name + " T_P_J");
    EXPECT_LT((a.axis_L - b.axis_L).norm(), kTol) << b.name;
    EXPECT_NEAR(a.inertial.mass_kg, b.inertial.mass_kg, kTol) << b.name;
    EXPECT_LT((a.inertial.p_L_com_m - b.inertial.p_L_com_m).norm(), kTol) << b.name;
    EXPECT_LT((a.inertial.I_com_L_kgm2 - b.inertial.I_com_L_kgm2).norm(), kTol) << b.name;
    EXPECT_LT((a.inertial.R_L_P - b.inertial.R_L_P).norm(), 1e-9) << b.name;
    EXPECT_LT((a.inertial.principal_moments_kgm2 - b.inertial.principal_moments_kgm2).norm(), kTol)
        << b.name;
    ASSERT_EQ(a.shapes.size(), b.shapes.size()) << b.name;
    for (std::size_t s = 0; s < b.shapes.size(); ++s) {
      EXPECT_EQ(a.shapes[s].type, b.shapes[s].type) << b.name << " shape " << s;
      ExpectSameIsometry(a.shapes[s].T_L_S, b.shapes[s].T_L_S, b.name + " shape pose");
      EXPECT_EQ(a.shapes[s].box_size_m, b.shapes[s].box_size_m) << b.name;
      EXPECT_EQ(a.shapes[s].radius_m, b.shapes[s].radius_m) << b.name;
      EXPECT_EQ(a.shapes[s].length_m, b.shapes[s].length_m) << b.name;
    }
  }
  // Legs and feet.
  for (int leg = 0; leg < RobotModel::kNumLegs; ++leg) {
    const LegData& a = m.leg(leg);
    const LegData& b = ref.leg(leg);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.joints, b.joints) << b.name;
    EXPECT_EQ(a.foot_body, b.foot_body) << b.name;
    EXPECT_EQ(a.foot_link, b.foot_link) << b.name;
    EXPECT_LT((a.p_L_foot_m - b.p_L_foot_m).norm(), kTol) << b.name;
    EXPECT_EQ(a.foot_radius_m, b.foot_radius_m) << b.name;
    // Forward kinematics: feet at the home pose and at a bent pose, Jacobian.
    EXPECT_LT((m.NominalFootPosition_B(leg) - ref.NominalFootPosition_B(leg)).norm(), kTol) << b.name;
    const Eigen::Vector3d q(0.2, 0.5, -1.2);
    EXPECT_LT((m.FootPosition_B(leg, q) - ref.FootPosition_B(leg, q)).norm(), kTol) << b.name;
    EXPECT_LT((m.FootJacobian_B(leg, q) - ref.FootJacobian_B(leg, q)).norm(), kTol) << b.name;
    EXPECT_LT((m.HipPosition_B(leg) - ref.HipPosition_B(leg)).norm(), kTol) << b.name;
  }
  EXPECT_EQ(m.home_q_rad(), ref.home_q_rad());
  EXPECT_NEAR(m.total_mass_kg(), ref.total_mass_kg(), kTol);
  const RigidBodyInertia& a = m.HomeCompositeInertia_B();
  const RigidBodyInertia& b = ref.HomeCompositeInertia_B();
  EXPECT_NEAR(a.mass_kg, b.mass_kg, kTol);
  EXPECT_LT((a.p_B_com_m - b.p_B_com_m).norm(), kTol);
  EXPECT_LT((a.I_com_B_kgm2 - b.I_com_B_kgm2).norm(), kTol);
  EXPECT_NEAR(m.nominal_standing_height_m(), ref.nominal_standing_height_m(), kTol);
  EXPECT_EQ(m.body_linear_damping(), ref.body_linear_damping());
  EXPECT_EQ(m.body_angular_damping(), ref.body_angular_damping());
}

const LinkFrame* FindFrame(const RobotModel& m, const std::string& link) {
  const int b = m.BodyOfLink(link);
  if (b < 0) return nullptr;
  for (const LinkFrame& f : m.bodies()[b].links) {
    if (f.name == link) return &f;
  }
  return nullptr;
}

const VisualGeometry* FindVisual(const BodyData& body, const std::string& link, int nth = 0) {
  for (const VisualGeometry& v : body.visuals) {
    if (v.source_link == link && nth-- == 0) return &v;
  }
  return nullptr;
}

// ---- Accepted as exported -----------------------------------------------------

TEST(UrdfReaderTest, ProjectModelsLoadWithoutWarnings) {
  EXPECT_TRUE(Go2().warnings().empty()) << Go2().warnings().front();
  EXPECT_TRUE(RobotModel::FromUrdfFile(kAliengo).warnings().empty());
  // The massless foot link is a frame of the calf body.
  const BodyData& calf = Go2().bodies()[Go2().leg(RobotModel::kFL).foot_body];
  ASSERT_EQ(calf.links.size(), 2u);
  EXPECT_EQ(calf.links[0].name, "FL_calf");
  EXPECT_TRUE(calf.links[0].T_L_F.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_DOUBLE_EQ(calf.links[0].mass_kg, 0.241);
  EXPECT_EQ(calf.links[1].name, "FL_foot");
  EXPECT_FALSE(calf.links[1].has_inertial);
  EXPECT_TRUE(calf.links[1].T_L_F.translation().isApprox(Eigen::Vector3d(0, 0, -0.213)));
  EXPECT_TRUE(calf.visuals.empty());  // go2.urdf has no <visual>
}

TEST(UrdfReaderTest, AcceptsZeroMassSensorLinksOnFixedJoints) {
  const RobotModel m = RobotModel::FromUrdfFile(kFixtures + "go2_zero_mass_sensors.urdf");
  ExpectSamePhysics(m, Go2());
  EXPECT_TRUE(m.warnings().empty());
  // Merged into the trunk as massless frames at their joint origins.
  EXPECT_EQ(m.BodyOfLink("imu"), 0);
  EXPECT_EQ(m.BodyOfLink("radar"), 0);
  const LinkFrame* imu = FindFrame(m, "imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_TRUE(imu->has_inertial);
  EXPECT_EQ(imu->mass_kg, 0.0);
  EXPECT_TRUE(imu->T_L_F.translation().isApprox(Eigen::Vector3d(-0.02557, 0, 0.04232)));
  const LinkFrame* radar = FindFrame(m, "radar");
  ASSERT_NE(radar, nullptr);
  EXPECT_TRUE(radar->T_L_F.translation().isApprox(Eigen::Vector3d(0.28945, 0, -0.046825)));
  EXPECT_TRUE(radar->T_L_F.linear().isApprox(
      Eigen::AngleAxisd(2.8782, Eigen::Vector3d::UnitY()).toRotationMatrix()));
  EXPECT_EQ(m.BodyOfLink("no_such_link"), -1);
}

TEST(UrdfReaderTest, ZeroMassLinkWithInertiaIsAMasslessFrameWithAWarning) {
  const std::string path = kFixtures + "go2_zero_mass_sensors.urdf";
  std::string text = ReadText(path);
  const auto radar = text.find("<link name=\"radar\">");
  ASSERT_NE(radar, std::string::npos);
  text = text.substr(0, radar) +
         Replace(text.substr(radar), "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"",
                 "ixx=\"1e-05\" ixy=\"0\" ixz=\"0\" iyy=\"1e-05\" iyz=\"0\" izz=\"1e-05\"");
  const RobotModel m = RobotModel::FromUrdfString(text, "radar.urdf");
  ExpectSamePhysics(m, Go2());
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_EQ(m.warnings()[0],
            "radar.urdf: link 'radar' <inertial>: mass 0 with a non-zero <inertia>; the link is a "
            "massless frame and its inertia is ignored");
}

TEST(UrdfReaderTest, AcceptsLinksWithoutInertialOnFixedJoints) {
  const RobotModel m = RobotModel::FromUrdfFile(kFixtures + "go2_links_without_inertial.urdf");
  ExpectSamePhysics(m, Go2());
  EXPECT_TRUE(m.warnings().empty());
  // The dummy root names the trunk body; the Go2 trunk link is merged into it.
  EXPECT_EQ(m.bodies()[0].name, "base");
  ASSERT_GE(m.bodies()[0].links.size(), 2u);
  EXPECT_EQ(m.bodies()[0].links[0].name, "base");
  EXPECT_FALSE(m.bodies()[0].links[0].has_inertial);
  EXPECT_EQ(m.bodies()[0].links[1].name, "trunk");
  EXPECT_DOUBLE_EQ(m.bodies()[0].links[1].mass_kg, 6.921);
  // Nested camera frames: poses compose through both fixed joints.
  const LinkFrame* optical = FindFrame(m, "camera_optical");
  ASSERT_NE(optical, nullptr);
  EXPECT_FALSE(optical->has_inertial);
  EXPECT_TRUE(optical->T_L_F.translation().isApprox(Eigen::Vector3d(0.2849, 0, 0.0097)));
  // rpy (-pi/2, 0, -pi/2): the optical z axis looks along the trunk's x axis.
  EXPECT_TRUE((optical->T_L_F.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  // Its visual box is kept, posed in the trunk frame.
  const VisualGeometry* box = FindVisual(m.bodies()[0], "camera_optical");
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->type, VisualGeometry::Type::kBox);
  EXPECT_TRUE(box->box_size_m.isApprox(Eigen::Vector3d(0.01, 0.03, 0.01)));
  ExpectSameIsometry(box->T_L_V, optical->T_L_F, "camera visual");
  EXPECT_FALSE(box->has_rgba);
}

TEST(UrdfReaderTest, KeepsMeshVisualsForViewersAndUsesPrimitiveCollisions) {
  const RobotModel m = RobotModel::FromUrdfFile(kFixtures + "go2_mesh_visuals.urdf");
  // Same collision shapes as go2.urdf: the two mesh collisions add nothing.
  ExpectSamePhysics(m, Go2());
  const std::string pkg = "package://go2_description/meshes/";

  const BodyData& trunk = m.bodies()[0];
  const VisualGeometry* shell = FindVisual(trunk, "base");
  ASSERT_NE(shell, nullptr);
  EXPECT_EQ(shell->type, VisualGeometry::Type::kMesh);
  EXPECT_EQ(shell->mesh_uri, pkg + "base.dae");
  EXPECT_EQ(shell->mesh_scale, Eigen::Vector3d::Ones());
  EXPECT_EQ(shell->name, "trunk_shell");
  EXPECT_EQ(shell->material_name, "black");  // robot-level <material>
  EXPECT_TRUE(shell->has_rgba);
  EXPECT_EQ(shell->rgba, Eigen::Vector4d(0, 0, 0, 1));
  // The head link (no <inertial>, fixed to the trunk) keeps its visual and texture.
  const VisualGeometry* head = FindVisual(trunk, "Head_upper");
  ASSERT_NE(head, nullptr);
  EXPECT_EQ(head->mesh_uri, pkg + "head.dae");
  EXPECT_EQ(head->texture_uri, "package://go2_description/textures/logo.png");
  EXPECT_FALSE(head->has_rgba);
  EXPECT_TRUE(head->T_L_V.translation().isApprox(Eigen::Vector3d(0.285, 0, 0.01)));

  for (int leg = 0; leg < RobotModel::kNumLegs; ++leg) {
    const std::string name = m.leg(leg).name;
    const BodyData& hip = m.bodies()[m.joint(m.JointIndex(leg, 0)).body];
    const BodyData& thigh = m.bodies()[m.joint(m.JointIndex(leg, 1)).body];
    const BodyData& calf = m.bodies()[m.leg(leg).foot_body];
    ASSERT_EQ(hip.visuals.size(), 1u) << name;
    EXPECT_EQ(hip.visuals[0].mesh_uri, pkg + "hip.dae");
    const bool right = name[1] == 'R';
    EXPECT_TRUE((hip.visuals[0].T_L_V.linear() * Eigen::Vector3d::UnitY())
                    .isApprox(Eigen::Vector3d(0, right ? -1 : 1, 0), 1e-12))
        << name;
    ASSERT_EQ(thigh.visuals.size(), 1u) << name;
    EXPECT_EQ(thigh.visuals[0].mesh_uri, pkg + (right ? "thigh_mirror.dae" : "thigh.dae"));
    EXPECT_EQ(thigh.visuals[0].material_name, "orange");  // inline colour, full precision
    EXPECT_TRUE(thigh.visuals[0].has_rgba);
    EXPECT_EQ(thigh.visuals[0].rgba, Eigen::Vector4d(0.91, 0.44, 0.15, 1.0));
    // The calf body holds the calf mesh and the merged foot's sphere visual.
    ASSERT_EQ(calf.visuals.size(), 2u) << name;
    const VisualGeometry& shin = calf.visuals[0];
    EXPECT_EQ(shin.type, VisualGeometry::Type::kMesh);
    EXPECT_EQ(shin.mesh_uri, pkg + "calf.stl");
    EXPECT_EQ(shin.mesh_scale, Eigen::Vector3d::Constant(0.001));
    // "orange" by name only: defined inline on an earlier link, as urdfdom resolves it.
    EXPECT_TRUE(shin.has_rgba);
    EXPECT_EQ(shin.rgba, Eigen::Vector4d(0.91, 0.44, 0.15, 1.0));
    const VisualGeometry& foot = calf.visuals[1];
    EXPECT_EQ(foot.type, VisualGeometry::Type::kSphere);
    EXPECT_EQ(foot.source_link, name + "_foot");
    EXPECT_DOUBLE_EQ(foot.radius_m, 0.022);
    EXPECT_TRUE(foot.T_L_V.translation().isApprox(m.leg(leg).p_L_foot_m));
    EXPECT_EQ(foot.rgba, Eigen::Vector4d(1, 1, 1, 1));
  }
}

TEST(UrdfReaderTest, VisualCapsulesAndCylindersKeepTheirKind) {
  const std::string text = Replace(
      ReadText(kGo2), "<link name=\"FL_thigh\">",
      "<link name=\"FL_thigh\">\n    <visual><origin xyz=\"0 0 -0.1\" rpy=\"0 0 0\"/>"
      "<geometry><capsule radius=\"0.02\" length=\"0.11\"/></geometry></visual>\n"
      "    <visual><geometry><cylinder radius=\"0.03\" length=\"0.05\"/></geometry></visual>");
  const RobotModel m = RobotModel::FromUrdfString(text, "v.urdf");
  ExpectSamePhysics(m, Go2());
  const BodyData& thigh = m.bodies()[m.joint(m.JointIndex(RobotModel::kFL, 1)).body];
  ASSERT_EQ(thigh.visuals.size(), 2u);
  EXPECT_EQ(thigh.visuals[0].type, VisualGeometry::Type::kCapsule);
  EXPECT_DOUBLE_EQ(thigh.visuals[0].radius_m, 0.02);
  EXPECT_DOUBLE_EQ(thigh.visuals[0].length_m, 0.11);
  EXPECT_TRUE(thigh.visuals[0].T_L_V.translation().isApprox(Eigen::Vector3d(0, 0, -0.1)));
  EXPECT_EQ(thigh.visuals[1].type, VisualGeometry::Type::kCylinder);
  EXPECT_DOUBLE_EQ(thigh.visuals[1].length_m, 0.05);
  // The collision capsule of the same link is still a capsule.
  EXPECT_EQ(thigh.shapes[0].type, CollisionShape::Type::kCapsule);
}

TEST(UrdfReaderTest, WarnsAboutMeshCollisionsTheSimulationIgnores) {
  const std::string path = kFixtures + "go2_mesh_visuals.urdf";
  const RobotModel m = RobotModel::FromUrdfFile(path);
  ASSERT_EQ(m.warnings().size(), 2u);
  EXPECT_EQ(m.warnings()[0],
            path + ": link 'base' <collision> 1: mesh 'package://go2_description/meshes/"
                   "base_collision.stl' is not used by the physics (only box, sphere, cylinder and "
                   "capsule collisions are); the link's 1 primitive collision(s) are used");
  EXPECT_EQ(m.warnings()[1],
            path + ": link 'Head_upper' <collision> 0: mesh 'package://go2_description/meshes/"
                   "head_collision.stl' is not used by the physics (only box, sphere, cylinder and "
                   "capsule collisions are); the link has no collision shape in the simulation");
  for (const CollisionShape& s : m.bodies()[0].shapes) EXPECT_NE(s.source_link, "Head_upper");
}

TEST(UrdfReaderTest, WarnsWhenTheTrunkIsLeftWithoutACollisionShape) {
  const std::string text =
      Replace(ReadText(kGo2), "<geometry><box size=\"0.3762 0.0935 0.114\"/></geometry>",
              "<geometry><mesh filename=\"package://go2_description/meshes/trunk.stl\"/></geometry>");
  const RobotModel m = RobotModel::FromUrdfString(text, "w.urdf");
  EXPECT_TRUE(m.bodies()[0].shapes.empty());
  ASSERT_EQ(m.warnings().size(), 2u);
  EXPECT_EQ(m.warnings()[0].rfind("w.urdf: link 'base' <collision> 0: mesh ", 0), 0u) << m.warnings()[0];
  EXPECT_EQ(m.warnings()[1],
            "w.urdf: link 'base' (trunk): no box, sphere, cylinder or capsule collision on the trunk "
            "or the links fixed to it, so the simulator cannot see the trunk touch the ground "
            "(falls are then detected from trunk height and tilt only); add a <box> collision");
}

TEST(UrdfReaderTest, ToleratesGazeboTransmissionAndDontCollapse) {
  // urdfdom reads <link>, <joint> and <material> and skips everything else;
  // dont_collapse is an attribute it never looks at. The reader merges the
  // dont_collapse foot joints like any fixed joint.
  const RobotModel m = RobotModel::FromUrdfFile(kFixtures + "go2_gazebo_tags.urdf");
  ExpectSamePhysics(m, Go2());
  EXPECT_TRUE(m.warnings().empty()) << m.warnings().front();
  EXPECT_EQ(m.BodyOfLink("FL_foot"), m.leg(RobotModel::kFL).foot_body);
  // The fixture really carries the tags.
  const std::string text = ReadText(kFixtures + "go2_gazebo_tags.urdf");
  for (const char* tag : {"dont_collapse=\"true\"", "<gazebo reference=\"FL_foot\">", "<transmission ",
                          "<mujoco>", "<ros2_control ", "<safety_controller "}) {
    EXPECT_NE(text.find(tag), std::string::npos) << tag;
  }
}

TEST(UrdfReaderTest, LoadsAVendorStyleExportAsTheSameRobot) {
  const RobotModel m = RobotModel::FromUrdfFile(kFixtures + "go2_vendor_export.urdf");
  ExpectSamePhysics(m, Go2());  // home pose from the default: no <tracer> element
  EXPECT_EQ(m.bodies()[0].name, "base");
  EXPECT_EQ(m.BodyOfLink("trunk"), 0);
  EXPECT_EQ(m.BodyOfLink("imu"), 0);
  EXPECT_EQ(m.BodyOfLink("camera_optical"), 0);
  EXPECT_EQ(m.warnings().size(), 2u);  // the two mesh collisions
  int meshes = 0;
  for (const BodyData& b : m.bodies()) {
    for (const VisualGeometry& v : b.visuals) meshes += v.type == VisualGeometry::Type::kMesh;
  }
  EXPECT_EQ(meshes, 2 + 3 * 4);  // trunk, head; hip, thigh, calf per leg
}

// ---- Still refused -------------------------------------------------------------

TEST(UrdfReaderErrorTest, RefusesAMovingLinkWithZeroMass) {
  const std::string path = kFixtures + "go2_moving_link_zero_mass.urdf";
  EXPECT_EQ(LoadError("go2_moving_link_zero_mass.urdf"),
            path + ": link 'FL_calf' <inertial>: no mass on a moving body (joint 'FL_calf_joint', "
                   "revolute): the link and the links fixed to it have a total mass of 0 kg "
                   "['FL_calf' (mass 0), 'FL_foot' (no <inertial>)]; massless links are accepted "
                   "only when fixed to a body that has mass");
}

TEST(UrdfReaderErrorTest, RefusesATrunkWithoutMass) {
  std::string text = ReadText(kGo2);
  const auto a = text.find("<inertial>");
  const auto b = text.find("</inertial>", a) + std::string("</inertial>").size();
  text.erase(a, b - a);
  EXPECT_EQ(InputErrorOf([&] { (void)RobotModel::FromUrdfString(text, "t.urdf"); }),
            "t.urdf: link 'base' <inertial>: no mass on the trunk (floating base): the link and the "
            "links fixed to it have a total mass of 0 kg ['base' (no <inertial>)]; massless links "
            "are accepted only when fixed to a body that has mass");
}

TEST(UrdfReaderErrorTest, RefusesNegativeMassEvenOnAFixedLink) {
  const std::string text = Replace(ReadText(kFixtures + "go2_zero_mass_sensors.urdf"),
                                   "<mass value=\"0\"/>", "<mass value=\"-0.1\"/>");
  EXPECT_EQ(InputErrorOf([&] { (void)RobotModel::FromUrdfString(text, "n.urdf"); }),
            "n.urdf: link 'imu' <inertial> <mass>: mass must be >= 0 (0 for a massless frame), "
            "found -0.1");
}

TEST(UrdfReaderErrorTest, RefusesANonPositiveDefiniteInertia) {
  const std::string path = kFixtures + "go2_indefinite_inertia.urdf";
  EXPECT_EQ(LoadError("go2_indefinite_inertia.urdf"),
            path + ": link 'FL_thigh' <inertial> <inertia>: principal moments (-0.00331877 "
                   "0.00115901 0.0148298) kg m^2 are not all >= 0 (an inertia tensor must be "
                   "positive semi-definite; check the signs of ixy, ixz, iyz)");
}

TEST(UrdfReaderErrorTest, RefusesInertiaViolatingTheTriangleInequality) {
  const std::string bad = Replace(ReadText(kGo2), "ixx=\"0.02448\"", "ixx=\"0.5\"");
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "x.urdf"); });
  EXPECT_EQ(msg.rfind("x.urdf: link 'base' <inertial> <inertia>: principal moments (", 0), 0u) << msg;
  EXPECT_NE(msg.find(") kg m^2 violate the triangle inequality (each must be <= the sum of the other "
                     "two; no real mass distribution has them)"),
            std::string::npos)
      << msg;
}

TEST(UrdfReaderErrorTest, RefusesAMovingBodyWhoseInertiaIsOnlyAPointMass) {
  // A point mass is a valid part of a body, not a body on its own.
  const std::string bad =
      Replace(ReadText(kGo2),
              "ixx=\"0.00048\" ixy=\"-3.01e-06\" ixz=\"1.11e-06\" iyy=\"0.000884\" iyz=\"-1.42e-06\" izz=\"0.000596\"",
              "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"");
  // (The moments print as round-off of the parallel-axis terms, ~1e-38.)
  const std::string msg = InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "p.urdf"); });
  EXPECT_EQ(msg.rfind("p.urdf: link 'FL_hip' <inertial>: the body rooted at this link (links fixed "
                      "to it included) has inertia principal moments (",
                      0),
            0u)
      << msg;
  EXPECT_NE(msg.find(") kg m^2, not all positive (a rigid body's inertia tensor must be positive "
                     "definite)"),
            std::string::npos)
      << msg;
}

TEST(UrdfReaderErrorTest, RefusesAMissingLeg) {
  const std::string path = kFixtures + "go2_missing_leg.urdf";
  EXPECT_EQ(LoadError("go2_missing_leg.urdf"),
            path + ": link 'base' (trunk): expected 4 legs (chains of 3 revolute or continuous "
                   "joints from the trunk, each ending in a body with a sphere collision, the "
                   "foot), found 3: FL (joint 'FL_hip_joint'), FR (joint 'FR_hip_joint'), RL "
                   "(joint 'RL_hip_joint'); missing RR");
}

TEST(UrdfReaderErrorTest, RefusesAnActuatedJointWithoutLimits) {
  const std::string path = kFixtures + "go2_joint_without_limit.urdf";
  EXPECT_EQ(LoadError("go2_joint_without_limit.urdf"),
            path + ": joint 'RL_thigh_joint' <limit>: missing; actuated joints need <limit "
                   "effort=\"..\" velocity=\"..\"/> (revolute joints also lower=\"..\" "
                   "upper=\"..\"); the simulator clips torque and speed to them");
}

TEST(UrdfReaderErrorTest, RefusesAContinuousJointWithoutLimits) {
  // urdfdom itself accepts a continuous joint without <limit>; the reader does not.
  std::string text = Replace(ReadText(kGo2), "name=\"FR_calf_joint\" type=\"revolute\"",
                             "name=\"FR_calf_joint\" type=\"continuous\"");
  const auto a = text.find("name=\"FR_calf_joint\"");
  text = text.substr(0, a) +
         Replace(text.substr(a),
                 "    <limit lower=\"-2.7227\" upper=\"-0.83776\" effort=\"45.43\" velocity=\"15.7\"/>\n", "");
  EXPECT_EQ(InputErrorOf([&] { (void)RobotModel::FromUrdfString(text, "c.urdf"); }),
            "c.urdf: joint 'FR_calf_joint' <limit>: missing; actuated joints need <limit "
            "effort=\"..\" velocity=\"..\"/> (revolute joints also lower=\"..\" upper=\"..\"); the "
            "simulator clips torque and speed to them");
}

TEST(UrdfReaderErrorTest, RefusesALimitWithoutEffort) {
  const std::string bad =
      Replace(ReadText(kGo2), "upper=\"-0.83776\" effort=\"45.43\" velocity", "upper=\"-0.83776\" velocity");
  EXPECT_EQ(InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "e.urdf"); }),
            "e.urdf: joint 'FL_calf_joint' <limit>: effort missing; actuated joints need <limit "
            "effort=\"..\" velocity=\"..\"/> (torque limit in N m, speed limit in rad/s)");
}

TEST(UrdfReaderErrorTest, RefusesANonPositiveEffortLimit) {
  const std::string bad = Replace(ReadText(kGo2), "effort=\"45.43\"", "effort=\"0\"");
  EXPECT_EQ(InputErrorOf([&] { (void)RobotModel::FromUrdfString(bad, "z.urdf"); }),
            "z.urdf: joint 'FL_calf_joint' <limit>: effort must be > 0, found 0");
}

TEST(UrdfReaderErrorTest, FootWithOnlyAMeshCollisionIsRefusedWithAHint) {
  std::string text = ReadText(kGo2);
  const auto a = text.find("<link name=\"RR_foot\">");
  text = text.substr(0, a) + Replace(text.substr(a), "<sphere radius=\"0.022\"/>",
                                     "<mesh filename=\"package://go2_description/meshes/foot.stl\"/>");
  EXPECT_EQ(InputErrorOf([&] { (void)RobotModel::FromUrdfString(text, "f.urdf"); }),
            "f.urdf: leg RR (joint 'RR_calf_joint'): no sphere collision on the last link or links "
            "fixed to it (the foot); mesh collisions are not used (on link 'RR_foot'): add a "
            "<sphere> collision at the foot centre");
}

}  // namespace
}  // namespace tracer

#pragma once
// A legged robot as data: masses, inertias, collision primitives, joint axes,
// origins and limits read from a URDF file, plus the leg kinematics that
// controllers need (foot positions, Jacobians, inverse kinematics, composite
// inertia). Nothing here depends on the physics engine; core/sim builds its
// Bullet multibody from exactly these numbers, so a controller and the
// simulator can never disagree about the robot.
//
// Frames (Drake monogram notation): B = trunk (URDF root link) frame,
// x forward, y left, z up. L = a body's frame (the URDF frame of the first
// link of the body). p_B_foot = foot sphere centre expressed in B.
//
// Reduction: links joined by fixed joints are merged into one rigid body
// (mass, centre of mass and inertia combined; collision shapes, visuals and
// link frames kept). A link with mass 0 or without <inertial> contributes no
// mass (a sensor frame such as an IMU); every body moved by a joint must end
// up with mass > 0. The remaining bodies are the trunk and one body per
// actuated joint. docs/robot_urdf.md describes what is read, ignored and
// required.
//
// Actuated joint order (the order of every joint vector in this project):
// legs FL, FR, RL, RR, each hip (abduction), thigh (hip pitch), calf (knee).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tracer {

/// Collision primitive, posed in its body's frame. Cylinders and capsules
/// have their axis along the shape frame's z axis (URDF convention).
struct CollisionShape {
  enum class Type { kBox, kSphere, kCylinder, kCapsule };
  Type type = Type::kSphere;
  Eigen::Isometry3d T_L_S = Eigen::Isometry3d::Identity();  ///< shape frame in body frame
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();     ///< full edge lengths (box)
  double radius_m = 0.0;                                     ///< sphere, cylinder, capsule
  /// Cylinder: full length. Capsule: length of the cylindrical part, i.e. the
  /// distance between the two hemisphere centres (total = length + 2 radius),
  /// the same convention as pybullet's URDF <capsule>.
  double length_m = 0.0;
  std::string source_link;  ///< URDF link that declared it (before merging)
};

/// What a URDF <visual> draws, posed in its body's frame. The physics never
/// reads it (it uses CollisionShape); it is kept so that a viewer, e.g. a
/// browser replay, can draw the robot as its URDF models it, meshes included
/// when their URIs resolve. Cylinders and capsules: axis along the visual
/// frame's z axis, sizes as in CollisionShape.
struct VisualGeometry {
  enum class Type { kBox, kSphere, kCylinder, kCapsule, kMesh };
  Type type = Type::kBox;
  Eigen::Isometry3d T_L_V = Eigen::Isometry3d::Identity();  ///< visual frame in body frame
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();     ///< full edge lengths (box)
  double radius_m = 0.0;                                     ///< sphere, cylinder, capsule
  double length_m = 0.0;                                     ///< cylinder, capsule (see CollisionShape)
  /// Mesh: the filename attribute exactly as written (package://pkg/meshes/x.dae,
  /// file:///..., or a path relative to the URDF file). Not resolved or opened.
  std::string mesh_uri;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();      ///< mesh <scale>, 1 1 1 if absent
  std::string name;           ///< <visual name="..">, may be empty
  std::string material_name;  ///< <material name="..">, may be empty
  /// Colour of the material: an inline <color rgba> or that of the robot-level
  /// <material> of the same name (which urdfdom lets win). has_rgba = false
  /// when neither gives one (rgba then stays opaque white).
  bool has_rgba = false;
  Eigen::Vector4d rgba = Eigen::Vector4d::Ones();
  std::string texture_uri;  ///< <texture filename>, as written, may be empty
  std::string source_link;  ///< URDF link that declared it (before merging)
};

/// A URDF link merged into a body: the body's own first link (identity) or a
/// link attached to it by fixed joints, such as a sensor frame (imu, radar,
/// camera), kept so that its pose can be looked up after merging.
struct LinkFrame {
  std::string name;                                          ///< URDF link name
  Eigen::Isometry3d T_L_F = Eigen::Isometry3d::Identity();  ///< link frame in body frame
  double mass_kg = 0.0;        ///< the link's own <inertial> mass (0 when massless or absent)
  bool has_inertial = false;   ///< the link has an <inertial> element
};

/// Mass properties of one rigid body.
struct InertialData {
  double mass_kg = 0.0;
  Eigen::Vector3d p_L_com_m = Eigen::Vector3d::Zero();       ///< centre of mass in body frame
  Eigen::Matrix3d I_com_L_kgm2 = Eigen::Matrix3d::Zero();    ///< about the CoM, body axes
  /// Principal axes: I_com_L = R_L_P diag(principal_moments) R_L_Pᵀ, with
  /// R_L_P a proper rotation. Bullet links take a diagonal inertia, so the
  /// simulator uses the principal frame P as the link's dynamics frame.
  Eigen::Matrix3d R_L_P = Eigen::Matrix3d::Identity();
  Eigen::Vector3d principal_moments_kgm2 = Eigen::Vector3d::Zero();
};

/// Limits and passive dynamics of one actuated revolute joint (URDF <limit>,
/// <dynamics>). A continuous joint has has_position_limits = false.
struct JointLimits {
  bool has_position_limits = true;
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double effort_Nm = 0.0;        ///< torque limit, > 0
  double velocity_radps = 0.0;   ///< speed limit, > 0
  double damping_Nmsprad = 0.0;  ///< viscous damping (URDF <dynamics damping>)
  double friction_Nm = 0.0;      ///< Coulomb friction (URDF <dynamics friction>), not simulated yet
};

/// One rigid body of the reduced tree. Body 0 is the trunk (floating base).
/// Body j + 1 is the child of actuated joint j; parent indices precede
/// children, which is the order Bullet's btMultiBody needs.
struct BodyData {
  std::string name;     ///< URDF name of the body's first link
  int parent = -1;      ///< parent body index; -1 for the trunk
  int joint = -1;       ///< actuated joint connecting it to the parent; -1 for the trunk
  /// Joint frame J in the parent body frame at q = 0. The body frame L
  /// coincides with J (URDF: a joint's frame is its child link's frame).
  Eigen::Isometry3d T_P_J = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis_L = Eigen::Vector3d::UnitX();  ///< unit joint axis, body frame
  InertialData inertial;
  std::vector<CollisionShape> shapes;                 ///< in the body frame
  std::vector<VisualGeometry> visuals;                ///< in the body frame, URDF order
  /// Links merged into this body, the body's own link first, then the links
  /// fixed to it in depth-first URDF order.
  std::vector<LinkFrame> links;
};

/// One actuated joint.
struct JointData {
  std::string name;  ///< URDF joint name
  int body = -1;     ///< child body index
  int leg = -1;      ///< leg index 0..3
  int index_in_leg = -1;  ///< 0 hip, 1 thigh, 2 calf
  JointLimits limits;
};

/// One leg: three actuated joints from the trunk to a spherical foot.
struct LegData {
  std::string name;              ///< "FL", "FR", "RL" or "RR"
  std::array<int, 3> joints{};   ///< actuated joint indices, hip to calf
  int foot_body = -1;            ///< body carrying the foot sphere
  std::string foot_link;         ///< URDF link that declares the foot sphere
  Eigen::Vector3d p_L_foot_m = Eigen::Vector3d::Zero();  ///< foot sphere centre in the foot body frame
  double foot_radius_m = 0.0;
};

/// Mass, centre of mass and rotational inertia of a set of bodies.
struct RigidBodyInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d p_B_com_m = Eigen::Vector3d::Zero();     ///< CoM in the trunk frame
  Eigen::Matrix3d I_com_B_kgm2 = Eigen::Matrix3d::Zero();  ///< about the CoM, trunk axes
};

/// Result of a leg inverse-kinematics solve.
struct LegIkResult {
  Eigen::Vector3d q_leg_rad = Eigen::Vector3d::Zero();
  bool converged = false;  ///< residual below tolerance within the joint limits
  double residual_m = 0.0; ///< |FootPosition_B(q) - target|
  int iterations = 0;
};

class RobotModel {
 public:
  static constexpr int kNumLegs = 4;
  static constexpr int kJointsPerLeg = 3;
  enum Leg : int { kFL = 0, kFR = 1, kRL = 2, kRR = 3 };

  /// Reads a URDF file. Supported beyond plain URDF (both optional):
  ///  - <capsule radius=".." length=".."/> inside <geometry> (pybullet's
  ///    convention; urdfdom itself knows no capsules);
  ///  - a <tracer> element under <robot> with
  ///      <home_pose q_leg_rad="hip thigh calf" [leg="FL"]/>   (rad)
  ///      <body_damping linear="0" angular="0"/>   velocity damping of every body
  ///    Without it the home pose is (0, 0.9, -1.8) rad per leg and damping 0.
  /// Legs are found from the tree: four chains of exactly three revolute (or
  /// continuous) joints from the trunk, each ending in a body with a sphere
  /// collision (the foot); a chain's name follows the sign of its first joint's
  /// origin (x > 0 front, y > 0 left).
  /// Accepted as vendors export them: massless links and links without
  /// <inertial> on fixed joints (merged as frames), mesh visuals (kept in
  /// BodyData::visuals) and mesh collisions (not used by the physics; see
  /// warnings()), and elements and attributes urdfdom does not know
  /// (<gazebo>, <transmission>, dont_collapse, ...), which are ignored.
  /// Throws tracer::InputError naming the file and the element (e.g.
  /// "go2.urdf: link 'FL_calf' <inertial>: ...") for what is wrong: missing or
  /// unreadable file, malformed XML, URDF errors reported by urdfdom, negative
  /// mass, a moving body without mass, inertia that is not positive
  /// (semi-)definite or violates the triangle inequality, unsupported joint
  /// types, leg structure, missing or invalid limits.
  static RobotModel FromUrdfFile(const std::filesystem::path& path);
  /// Same, from URDF text; `source_name` is used in error messages.
  static RobotModel FromUrdfString(const std::string& urdf_xml, const std::string& source_name);

  /// A copy with `payload_kg` added to the trunk, distributed like the trunk
  /// itself (same centre of mass, inertia scaled by the mass ratio). Throws
  /// InputError for a negative payload.
  RobotModel WithTrunkPayload(double payload_kg) const;

  // ---- Data ---------------------------------------------------------------
  const std::string& name() const { return name_; }
  const std::filesystem::path& source_path() const { return source_path_; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const std::vector<BodyData>& bodies() const { return bodies_; }
  const std::vector<JointData>& joints() const { return joints_; }
  const JointData& joint(int j) const;
  const std::array<LegData, kNumLegs>& legs() const { return legs_; }
  const LegData& leg(int leg) const;
  /// Index of the actuated joint `index_in_leg` (0..2) of `leg` (0..3).
  int JointIndex(int leg, int index_in_leg) const;
  double foot_radius_m(int leg) const { return this->leg(leg).foot_radius_m; }
  /// Extra trunk payload applied by WithTrunkPayload (0 for a file model).
  double payload_kg() const { return payload_kg_; }
  /// Velocity damping of every body requested by the model, as Bullet's
  /// btMultiBody applies it: F = -m v c (1 + |v|), τ = -I ω c (1 + |ω|),
  /// c in 1/s. 0 unless the file asks for it (Bullet's own default, 0.04,
  /// would dissipate energy that no joint meter sees).
  double body_linear_damping() const { return body_linear_damping_; }
  double body_angular_damping() const { return body_angular_damping_; }

  /// Torque and speed limits in actuated-joint order (N·m, rad/s).
  Eigen::VectorXd effort_limits_Nm() const;
  Eigen::VectorXd velocity_limits_radps() const;
  /// Position limits in actuated-joint order (rad; ±inf for continuous joints).
  Eigen::VectorXd lower_limits_rad() const;
  Eigen::VectorXd upper_limits_rad() const;

  /// Home joint configuration (rad), actuated-joint order.
  const Eigen::VectorXd& home_q_rad() const { return home_q_; }
  Eigen::Vector3d home_q_leg_rad(int leg) const;

  double total_mass_kg() const;

  /// Index of the body that URDF link `link_name` was merged into (its frame
  /// is in bodies()[b].links), or -1 if the model has no such link.
  int BodyOfLink(const std::string& link_name) const;

  /// What the reader accepted but did not use, one sentence each, prefixed
  /// with the file name like the errors: mesh collisions the physics ignores
  /// (and links left without a collision shape), inertia given with mass 0,
  /// urdfdom's own warnings. Empty for the project's models. Library code
  /// never prints: the caller decides whether to show them.
  const std::vector<std::string>& warnings() const { return warnings_; }

  // ---- Kinematics (all in the trunk frame B) --------------------------------
  /// Pose of every body frame in B for joint positions q (actuated order).
  std::vector<Eigen::Isometry3d> BodyPoses_B(const Eigen::VectorXd& q_rad) const;

  /// Origin of the leg's first (hip) joint in B. Independent of q.
  Eigen::Vector3d HipPosition_B(int leg) const;

  /// Foot sphere centre in B for the leg's three joint positions (rad).
  Eigen::Vector3d FootPosition_B(int leg, const Eigen::Vector3d& q_leg_rad) const;

  /// d p_B_foot / d q_leg (m/rad), column k for the leg's joint k.
  Eigen::Matrix3d FootJacobian_B(int leg, const Eigen::Vector3d& q_leg_rad) const;

  /// Foot positions at the home pose (the nominal stance footprint).
  Eigen::Vector3d NominalFootPosition_B(int leg) const;

  /// Damped Newton (Levenberg-Marquardt) solve of FootPosition_B(leg, q) =
  /// p_B_foot within the joint position limits, started from `q_seed` (and
  /// from the home pose if that fails). Never throws; check `converged`.
  LegIkResult LegInverseKinematics(int leg, const Eigen::Vector3d& p_B_foot_m,
                                   const Eigen::Vector3d& q_seed_rad, double tolerance_m = 1e-6,
                                   int max_iterations = 50) const;
  LegIkResult LegInverseKinematics(int leg, const Eigen::Vector3d& p_B_foot_m) const {
    return LegInverseKinematics(leg, p_B_foot_m, home_q_leg_rad(leg));
  }

  // ---- Whole-body mass properties ------------------------------------------
  /// Composite mass, CoM and inertia of all bodies for joint positions q.
  RigidBodyInertia CompositeInertia_B(const Eigen::VectorXd& q_rad) const;
  /// Same at the home pose (cached). The single-rigid-body model of the NMPC.
  const RigidBodyInertia& HomeCompositeInertia_B() const { return home_inertia_; }

  /// Height of the trunk origin above flat ground at the home pose with the
  /// trunk level and the lowest foot sphere touching the ground (m).
  double nominal_standing_height_m() const { return nominal_height_m_; }

 private:
  friend class UrdfModelBuilder;
  RobotModel() = default;
  /// Validates mass properties and computes the cached quantities; throws
  /// InputError prefixed with `source`.
  void Finalize(const std::string& source);

  /// Foot sphere centre of `leg` and the three joint origins/axes in B.
  void LegChain_B(int leg, const Eigen::Vector3d& q_leg_rad, Eigen::Vector3d* p_foot,
                  std::array<Eigen::Vector3d, 3>* origins,
                  std::array<Eigen::Vector3d, 3>* axes) const;

  std::string name_;
  std::filesystem::path source_path_;
  std::vector<BodyData> bodies_;
  std::vector<JointData> joints_;
  std::array<LegData, kNumLegs> legs_;
  Eigen::VectorXd home_q_;
  double payload_kg_ = 0.0;
  double body_linear_damping_ = 0.0;
  double body_angular_damping_ = 0.0;
  RigidBodyInertia home_inertia_;
  double nominal_height_m_ = 0.0;
  std::vector<std::string> warnings_;
};

}  // namespace tracer

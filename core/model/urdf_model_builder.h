#pragma once
// Internal to core/model (the URDF reader's files): the builder that turns a
// parsed urdfdom model into a RobotModel, in two stages:
//  * urdf_body_tree.cc reads the link tree into bodies: links on fixed
//    joints merge into the body of their parent (a massless frame or a part
//    of its mass), every revolute or continuous joint starts a new body;
//  * urdf_model_assembly.cc finds the four legs in those bodies and
//    assembles the model: bodies in actuated-joint order, joints, feet and
//    the home pose.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <urdf_model/model.h>

#include "core/model/robot_model.h"
#include "core/model/urdf_preprocess.h"

namespace tracer {

namespace urdf_internal {

/// Mass properties of one URDF link expressed in its body's frame.
struct InertialPiece {
  double mass_kg;
  Eigen::Vector3d p_L_com;
  Eigen::Matrix3d I_com_L;
};

}  // namespace urdf_internal

/// Builds a RobotModel from a parsed urdfdom model (friend of RobotModel).
class UrdfModelBuilder {
 public:
  UrdfModelBuilder(std::string source, urdf_internal::PreprocessResult pre)
      : source_(std::move(source)), pre_(std::move(pre)) {}

  RobotModel Build(const urdf::ModelInterface& urdf);

 private:
  struct ProtoBody {
    std::string name;
    int parent = -1;
    Eigen::Isometry3d T_P_J = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis_L = Eigen::Vector3d::UnitX();
    std::string joint_name;
    std::string joint_type;
    JointLimits limits;
    std::vector<urdf_internal::InertialPiece> inertia;
    std::vector<CollisionShape> shapes;
    std::vector<VisualGeometry> visuals;
    std::vector<LinkFrame> links;
    std::vector<std::string> mesh_collision_links;  // links whose mesh collisions were dropped
    std::vector<int> children;  // proto-body indices
  };
  /// One leg: the proto-bodies of its hip, thigh and calf joints.
  struct Chain {
    std::array<int, 3> proto{-1, -1, -1};
  };
  using Legs = std::array<Chain, 4>;  // FL, FR, RL, RR

  // The body tree (urdf_body_tree.cc).
  /// proto_ from the root link down; every body has mass.
  void ReadBodyTree(const urdf::ModelInterface& urdf);
  /// Adds `link` (posed at T_L_link in body `b`) and everything fixed to it.
  void Absorb(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddInertial(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddShapes(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddVisuals(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  JointLimits ReadLimits(const urdf::Joint& joint) const;
  /// Every body moved by a joint (and the trunk) needs mass > 0.
  void CheckBodyMasses() const;

  // The model (urdf_model_assembly.cc).
  Legs FindLegs() const;
  Chain FollowChain(int first) const;
  int LegOfChain(const Chain& c) const;
  [[noreturn]] void FailLegCount(const Legs& legs, int found) const;
  void AddBody(RobotModel& m, int p, std::vector<int>* body_of_proto) const;
  void AddBodies(RobotModel& m, const Legs& legs);
  void AddLegJoints(RobotModel& m, int leg, const Chain& c, std::vector<int>* body_of_proto) const;
  void SetFoot(RobotModel& m, int leg, const Chain& c) const;
  void SetHomePose(RobotModel& m) const;

  void Warn(const std::string& what) { warnings_.push_back(source_ + ": " + what); }

  std::string source_;
  urdf_internal::PreprocessResult pre_;
  std::vector<ProtoBody> proto_;
  std::vector<std::string> warnings_;
};

}  // namespace tracer

// The second stage of UrdfModelBuilder (see urdf_model_builder.h): the
// quadruped in the body tree. Its legs are the chains of three actuated
// joints from the trunk, named by the side of their hip; the model lists
// the trunk, then each leg's hip, thigh and calf bodies (FL, FR, RL, RR),
// which is the order of the actuated joints everywhere else.

#include <string>
#include <utility>
#include <vector>

#include "core/model/urdf_messages.h"
#include "core/model/urdf_model_builder.h"

namespace tracer {

using urdf_internal::Fail;
using urdf_internal::InertialPiece;

namespace {

constexpr const char* kLegNames[4] = {"FL", "FR", "RL", "RR"};

InertialData CombineInertia(const std::vector<InertialPiece>& pieces) {
  InertialData out;
  double m = 0.0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (const auto& p : pieces) {
    m += p.mass_kg;
    mc += p.mass_kg * p.p_L_com;
  }
  out.mass_kg = m;
  if (m <= 0.0) return out;
  out.p_L_com_m = mc / m;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const auto& p : pieces) {
    const Eigen::Vector3d d = p.p_L_com - out.p_L_com_m;
    I += p.I_com_L + p.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  out.I_com_L_kgm2 = 0.5 * (I + I.transpose());
  return out;
}

}  // namespace

RobotModel UrdfModelBuilder::Build(const urdf::ModelInterface& urdf) {
  ReadBodyTree(urdf);
  const Legs legs = FindLegs();

  RobotModel m;
  m.name_ = urdf.getName();
  m.body_linear_damping_ = pre_.ext.body_linear_damping;
  m.body_angular_damping_ = pre_.ext.body_angular_damping;
  AddBodies(m, legs);
  SetHomePose(m);
  m.warnings_ = warnings_;
  return m;
}

// Legs: chains of exactly three actuated joints from the trunk, one on each
// side front and rear.
UrdfModelBuilder::Legs UrdfModelBuilder::FindLegs() const {
  Legs legs;
  int found = 0;
  for (int first : proto_[0].children) {
    const Chain c = FollowChain(first);
    const int leg = LegOfChain(c);
    if (legs[leg].proto[0] >= 0) {
      Fail(source_, std::string("two legs map to ") + kLegNames[leg] + " (joints '" +
                        proto_[legs[leg].proto[0]].joint_name + "' and '" + proto_[c.proto[0]].joint_name + "')");
    }
    legs[leg] = c;
    ++found;
  }
  if (found != 4) FailLegCount(legs, found);
  return legs;
}

// The chain of actuated joints that starts at the trunk's child `first`.
UrdfModelBuilder::Chain UrdfModelBuilder::FollowChain(int first) const {
  Chain c;
  int cur = first;
  for (int k = 0; k < 3; ++k) {
    c.proto[k] = cur;
    const auto& ch = proto_[cur].children;
    if (k < 2) {
      if (ch.size() != 1) {
        Fail(source_, "joint '" + proto_[cur].joint_name + "' starts a chain that is not a leg: "
                      "expected 3 actuated joints in series from the trunk to a foot, found " +
                      std::to_string(k + 1) + " followed by " + std::to_string(ch.size()) +
                      " branches");
      }
      cur = ch[0];
    } else if (!ch.empty()) {
      Fail(source_, "leg ending at joint '" + proto_[cur].joint_name +
                    "' has more than 3 actuated joints; only 3-DoF legs are supported");
    }
  }
  return c;
}

// FL, FR, RL or RR (0..3) from the side of the hip joint in the trunk frame.
int UrdfModelBuilder::LegOfChain(const Chain& c) const {
  const Eigen::Vector3d p_hip = proto_[c.proto[0]].T_P_J.translation();
  if (p_hip.x() == 0.0 || p_hip.y() == 0.0) {
    Fail(source_, "joint '" + proto_[c.proto[0]].joint_name +
                  "' <origin>: hip origin must have non-zero x and y to tell front/rear and "
                  "left/right");
  }
  return (p_hip.x() > 0.0 ? 0 : 2) + (p_hip.y() > 0.0 ? 0 : 1);
}

void UrdfModelBuilder::FailLegCount(const Legs& legs, int found_count) const {
  std::string found, missing;
  for (int leg = 0; leg < 4; ++leg) {
    if (legs[leg].proto[0] >= 0) {
      found += (found.empty() ? "" : ", ") + std::string(kLegNames[leg]) + " (joint '" +
               proto_[legs[leg].proto[0]].joint_name + "')";
    } else {
      missing += (missing.empty() ? "" : ", ") + std::string(kLegNames[leg]);
    }
  }
  Fail(source_, "link '" + proto_[0].name + "' (trunk): expected 4 legs (chains of 3 revolute or "
                    "continuous joints from the trunk, each ending in a body with a sphere "
                    "collision, the foot), found " + std::to_string(found_count) +
                    (found.empty() ? std::string() : ": " + found) + "; missing " + missing);
}

// Reduced bodies in actuated-joint order: trunk, then FL hip/thigh/calf, ...
void UrdfModelBuilder::AddBodies(RobotModel& m, const Legs& legs) {
  std::vector<int> body_of_proto(proto_.size(), -1);
  AddBody(m, 0, &body_of_proto);
  if (m.bodies_[0].shapes.empty()) {
    Warn("link '" + proto_[0].name + "' (trunk): no box, sphere, cylinder or capsule collision on the "
         "trunk or the links fixed to it, so the simulator cannot see the trunk touch the ground "
         "(falls are then detected from trunk height and tilt only); add a <box> collision");
  }
  for (int leg = 0; leg < 4; ++leg) {
    AddLegJoints(m, leg, legs[leg], &body_of_proto);
    SetFoot(m, leg, legs[leg]);
  }
}

// Proto-body p as the model's next body (its parent is already in).
void UrdfModelBuilder::AddBody(RobotModel& m, int p, std::vector<int>* body_of_proto) const {
  const ProtoBody& pb = proto_[p];
  BodyData b;
  b.name = pb.name;
  b.parent = pb.parent < 0 ? -1 : (*body_of_proto)[pb.parent];
  b.T_P_J = pb.T_P_J;
  b.axis_L = pb.axis_L;
  b.inertial = CombineInertia(pb.inertia);
  b.shapes = pb.shapes;
  b.visuals = pb.visuals;
  b.links = pb.links;
  (*body_of_proto)[p] = static_cast<int>(m.bodies_.size());
  m.bodies_.push_back(std::move(b));
}

// The leg's three bodies and their joints.
void UrdfModelBuilder::AddLegJoints(RobotModel& m, int leg, const Chain& c, std::vector<int>* body_of_proto) const {
  LegData& ld = m.legs_[leg];
  ld.name = kLegNames[leg];
  for (int k = 0; k < 3; ++k) {
    AddBody(m, c.proto[k], body_of_proto);
    const int body = static_cast<int>(m.bodies_.size()) - 1;
    JointData jd;
    jd.name = proto_[c.proto[k]].joint_name;
    jd.body = body;
    jd.leg = leg;
    jd.index_in_leg = k;
    jd.limits = proto_[c.proto[k]].limits;
    m.bodies_[body].joint = static_cast<int>(m.joints_.size());
    ld.joints[k] = static_cast<int>(m.joints_.size());
    m.joints_.push_back(std::move(jd));
  }
}

// Foot: the sphere on the last body farthest from its joint axis origin
// (a knee bumper sphere, if any, sits closer to the knee).
void UrdfModelBuilder::SetFoot(RobotModel& m, int leg, const Chain& c) const {
  LegData& ld = m.legs_[leg];
  const int fb = m.joints_[ld.joints[2]].body;
  ld.foot_body = fb;
  double best = -1.0;
  for (const auto& s : m.bodies_[fb].shapes) {
    if (s.type != CollisionShape::Type::kSphere) continue;
    const double d = s.T_L_S.translation().norm();
    if (d > best) {
      best = d;
      ld.p_L_foot_m = s.T_L_S.translation();
      ld.foot_radius_m = s.radius_m;
      ld.foot_link = s.source_link;
    }
  }
  if (best < 0.0) {
    std::string meshes;
    for (const auto& l : proto_[c.proto[2]].mesh_collision_links) {
      meshes += (meshes.empty() ? "" : ", ") + ("'" + l + "'");
    }
    Fail(source_, "leg " + ld.name + " (joint '" + m.joints_[ld.joints[2]].name +
                      "'): no sphere collision on the last link or links fixed to it (the foot)" +
                      (meshes.empty() ? std::string()
                                      : "; mesh collisions are not used (on link " + meshes +
                                            "): add a <sphere> collision at the foot centre"));
  }
}

// Home pose of each leg: its <tracer><home_pose leg="..">, else the default
// <home_pose>, else hip 0, thigh 0.9, calf -1.8 rad; inside the joint
// limits. A leg named in <tracer> must be one of the four.
void UrdfModelBuilder::SetHomePose(RobotModel& m) const {
  m.home_q_.resize(12);
  for (int leg = 0; leg < 4; ++leg) {
    Eigen::Vector3d q(0.0, 0.9, -1.8);
    if (pre_.ext.has_default_home) q = pre_.ext.default_home;
    const auto it = pre_.ext.leg_home.find(m.legs_[leg].name);
    if (it != pre_.ext.leg_home.end()) q = it->second;
    for (int k = 0; k < 3; ++k) {
      const JointData& jd = m.joints_[m.legs_[leg].joints[k]];
      if (jd.limits.has_position_limits &&
          (q[k] < jd.limits.lower_rad || q[k] > jd.limits.upper_rad)) {
        Fail(source_, "home pose of joint '" + jd.name + "' (" + std::to_string(q[k]) +
                          " rad) is outside its limits; set <tracer><home_pose q_leg_rad=\"..\"/>");
      }
      m.home_q_[m.legs_[leg].joints[k]] = q[k];
    }
  }
  for (const auto& [leg_name, q] : pre_.ext.leg_home) {
    (void)q;
    bool known = false;
    for (const auto& l : m.legs_) known = known || l.name == leg_name;
    if (!known) Fail(source_, "<tracer><home_pose leg=\"" + leg_name + "\">: unknown leg (FL, FR, RL, RR)");
  }
}

}  // namespace tracer

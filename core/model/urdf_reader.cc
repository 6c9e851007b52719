// URDF -> RobotModel. urdfdom does the URDF semantics (link/joint graph,
// attribute parsing); TinyXML (which urdfdom itself is built on) handles the
// two things urdfdom does not know: <capsule> geometry and our <tracer>
// extension element.

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "core/common/error.h"
#include "core/model/robot_model.h"

namespace tracer {

namespace {

// urdfdom reports problems through console_bridge (to stderr by default) and
// returns a null model. Library code must not print, and the user needs the
// reason in the exception, so the messages are captured for the duration of
// one parse. console_bridge's handler is process-global: hence the mutex.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages_.empty()) messages_ += "; ";
      messages_ += text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

std::mutex& UrdfParseMutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

bool ReadDoubleAttribute(const TiXmlElement* e, const char* name, double* out) {
  const char* s = e->Attribute(name);
  if (s == nullptr) return false;
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  double v = 0.0;
  is >> v;
  if (is.fail() || !std::isfinite(v)) return false;
  is >> std::ws;
  if (!is.eof()) return false;
  *out = v;
  return true;
}

bool ReadVector3Attribute(const TiXmlElement* e, const char* name, Eigen::Vector3d* out) {
  const char* s = e->Attribute(name);
  if (s == nullptr) return false;
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    is >> v[i];
    if (is.fail() || !std::isfinite(v[i])) return false;
  }
  is >> std::ws;
  if (!is.eof()) return false;
  *out = v;
  return true;
}

/// Key of one <collision> element: (link name, index among the link's collisions).
using CollisionKey = std::pair<std::string, int>;

struct CapsuleSpec {
  double radius_m = 0.0;
  double length_m = 0.0;
};

struct TracerExtension {
  bool has_default_home = false;
  Eigen::Vector3d default_home = Eigen::Vector3d::Zero();
  std::map<std::string, Eigen::Vector3d> leg_home;  // by leg name
  double body_linear_damping = 0.0;
  double body_angular_damping = 0.0;
};

/// Mass properties of one URDF link expressed in its body's frame.
struct InertialPiece {
  double mass_kg;
  Eigen::Vector3d p_L_com;
  Eigen::Matrix3d I_com_L;
};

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

/// Builds a RobotModel from a parsed urdfdom model (friend of RobotModel).
class UrdfModelBuilder {
 public:
  UrdfModelBuilder(std::string source, std::map<CollisionKey, CapsuleSpec> capsules,
                   TracerExtension ext)
      : source_(std::move(source)), capsules_(std::move(capsules)), ext_(std::move(ext)) {}

  RobotModel Build(const urdf::ModelInterface& urdf);

 private:
  struct ProtoBody {
    std::string name;
    int parent = -1;
    Eigen::Isometry3d T_P_J = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis_L = Eigen::Vector3d::UnitX();
    std::string joint_name;
    JointLimits limits;
    std::vector<InertialPiece> inertia;
    std::vector<CollisionShape> shapes;
    std::vector<int> children;  // proto-body indices
  };

  /// Adds `link` (posed at T_L_link in body `b`) and everything fixed to it.
  void Absorb(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddShapes(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  JointLimits ReadLimits(const urdf::Joint& joint) const;

  std::string source_;
  std::map<CollisionKey, CapsuleSpec> capsules_;
  TracerExtension ext_;
  std::vector<ProtoBody> proto_;
};

void UrdfModelBuilder::AddShapes(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link) {
  for (std::size_t k = 0; k < link.collision_array.size(); ++k) {
    const auto& col = link.collision_array[k];
    if (!col || !col->geometry) continue;
    CollisionShape s;
    s.source_link = link.name;
    s.T_L_S = T_L_link * ToIsometry(col->origin);
    const std::string where = "link '" + link.name + "' collision " + std::to_string(k);
    switch (col->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& g = static_cast<const urdf::Box&>(*col->geometry);
        s.type = CollisionShape::Type::kBox;
        s.box_size_m = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z);
        if (!(s.box_size_m.minCoeff() > 0.0)) Fail(source_, where + ": box size must be > 0");
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& g = static_cast<const urdf::Sphere&>(*col->geometry);
        s.type = CollisionShape::Type::kSphere;
        s.radius_m = g.radius;
        if (!(s.radius_m > 0.0)) Fail(source_, where + ": sphere radius must be > 0");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*col->geometry);
        const auto cap = capsules_.find({link.name, static_cast<int>(k)});
        s.type = cap != capsules_.end() ? CollisionShape::Type::kCapsule
                                        : CollisionShape::Type::kCylinder;
        s.radius_m = g.radius;
        s.length_m = g.length;
        if (!(s.radius_m > 0.0) || !(s.length_m >= 0.0) ||
            (s.type == CollisionShape::Type::kCylinder && !(s.length_m > 0.0))) {
          Fail(source_, where + ": radius must be > 0 and length > 0 (capsule: >= 0)");
        }
        break;
      }
      case urdf::Geometry::MESH:
        Fail(source_, where + ": mesh collision geometry is not supported; use box, sphere, "
                              "cylinder or capsule primitives");
    }
    proto_[b].shapes.push_back(s);
  }
}

JointLimits UrdfModelBuilder::ReadLimits(const urdf::Joint& joint) const {
  JointLimits l;
  const std::string where = "joint '" + joint.name + "'";
  if (!joint.limits) {
    Fail(source_, where + ": actuated joints need <limit effort=\"..\" velocity=\"..\"/> "
                          "(the simulator clips torque and speed to them)");
  }
  l.effort_Nm = joint.limits->effort;
  l.velocity_radps = joint.limits->velocity;
  if (!(l.effort_Nm > 0.0)) Fail(source_, where + ": <limit effort> must be > 0");
  if (!(l.velocity_radps > 0.0)) Fail(source_, where + ": <limit velocity> must be > 0");
  l.has_position_limits = joint.type == urdf::Joint::REVOLUTE;
  if (l.has_position_limits) {
    l.lower_rad = joint.limits->lower;
    l.upper_rad = joint.limits->upper;
    if (!(l.lower_rad < l.upper_rad)) {
      Fail(source_, where + ": <limit lower> must be < upper, found lower=" +
                        std::to_string(l.lower_rad) + " upper=" + std::to_string(l.upper_rad));
    }
  } else {
    l.lower_rad = -std::numeric_limits<double>::infinity();
    l.upper_rad = std::numeric_limits<double>::infinity();
  }
  if (joint.dynamics) {
    l.damping_Nmsprad = joint.dynamics->damping;
    l.friction_Nm = joint.dynamics->friction;
    if (!(l.damping_Nmsprad >= 0.0) || !(l.friction_Nm >= 0.0)) {
      Fail(source_, where + ": <dynamics damping/friction> must be >= 0");
    }
  }
  return l;
}

void UrdfModelBuilder::Absorb(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link) {
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "' <inertial>";
    if (!(in.mass > 0.0)) Fail(source_, where + ": mass must be > 0, found " + std::to_string(in.mass));
    Eigen::Matrix3d I_I;
    I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Isometry3d T_L_I = T_L_link * ToIsometry(in.origin);
    proto_[b].inertia.push_back(
        {in.mass, T_L_I.translation(), T_L_I.linear() * I_I * T_L_I.linear().transpose()});
  }
  AddShapes(link, b, T_L_link);
  for (const auto& child_joint : link.child_joints) {
    const urdf::Joint& j = *child_joint;
    const urdf::Link* child = nullptr;
    for (const auto& cl : link.child_links) {
      if (cl->name == j.child_link_name) child = cl.get();
    }
    if (child == nullptr) Fail(source_, "joint '" + j.name + "': child link not found");
    const Eigen::Isometry3d T_L_J = T_L_link * ToIsometry(j.parent_to_joint_origin_transform);
    switch (j.type) {
      case urdf::Joint::FIXED:
        Absorb(*child, b, T_L_J);
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        ProtoBody pb;
        pb.name = child->name;
        pb.parent = b;
        pb.T_P_J = T_L_J;
        const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
        if (!(axis.norm() > 1e-9)) Fail(source_, "joint '" + j.name + "': zero <axis>");
        pb.axis_L = axis.normalized();
        pb.joint_name = j.name;
        pb.limits = ReadLimits(j);
        proto_.push_back(std::move(pb));
        const int c = static_cast<int>(proto_.size()) - 1;
        proto_[b].children.push_back(c);
        Absorb(*child, c, Eigen::Isometry3d::Identity());
        break;
      }
      default:
        Fail(source_, "joint '" + j.name + "': only revolute, continuous and fixed joints are "
                      "supported (the trunk is the floating base)");
    }
  }
}

RobotModel UrdfModelBuilder::Build(const urdf::ModelInterface& urdf) {
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) Fail(source_, "URDF has no root link");
  proto_.clear();
  proto_.push_back(ProtoBody{});
  proto_[0].name = root->name;
  Absorb(*root, 0, Eigen::Isometry3d::Identity());

  // Legs: chains of exactly three actuated joints from the trunk.
  struct Chain {
    std::array<int, 3> proto{};
  };
  std::array<int, 4> chain_of_leg{-1, -1, -1, -1};
  std::vector<Chain> chains;
  const char* kLegNames[4] = {"FL", "FR", "RL", "RR"};
  for (int first : proto_[0].children) {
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
    const Eigen::Vector3d p_hip = proto_[c.proto[0]].T_P_J.translation();
    if (p_hip.x() == 0.0 || p_hip.y() == 0.0) {
      Fail(source_, "joint '" + proto_[c.proto[0]].joint_name +
                    "': hip origin must have non-zero x and y to tell front/rear and left/right");
    }
    const int leg = (p_hip.x() > 0.0 ? 0 : 2) + (p_hip.y() > 0.0 ? 0 : 1);
    if (chain_of_leg[leg] >= 0) {
      Fail(source_, std::string("two legs map to ") + kLegNames[leg] + " (joints '" +
                        proto_[chains[chain_of_leg[leg]].proto[0]].joint_name + "' and '" +
                        proto_[c.proto[0]].joint_name + "')");
    }
    chain_of_leg[leg] = static_cast<int>(chains.size());
    chains.push_back(c);
  }
  if (chains.size() != 4) {
    Fail(source_, "expected 4 legs (chains of 3 revolute joints from the trunk '" + root->name +
                      "' ending in a sphere foot), found " + std::to_string(chains.size()));
  }

  RobotModel m;
  m.name_ = urdf.getName();
  m.body_linear_damping_ = ext_.body_linear_damping;
  m.body_angular_damping_ = ext_.body_angular_damping;

  // Reduced bodies in actuated-joint order: trunk, then FL hip/thigh/calf, ...
  std::vector<int> body_of_proto(proto_.size(), -1);
  auto make_body = [&](int p) {
    const ProtoBody& pb = proto_[p];
    BodyData b;
    b.name = pb.name;
    b.parent = pb.parent < 0 ? -1 : body_of_proto[pb.parent];
    b.T_P_J = pb.T_P_J;
    b.axis_L = pb.axis_L;
    b.inertial = CombineInertia(pb.inertia);
    b.shapes = pb.shapes;
    if (!(b.inertial.mass_kg > 0.0)) {
      Fail(source_, "body rooted at link '" + pb.name + "' has no mass (no <inertial> on it or "
                    "on links fixed to it); every moving body needs mass and inertia");
    }
    body_of_proto[p] = static_cast<int>(m.bodies_.size());
    m.bodies_.push_back(std::move(b));
  };
  make_body(0);
  for (int leg = 0; leg < 4; ++leg) {
    const Chain& c = chains[chain_of_leg[leg]];
    LegData& ld = m.legs_[leg];
    ld.name = kLegNames[leg];
    for (int k = 0; k < 3; ++k) {
      make_body(c.proto[k]);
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
    // Foot: the sphere on the last body farthest from its joint axis origin
    // (a knee bumper sphere, if any, sits closer to the knee).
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
      Fail(source_, "leg " + ld.name + " (joint '" + m.joints_[ld.joints[2]].name +
                        "'): no sphere collision on the last link or links fixed to it (the foot)");
    }
  }

  // Home pose.
  m.home_q_.resize(12);
  for (int leg = 0; leg < 4; ++leg) {
    Eigen::Vector3d q(0.0, 0.9, -1.8);
    if (ext_.has_default_home) q = ext_.default_home;
    const auto it = ext_.leg_home.find(m.legs_[leg].name);
    if (it != ext_.leg_home.end()) q = it->second;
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
  for (const auto& [leg_name, q] : ext_.leg_home) {
    (void)q;
    bool known = false;
    for (const auto& l : m.legs_) known = known || l.name == leg_name;
    if (!known) Fail(source_, "<tracer><home_pose leg=\"" + leg_name + "\">: unknown leg (FL, FR, RL, RR)");
  }
  return m;
}

namespace {

std::string ReadFileOrThrow(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path.string() + ": robot model file not found");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string() + ": robot model path is a directory, expected a URDF file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": robot model file cannot be opened");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Rewrites <capsule> geometry into <cylinder> (remembering which) and reads
/// the <tracer> extension. Returns the XML urdfdom should parse.
std::string Preprocess(const std::string& xml, const std::string& source,
                       std::map<CollisionKey, CapsuleSpec>* capsules, TracerExtension* ext) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    std::ostringstream os;
    os << "malformed XML at line " << doc.ErrorRow() << ", column " << doc.ErrorCol() << ": "
       << doc.ErrorDesc();
    Fail(source, os.str());
  }
  TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    Fail(source, "expected a <robot> root element");
  }
  for (TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    int k = 0;
    for (TiXmlElement* col = link->FirstChildElement("collision"); col;
         col = col->NextSiblingElement("collision"), ++k) {
      TiXmlElement* geom = col->FirstChildElement("geometry");
      if (geom == nullptr) continue;
      TiXmlElement* cap = geom->FirstChildElement("capsule");
      if (cap == nullptr) continue;
      CapsuleSpec spec;
      if (!ReadDoubleAttribute(cap, "radius", &spec.radius_m) ||
          !ReadDoubleAttribute(cap, "length", &spec.length_m)) {
        Fail(source, std::string("link '") + (name ? name : "?") +
                         "': <capsule> needs numeric radius and length attributes");
      }
      (*capsules)[{name ? name : "", k}] = spec;
      cap->SetValue("cylinder");  // same attributes; urdfdom accepts it
    }
  }
  if (TiXmlElement* tr = robot->FirstChildElement("tracer")) {
    for (TiXmlElement* hp = tr->FirstChildElement("home_pose"); hp;
         hp = hp->NextSiblingElement("home_pose")) {
      Eigen::Vector3d q;
      if (!ReadVector3Attribute(hp, "q_leg_rad", &q)) {
        Fail(source, "<tracer><home_pose>: q_leg_rad must hold three numbers (hip thigh calf, rad)");
      }
      if (const char* leg = hp->Attribute("leg")) {
        ext->leg_home[leg] = q;
      } else {
        ext->has_default_home = true;
        ext->default_home = q;
      }
    }
    if (TiXmlElement* bd = tr->FirstChildElement("body_damping")) {
      if ((bd->Attribute("linear") && !ReadDoubleAttribute(bd, "linear", &ext->body_linear_damping)) ||
          (bd->Attribute("angular") && !ReadDoubleAttribute(bd, "angular", &ext->body_angular_damping)) ||
          ext->body_linear_damping < 0.0 || ext->body_angular_damping < 0.0) {
        Fail(source, "<tracer><body_damping>: linear and angular must be numbers >= 0");
      }
    }
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace

RobotModel RobotModel::FromUrdfString(const std::string& urdf_xml, const std::string& source_name) {
  std::map<CollisionKey, CapsuleSpec> capsules;
  TracerExtension ext;
  const std::string xml = Preprocess(urdf_xml, source_name, &capsules, &ext);

  urdf::ModelInterfaceSharedPtr parsed;
  std::string urdf_messages;
  {
    std::lock_guard<std::mutex> lock(UrdfParseMutex());
    CapturingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      console_bridge::useOutputHandler(previous);
      Fail(source_name, std::string("invalid URDF: ") + e.what());
    }
    console_bridge::useOutputHandler(previous);
    urdf_messages = handler.messages();
  }
  if (!parsed) {
    Fail(source_name, "invalid URDF" + (urdf_messages.empty() ? std::string() : ": " + urdf_messages));
  }
  UrdfModelBuilder builder(source_name, std::move(capsules), std::move(ext));
  RobotModel m = builder.Build(*parsed);
  m.Finalize(source_name);
  return m;
}

RobotModel RobotModel::FromUrdfFile(const std::filesystem::path& path) {
  const std::string text = ReadFileOrThrow(path);
  RobotModel m = FromUrdfString(text, path.string());
  m.source_path_ = path;
  return m;
}

}  // namespace tracer

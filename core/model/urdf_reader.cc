// URDF -> RobotModel. urdfdom does the URDF semantics (link/joint graph,
// attribute parsing); TinyXML (which urdfdom itself is built on) handles what
// urdfdom does not know or does not keep: <capsule> geometry, our <tracer>
// extension element, material colours in full precision, and clear messages
// for actuated joints without limits.
//
// Vendor files are accepted as exported: links with mass 0 or without
// <inertial> on fixed joints become massless frames of their parent body,
// mesh visuals are kept for viewers, mesh collisions are left out of the
// physics (with a warning), and unknown elements and attributes (<gazebo>,
// <transmission>, dont_collapse, ...) are ignored, as urdfdom ignores them.
// docs/robot_urdf.md is the user's page for all of this.

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include <Eigen/Eigenvalues>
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
// When the parse succeeds, the captured warnings become model warnings.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_.push_back(text);
  }
  const std::vector<std::string>& messages() const { return messages_; }
  std::string Joined() const {
    std::string s;
    for (const auto& m : messages_) s += (s.empty() ? "" : "; ") + m;
    return s;
  }

 private:
  std::vector<std::string> messages_;
};

std::mutex& UrdfParseMutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

/// Numbers in messages: 6 significant digits, C locale.
std::string Num(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(6);
  os << v;
  return os.str();
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v[0]) + " " + Num(v[1]) + " " + Num(v[2]); }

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

template <int N>
bool ReadVectorAttribute(const TiXmlElement* e, const char* name, Eigen::Matrix<double, N, 1>* out) {
  const char* s = e->Attribute(name);
  if (s == nullptr) return false;
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    is >> v[i];
    if (is.fail() || !std::isfinite(v[i])) return false;
  }
  is >> std::ws;
  if (!is.eof()) return false;
  *out = v;
  return true;
}

bool ReadVector3Attribute(const TiXmlElement* e, const char* name, Eigen::Vector3d* out) {
  return ReadVectorAttribute<3>(e, name, out);
}

/// Key of one <collision> or <visual> element: (link name, kind, index among
/// the link's elements of that kind). urdfdom keeps document order.
enum GeometryKind : int { kCollision = 0, kVisual = 1 };
using GeometryKey = std::tuple<std::string, int, int>;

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

/// What the TinyXML pass learns for the builder.
struct PreprocessResult {
  std::map<GeometryKey, CapsuleSpec> capsules;  // collisions and visuals
  std::map<GeometryKey, Eigen::Vector4d> visual_rgba;  // visuals whose material has a colour
  TracerExtension ext;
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

const char* JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

}  // namespace

/// Builds a RobotModel from a parsed urdfdom model (friend of RobotModel).
class UrdfModelBuilder {
 public:
  UrdfModelBuilder(std::string source, PreprocessResult pre)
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
    std::vector<InertialPiece> inertia;
    std::vector<CollisionShape> shapes;
    std::vector<VisualGeometry> visuals;
    std::vector<LinkFrame> links;
    std::vector<std::string> mesh_collision_links;  // links whose mesh collisions were dropped
    std::vector<int> children;  // proto-body indices
  };

  /// Adds `link` (posed at T_L_link in body `b`) and everything fixed to it.
  void Absorb(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddInertial(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddShapes(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  void AddVisuals(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link);
  JointLimits ReadLimits(const urdf::Joint& joint) const;
  /// Every body moved by a joint (and the trunk) needs mass > 0.
  void CheckBodyMasses() const;
  void Warn(const std::string& what) { warnings_.push_back(source_ + ": " + what); }

  std::string source_;
  PreprocessResult pre_;
  std::vector<ProtoBody> proto_;
  std::vector<std::string> warnings_;
};

void UrdfModelBuilder::AddInertial(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link) {
  LinkFrame frame;
  frame.name = link.name;
  frame.T_L_F = T_L_link;
  frame.has_inertial = link.inertial != nullptr;
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "' <inertial>";
    if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) {
      Fail(source_, where + " <mass>: mass must be >= 0 (0 for a massless frame), found " + Num(in.mass));
    }
    Eigen::Matrix3d I_I;
    I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I_I.allFinite()) Fail(source_, where + " <inertia>: values must be finite");
    frame.mass_kg = in.mass;
    if (in.mass == 0.0) {
      // A massless frame (IMU, radar, camera): contributes nothing.
      if (!I_I.isZero(0.0)) {
        Warn(where + ": mass 0 with a non-zero <inertia>; the link is a massless frame and its "
                     "inertia is ignored");
      }
    } else {
      // A part of a rigid body: positive semi-definite (a point mass or a thin
      // rod has zero moments) and the triangle inequality of a real mass
      // distribution. The body as a whole must be positive definite
      // (RobotModel::Finalize).
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I_I);
      const Eigen::Vector3d d = es.eigenvalues();
      const double scale = d.cwiseAbs().maxCoeff();
      const std::string moments = where + " <inertia>: principal moments (" + Vec(d) + ") kg m^2 ";
      if (d.minCoeff() < -1e-6 * scale) {
        Fail(source_, moments + "are not all >= 0 (an inertia tensor must be positive "
                                "semi-definite; check the signs of ixy, ixz, iyz)");
      }
      const double tol = 1e-6 * scale;
      if (d[0] > d[1] + d[2] + tol || d[1] > d[0] + d[2] + tol || d[2] > d[0] + d[1] + tol) {
        Fail(source_, moments + "violate the triangle inequality (each must be <= the sum of the "
                                "other two; no real mass distribution has them)");
      }
      const Eigen::Isometry3d T_L_I = T_L_link * ToIsometry(in.origin);
      proto_[b].inertia.push_back(
          {in.mass, T_L_I.translation(), T_L_I.linear() * I_I * T_L_I.linear().transpose()});
    }
  }
  proto_[b].links.push_back(std::move(frame));
}

void UrdfModelBuilder::AddShapes(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link) {
  std::vector<std::pair<int, std::string>> meshes;  // (index, filename)
  int primitives = 0;
  for (std::size_t k = 0; k < link.collision_array.size(); ++k) {
    const auto& col = link.collision_array[k];
    if (!col || !col->geometry) continue;
    CollisionShape s;
    s.source_link = link.name;
    s.T_L_S = T_L_link * ToIsometry(col->origin);
    const std::string where = "link '" + link.name + "' <collision> " + std::to_string(k) + " <geometry>";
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
        const auto cap = pre_.capsules.find({link.name, kCollision, static_cast<int>(k)});
        s.type = cap != pre_.capsules.end() ? CollisionShape::Type::kCapsule
                                            : CollisionShape::Type::kCylinder;
        s.radius_m = g.radius;
        s.length_m = g.length;
        if (!(s.radius_m > 0.0) || !(s.length_m >= 0.0) ||
            (s.type == CollisionShape::Type::kCylinder && !(s.length_m > 0.0))) {
          Fail(source_, where + ": radius must be > 0 and length > 0 (capsule: >= 0)");
        }
        break;
      }
      case urdf::Geometry::MESH: {
        // The physics uses primitives only (sphere feet, cheap exact contacts).
        const auto& g = static_cast<const urdf::Mesh&>(*col->geometry);
        meshes.emplace_back(static_cast<int>(k), g.filename);
        continue;
      }
    }
    ++primitives;
    proto_[b].shapes.push_back(s);
  }
  for (const auto& [k, file] : meshes) {
    Warn("link '" + link.name + "' <collision> " + std::to_string(k) + ": mesh '" + file +
         "' is not used by the physics (only box, sphere, cylinder and capsule collisions are); " +
         (primitives > 0 ? "the link's " + std::to_string(primitives) + " primitive collision(s) are used"
                         : std::string("the link has no collision shape in the simulation")));
  }
  if (!meshes.empty()) proto_[b].mesh_collision_links.push_back(link.name);
}

void UrdfModelBuilder::AddVisuals(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link) {
  for (std::size_t k = 0; k < link.visual_array.size(); ++k) {
    const auto& vis = link.visual_array[k];
    if (!vis || !vis->geometry) continue;
    VisualGeometry v;
    v.source_link = link.name;
    v.name = vis->name;
    v.T_L_V = T_L_link * ToIsometry(vis->origin);
    switch (vis->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& g = static_cast<const urdf::Box&>(*vis->geometry);
        v.type = VisualGeometry::Type::kBox;
        v.box_size_m = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z);
        break;
      }
      case urdf::Geometry::SPHERE:
        v.type = VisualGeometry::Type::kSphere;
        v.radius_m = static_cast<const urdf::Sphere&>(*vis->geometry).radius;
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*vis->geometry);
        const bool capsule = pre_.capsules.count({link.name, kVisual, static_cast<int>(k)}) > 0;
        v.type = capsule ? VisualGeometry::Type::kCapsule : VisualGeometry::Type::kCylinder;
        v.radius_m = g.radius;
        v.length_m = g.length;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& g = static_cast<const urdf::Mesh&>(*vis->geometry);
        v.type = VisualGeometry::Type::kMesh;
        v.mesh_uri = g.filename;
        v.mesh_scale = Eigen::Vector3d(g.scale.x, g.scale.y, g.scale.z);
        break;
      }
    }
    v.material_name = vis->material_name;
    if (vis->material) v.texture_uri = vis->material->texture_filename;
    const auto rgba = pre_.visual_rgba.find({link.name, kVisual, static_cast<int>(k)});
    if (rgba != pre_.visual_rgba.end()) {
      v.has_rgba = true;
      v.rgba = rgba->second;
    }
    proto_[b].visuals.push_back(std::move(v));
  }
}

JointLimits UrdfModelBuilder::ReadLimits(const urdf::Joint& joint) const {
  JointLimits l;
  const std::string where = "joint '" + joint.name + "' <limit>";
  if (!joint.limits) {
    // Normally caught by Preprocess with the same words.
    Fail(source_, where + ": missing; actuated joints need <limit effort=\"..\" velocity=\"..\"/> "
                          "(revolute joints also lower=\"..\" upper=\"..\"); the simulator clips "
                          "torque and speed to them");
  }
  l.effort_Nm = joint.limits->effort;
  l.velocity_radps = joint.limits->velocity;
  if (!(l.effort_Nm > 0.0)) Fail(source_, where + ": effort must be > 0, found " + Num(l.effort_Nm));
  if (!(l.velocity_radps > 0.0)) {
    Fail(source_, where + ": velocity must be > 0, found " + Num(l.velocity_radps));
  }
  l.has_position_limits = joint.type == urdf::Joint::REVOLUTE;
  if (l.has_position_limits) {
    l.lower_rad = joint.limits->lower;
    l.upper_rad = joint.limits->upper;
    if (!(l.lower_rad < l.upper_rad)) {
      Fail(source_, where + ": lower must be < upper, found lower=" + std::to_string(l.lower_rad) +
                        " upper=" + std::to_string(l.upper_rad) + " (both default to 0 when absent)");
    }
  } else {
    l.lower_rad = -std::numeric_limits<double>::infinity();
    l.upper_rad = std::numeric_limits<double>::infinity();
  }
  if (joint.dynamics) {
    l.damping_Nmsprad = joint.dynamics->damping;
    l.friction_Nm = joint.dynamics->friction;
    if (!(l.damping_Nmsprad >= 0.0) || !(l.friction_Nm >= 0.0)) {
      Fail(source_, "joint '" + joint.name + "' <dynamics>: damping and friction must be >= 0");
    }
  }
  return l;
}

void UrdfModelBuilder::Absorb(const urdf::Link& link, int b, const Eigen::Isometry3d& T_L_link) {
  AddInertial(link, b, T_L_link);
  AddShapes(link, b, T_L_link);
  AddVisuals(link, b, T_L_link);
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
        // Merged whatever its attributes say (Gazebo's dont_collapse included):
        // the child is kept as a frame of this body.
        Absorb(*child, b, T_L_J);
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        ProtoBody pb;
        pb.name = child->name;
        pb.parent = b;
        pb.T_P_J = T_L_J;
        const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
        if (!(axis.norm() > 1e-9)) Fail(source_, "joint '" + j.name + "' <axis>: zero axis");
        pb.axis_L = axis.normalized();
        pb.joint_name = j.name;
        pb.joint_type = JointTypeName(j.type);
        pb.limits = ReadLimits(j);
        proto_.push_back(std::move(pb));
        const int c = static_cast<int>(proto_.size()) - 1;
        proto_[b].children.push_back(c);
        Absorb(*child, c, Eigen::Isometry3d::Identity());
        break;
      }
      default:
        Fail(source_, "joint '" + j.name + "' type=\"" + JointTypeName(j.type) +
                          "\": only revolute, continuous and fixed joints are supported (the "
                          "trunk is the floating base)");
    }
  }
}

void UrdfModelBuilder::CheckBodyMasses() const {
  for (std::size_t p = 0; p < proto_.size(); ++p) {
    const ProtoBody& pb = proto_[p];
    double mass = 0.0;
    for (const auto& piece : pb.inertia) mass += piece.mass_kg;
    if (mass > 0.0) continue;
    std::string parts;
    for (const LinkFrame& f : pb.links) {
      parts += (parts.empty() ? "" : ", ") + ("'" + f.name + "'") +
               (f.has_inertial ? " (mass 0)" : " (no <inertial>)");
    }
    const std::string body =
        p == 0 ? std::string("the trunk (floating base)")
               : "a moving body (joint '" + pb.joint_name + "', " + pb.joint_type + ")";
    Fail(source_, "link '" + pb.name + "' <inertial>: no mass on " + body +
                      ": the link and the links fixed to it have a total mass of 0 kg [" + parts +
                      "]; massless links are accepted only when fixed to a body that has mass");
  }
}

RobotModel UrdfModelBuilder::Build(const urdf::ModelInterface& urdf) {
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) Fail(source_, "URDF has no root link");
  proto_.clear();
  warnings_.clear();
  proto_.push_back(ProtoBody{});
  proto_[0].name = root->name;
  Absorb(*root, 0, Eigen::Isometry3d::Identity());
  CheckBodyMasses();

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
                    "' <origin>: hip origin must have non-zero x and y to tell front/rear and "
                    "left/right");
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
    std::string found, missing;
    for (int leg = 0; leg < 4; ++leg) {
      if (chain_of_leg[leg] >= 0) {
        found += (found.empty() ? "" : ", ") + std::string(kLegNames[leg]) + " (joint '" +
                 proto_[chains[chain_of_leg[leg]].proto[0]].joint_name + "')";
      } else {
        missing += (missing.empty() ? "" : ", ") + std::string(kLegNames[leg]);
      }
    }
    Fail(source_, "link '" + root->name + "' (trunk): expected 4 legs (chains of 3 revolute or "
                      "continuous joints from the trunk, each ending in a body with a sphere "
                      "collision, the foot), found " + std::to_string(chains.size()) +
                      (found.empty() ? std::string() : ": " + found) + "; missing " + missing);
  }

  RobotModel m;
  m.name_ = urdf.getName();
  m.body_linear_damping_ = pre_.ext.body_linear_damping;
  m.body_angular_damping_ = pre_.ext.body_angular_damping;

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
    b.visuals = pb.visuals;
    b.links = pb.links;
    body_of_proto[p] = static_cast<int>(m.bodies_.size());
    m.bodies_.push_back(std::move(b));
  };
  make_body(0);
  if (m.bodies_[0].shapes.empty()) {
    Warn("link '" + root->name + "' (trunk): no box, sphere, cylinder or capsule collision on the "
         "trunk or the links fixed to it, so the simulator cannot see the trunk touch the ground "
         "(falls are then detected from trunk height and tilt only); add a <box> collision");
  }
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

  // Home pose.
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
  m.warnings_ = warnings_;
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

/// <material> colour: <color rgba="r g b a"/> with four numbers in [0, 1]
/// (what urdfdom accepts), else none.
std::optional<Eigen::Vector4d> MaterialRgba(const TiXmlElement* material) {
  const TiXmlElement* c = material->FirstChildElement("color");
  Eigen::Vector4d rgba;
  if (c == nullptr || !ReadVectorAttribute<4>(c, "rgba", &rgba)) return std::nullopt;
  if (rgba.minCoeff() < 0.0 || rgba.maxCoeff() > 1.0) return std::nullopt;
  return rgba;
}

/// Whether urdfdom would keep an inline <material> (a colour or a texture).
bool MaterialDefined(const TiXmlElement* material) {
  const TiXmlElement* t = material->FirstChildElement("texture");
  return MaterialRgba(material).has_value() || (t != nullptr && t->Attribute("filename") != nullptr);
}

/// Actuated joints need <limit effort velocity>. urdfdom refuses a revolute
/// joint without <limit> in its own words and accepts a continuous one; both
/// get the same message here, naming the joint.
void CheckJointLimits(TiXmlElement* robot, const std::string& source) {
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* type = j->Attribute("type");
    if (type == nullptr) continue;  // urdfdom reports it
    const std::string t = type;
    if (t != "revolute" && t != "continuous") continue;
    const char* name = j->Attribute("name");
    const std::string where = std::string("joint '") + (name ? name : "?") + "' <limit>";
    const TiXmlElement* lim = j->FirstChildElement("limit");
    if (lim == nullptr) {
      Fail(source, where + ": missing; actuated joints need <limit effort=\"..\" velocity=\"..\"/> "
                           "(revolute joints also lower=\"..\" upper=\"..\"); the simulator clips "
                           "torque and speed to them");
    }
    for (const char* attr : {"effort", "velocity"}) {
      if (lim->Attribute(attr) == nullptr) {
        Fail(source, where + ": " + attr + " missing; actuated joints need <limit effort=\"..\" "
                             "velocity=\"..\"/> (torque limit in N m, speed limit in rad/s)");
      }
    }
  }
}

/// Rewrites <capsule> geometry into <cylinder> (remembering which), reads
/// material colours, checks the limits of actuated joints and reads the
/// <tracer> extension. Returns the XML urdfdom should parse.
std::string Preprocess(const std::string& xml, const std::string& source, PreprocessResult* out) {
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
  // Materials, resolved the way urdfdom resolves them: a robot-level
  // <material> of that name wins; otherwise a defined inline material is
  // used and becomes known by its name to the links that follow.
  std::map<std::string, std::optional<Eigen::Vector4d>> materials;
  for (TiXmlElement* mat = robot->FirstChildElement("material"); mat;
       mat = mat->NextSiblingElement("material")) {
    if (const char* n = mat->Attribute("name")) materials.emplace(n, MaterialRgba(mat));
  }
  for (TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    const std::string link_name = name ? name : "";
    for (int kind : {kCollision, kVisual}) {
      const char* tag = kind == kCollision ? "collision" : "visual";
      int k = 0;
      for (TiXmlElement* el = link->FirstChildElement(tag); el; el = el->NextSiblingElement(tag), ++k) {
        if (kind == kVisual) {
          if (TiXmlElement* mat = el->FirstChildElement("material")) {
            if (const char* mn = mat->Attribute("name")) {
              auto it = materials.find(mn);
              if (it == materials.end() && MaterialDefined(mat)) {
                it = materials.emplace(mn, MaterialRgba(mat)).first;
              }
              if (it != materials.end() && it->second) {
                out->visual_rgba[{link_name, kind, k}] = *it->second;
              }
            }
          }
        }
        TiXmlElement* geom = el->FirstChildElement("geometry");
        if (geom == nullptr) continue;
        TiXmlElement* cap = geom->FirstChildElement("capsule");
        if (cap == nullptr) continue;
        CapsuleSpec spec;
        if (!ReadDoubleAttribute(cap, "radius", &spec.radius_m) ||
            !ReadDoubleAttribute(cap, "length", &spec.length_m)) {
          Fail(source, "link '" + (name ? link_name : std::string("?")) + "' <" + tag + "> " +
                           std::to_string(k) + ": <capsule> needs numeric radius and length attributes");
        }
        out->capsules[{link_name, kind, k}] = spec;
        cap->SetValue("cylinder");  // same attributes; urdfdom accepts it
      }
    }
  }
  CheckJointLimits(robot, source);
  TracerExtension* ext = &out->ext;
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
  PreprocessResult pre;
  const std::string xml = Preprocess(urdf_xml, source_name, &pre);

  urdf::ModelInterfaceSharedPtr parsed;
  std::vector<std::string> urdf_messages;
  std::string urdf_joined;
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
    urdf_joined = handler.Joined();
  }
  if (!parsed) {
    Fail(source_name, "invalid URDF" + (urdf_joined.empty() ? std::string() : ": " + urdf_joined));
  }
  UrdfModelBuilder builder(source_name, std::move(pre));
  RobotModel m = builder.Build(*parsed);
  for (const auto& msg : urdf_messages) m.warnings_.push_back(source_name + ": urdfdom: " + msg);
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

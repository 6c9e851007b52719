// The first stage of UrdfModelBuilder (see urdf_model_builder.h): the URDF
// link tree as bodies. A link on a fixed joint becomes a frame of its
// parent's body and adds its mass, shapes and visuals to it; a revolute or
// continuous joint starts a new body. What the physics cannot use or must
// not accept is caught here, per link, with the link's name.

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/model/urdf_messages.h"
#include "core/model/urdf_model_builder.h"

namespace tracer {

using urdf_internal::Fail;
using urdf_internal::kCollision;
using urdf_internal::kVisual;
using urdf_internal::Num;
using urdf_internal::Vec;

namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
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

void UrdfModelBuilder::ReadBodyTree(const urdf::ModelInterface& urdf) {
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) Fail(source_, "URDF has no root link");
  proto_.clear();
  warnings_.clear();
  proto_.push_back(ProtoBody{});
  proto_[0].name = root->name;
  Absorb(*root, 0, Eigen::Isometry3d::Identity());
  CheckBodyMasses();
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

}  // namespace tracer

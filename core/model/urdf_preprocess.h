#pragma once
// Internal to core/model (the URDF reader's files): the TinyXML pass that
// runs before urdfdom parses the file. It reads what urdfdom does not know
// or does not keep (<capsule> geometry, our <tracer> extension, material
// colours in full precision) and checks the limits of actuated joints, so
// that their messages name the joint.

#include <map>
#include <string>
#include <tuple>

#include <Eigen/Core>

namespace tracer::urdf_internal {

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

/// Limits of the URDFs the reader accepts, checked before any parsing (a
/// quadruped has about 20 links and an XML depth of 6): beyond them the
/// file is refused with InputError instead of exhausting the stack.
inline constexpr int kMaxUrdfDepth = 64;
inline constexpr int kMaxUrdfLinks = 1000;

/// Rewrites <capsule> geometry into <cylinder> (remembering which), reads
/// material colours, checks the limits of actuated joints and reads the
/// <tracer> extension. Returns the XML urdfdom should parse; throws
/// InputError naming `source` on what it refuses.
std::string Preprocess(const std::string& xml, const std::string& source, PreprocessResult* out);

}  // namespace tracer::urdf_internal

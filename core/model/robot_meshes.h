#pragma once
// The mesh files a robot's URDF names (`<mesh filename="...">`). The
// physics never reads them; the replay page embeds them to draw the robot
// as its maker modelled it. Because that page is meant to be shared, a
// mesh reference may only reach files of the robot's own package folders:
//
// - "meshes/trunk.dae" (relative): under the URDF's folder;
// - "package://<pkg>/<path>": <path> under the URDF's folder, or under a
//   folder named <pkg> that contains the URDF (the usual
//   <pkg>/urdf/robot.urdf layout);
// - an absolute path or file:// URI: only inside one of those folders;
// - other schemes (http://...): not resolved (the page draws the link's
//   collision shapes).
//
// A reference that leaves its folder (an absolute path elsewhere, "..",
// a symbolic link pointing out) is an error, as is a mesh that is not a
// regular file or exceeds the size caps. A reference that resolves to no
// file is allowed and reported as not found. The resolved files are part of
// the experiment's input identity like the URDF (core/experiment/spec.h).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tracer {

/// Size cap of one mesh file, and of all of a robot's meshes together.
inline constexpr std::uintmax_t kMaxMeshFileBytes = 16ull << 20;
inline constexpr std::uintmax_t kMaxMeshTotalBytes = 64ull << 20;

struct MeshReference {
  std::string uri;             ///< the filename attribute exactly as written
  std::filesystem::path file;  ///< where it resolved; empty: no such file (not embedded)
};

/// Every distinct mesh reference of `urdf_text` (read from `urdf_file`),
/// in document order. Throws InputError "<urdf_file>: mesh '<uri>': <why>"
/// for a reference outside the robot's package folders, a mesh that is not
/// a regular file or is above kMaxMeshFileBytes, and for meshes above
/// kMaxMeshTotalBytes together.
std::vector<MeshReference> ResolveMeshReferences(const std::string& urdf_text,
                                                 const std::filesystem::path& urdf_file);

}  // namespace tracer

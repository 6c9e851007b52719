#include "core/model/robot_meshes.h"

#include <optional>
#include <regex>
#include <set>
#include <system_error>

#include "core/common/error.h"
#include "core/common/input_file.h"

namespace tracer {

namespace fs = std::filesystem;

namespace {

// A folder a reference may resolve inside, and the file it names there.
struct Candidate {
  fs::path root, file;
};

fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? p.lexically_normal() : c;
}

bool Inside(const fs::path& file, const fs::path& root) {
  const fs::path rel = Canonical(file).lexically_relative(Canonical(root));
  return !rel.empty() && *rel.begin() != "..";
}

// The folders named `package` that contain the URDF, innermost first.
std::vector<fs::path> PackageFolders(const fs::path& urdf_dir, const std::string& package) {
  std::vector<fs::path> out;
  for (fs::path up = Canonical(urdf_dir); !up.empty() && up != up.parent_path(); up = up.parent_path())
    if (up.filename() == package) out.push_back(up);
  return out;
}

}  // namespace

std::vector<MeshReference> ResolveMeshReferences(const std::string& urdf, const fs::path& urdf_file) {
  const std::string source = urdf_file.string();
  const fs::path dir = urdf_file.parent_path().empty() ? fs::path(".") : urdf_file.parent_path();
  auto fail = [&](const std::string& uri, const std::string& why) -> void {
    throw InputError(source + ": mesh '" + uri + "': " + why);
  };
  // Every folder a package:// reference of this URDF may use, for absolute paths.
  const std::regex mesh(R"re(<mesh[^>]*filename\s*=\s*"([^"]*)")re");
  std::vector<std::string> uris;
  std::set<std::string> seen;
  std::vector<fs::path> package_roots = {Canonical(dir)};
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), mesh); it != std::sregex_iterator(); ++it) {
    const std::string uri = (*it)[1];
    if (!seen.insert(uri).second) continue;
    uris.push_back(uri);
    if (uri.rfind("package://", 0) == 0) {
      const std::string rest = uri.substr(10);
      for (const fs::path& p : PackageFolders(dir, rest.substr(0, rest.find('/')))) package_roots.push_back(p);
    }
  }

  std::vector<MeshReference> out;
  std::uintmax_t total = 0;
  for (const std::string& uri : uris) {
    std::vector<Candidate> candidates;
    if (uri.rfind("package://", 0) == 0) {
      const std::string rest = uri.substr(10);
      const std::size_t slash = rest.find('/');
      if (slash == std::string::npos || slash == 0) fail(uri, "expected package://<package>/<path>");
      const fs::path path = rest.substr(slash + 1);
      if (path.is_absolute()) fail(uri, "expected a path relative to the package");
      candidates.push_back({dir, dir / path});
      for (const fs::path& p : PackageFolders(dir, rest.substr(0, slash))) candidates.push_back({p, p / path});
    } else if (uri.rfind("file://", 0) == 0 || fs::path(uri).is_absolute()) {
      const fs::path path = uri.rfind("file://", 0) == 0 ? fs::path(uri.substr(7)) : fs::path(uri);
      std::optional<fs::path> root;
      for (const fs::path& r : package_roots)
        if (Inside(path, r)) root = r;
      if (!root) fail(uri, "an absolute path outside the robot's package folders (" + Canonical(dir).string() + ")");
      candidates.push_back({*root, path});
    } else if (uri.find("://") != std::string::npos) {
      out.push_back({uri, {}});  // another scheme: not resolved here
      continue;
    } else {
      candidates.push_back({dir, dir / uri});
    }
    MeshReference ref{uri, {}};
    for (const Candidate& c : candidates) {
      // Leaving the folder ("..", a link pointing out) is refused whether
      // or not the target exists: the reference itself is the problem.
      if (!Inside(c.file, c.root)) fail(uri, "resolves to " + Canonical(c.file).string() + ", outside " + Canonical(c.root).string());
      std::error_code ec;
      if (!fs::exists(fs::symlink_status(c.file, ec))) continue;
      if (const std::string problem = InputFileProblem(c.file, kMaxMeshFileBytes); !problem.empty())
        fail(uri, c.file.string() + ": " + problem);
      total += fs::file_size(c.file, ec);
      if (total > kMaxMeshTotalBytes)
        fail(uri, "the robot's meshes together exceed the " + std::to_string(kMaxMeshTotalBytes >> 20) + " MiB cap");
      ref.file = c.file;
      break;
    }
    out.push_back(ref);
  }
  return out;
}

}  // namespace tracer

#include "core/common/search_path.h"

#include <cstdlib>
#include <sstream>
#include <string>

namespace tracer {

namespace fs = std::filesystem;

std::vector<fs::path> PathsFromEnvironment(const char* variable) {
  std::vector<fs::path> path;
  if (const char* env = std::getenv(variable)) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) path.emplace_back(item);
  }
  return path;
}

std::optional<fs::path> InstalledFolder(const fs::path& relative) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const fs::path folder = exe.parent_path().parent_path() / relative;
  if (!fs::is_directory(folder, ec)) return std::nullopt;
  return folder;
}

}  // namespace tracer

#pragma once
// What the replay tests share: a file's bytes, and the chromium they drive
// (Debian's, found on PATH).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tracer::testing {

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The chromium on PATH, or "" when there is none.
inline std::string FindChromium() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::filesystem::path p = std::filesystem::path(d) / "chromium";
    if (!d.empty() && std::filesystem::exists(p)) return p.string();
  }
  return "";
}

}  // namespace tracer::testing

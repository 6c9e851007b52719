#include "plugins/execution/nmpc/ldlt_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/common/check.h"
#include "core/common/error.h"

#ifndef TRACER_NMPC_LDLT_LIBRARY_PATH
#define TRACER_NMPC_LDLT_LIBRARY_PATH ""
#endif

namespace tracer::nmpc {
namespace {

constexpr const char* kLibraryName = "libtracer_nmpc_ldlt.so";
constexpr const char* kIpoptPardisoName = "libpardiso.so";  // the name Ipopt 3.11 dlopen()s

std::string& LoadedPath() {
  static std::string path;
  return path;
}

std::vector<std::string> Candidates(const std::string& path) {
  std::vector<std::string> c;
  if (!path.empty()) return {path};
  if (const char* env = std::getenv("TRACER_NMPC_LDLT_LIBRARY"); env != nullptr && *env != '\0') c.push_back(env);
  if (*TRACER_NMPC_LDLT_LIBRARY_PATH != '\0') c.push_back(TRACER_NMPC_LDLT_LIBRARY_PATH);
  // Next to the object holding this code (the plugin or an executable),
  // in its ../lib, and next to libtracer_core (where an install puts the
  // project's libraries).
  const auto near = [&](const void* address, bool sibling_lib) {
    Dl_info info{};
    if (dladdr(address, &info) == 0 || info.dli_fname == nullptr) return;
    const std::filesystem::path dir = std::filesystem::path(info.dli_fname).parent_path();
    c.push_back((dir / kLibraryName).string());
    if (sibling_lib) c.push_back((dir / ".." / "lib" / kLibraryName).string());
  };
  near(reinterpret_cast<const void*>(&LoadLdltLibrary), true);
  near(reinterpret_cast<const void*>(&tracer::detail::ThrowInvariant), false);
  return c;
}

}  // namespace

void LoadLdltLibrary(const std::string& path) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  if (!LoadedPath().empty()) return;
  // Ipopt 3.11 always dlopen()s the bare name "libpardiso.so" when
  // linear_solver = pardiso. Our library carries that SONAME, and glibc
  // resolves a bare name to an already-loaded object with a matching
  // SONAME: loading ours by absolute path first is what redirects Ipopt.
  std::string tried;
  for (const std::string& candidate : Candidates(path)) {
    if (!std::filesystem::exists(candidate)) {
      tried += "\n  " + candidate + ": no such file";
      continue;
    }
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept for the process lifetime
    if (handle == nullptr) {
      tried += "\n  " + candidate + ": " + dlerror();
      continue;
    }
    void* by_soname = dlopen(kIpoptPardisoName, RTLD_NOW | RTLD_NOLOAD);
    if (by_soname != handle) {
      tried += "\n  " + candidate + ": loaded, but \"" + kIpoptPardisoName +
               "\" resolves to another library (a Pardiso installed on this machine?)";
      if (by_soname != nullptr) dlclose(by_soname);
      dlclose(handle);
      continue;
    }
    dlclose(by_soname);  // drops the extra reference only
    if (dlsym(handle, "pardiso") == nullptr || dlsym(handle, "pardisoinit") == nullptr) {
      tried += "\n  " + candidate + ": no pardiso/pardisoinit symbols";
      dlclose(handle);
      continue;
    }
    LoadedPath() = candidate;
    return;
  }
  throw InputError("nmpc: cannot load the LDL^T linear solver " + std::string(kLibraryName) +
                   " (set linear_solver = \"mumps\" to run without it); tried:" + tried);
}

const std::string& LoadedLdltLibrary() { return LoadedPath(); }

}  // namespace tracer::nmpc

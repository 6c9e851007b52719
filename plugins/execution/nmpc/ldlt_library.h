#pragma once
// Makes Ipopt's `linear_solver pardiso` resolve to this plugin's LDLᵀ
// library (libtracer_nmpc_ldlt.so, see pardiso_ldlt.cc). Ipopt 3.11 loads a
// Pardiso-API library at run time by dlopen("libpardiso.so"); our library's
// SONAME is libpardiso.so, so once it is loaded by absolute path that bare
// name resolves to it.

#include <string>

namespace tracer::nmpc {

/// Loads the library once per process. Search order: `path` if not empty,
/// $TRACER_NMPC_LDLT_LIBRARY, the build tree's copy, then next to the
/// object holding this code and in its ../lib, then next to
/// libtracer_core. Throws InputError naming
/// every path tried when none loads (also when another library already
/// answers to "libpardiso.so").
void LoadLdltLibrary(const std::string& path);

/// Path of the loaded library ("" before LoadLdltLibrary succeeded).
const std::string& LoadedLdltLibrary();

}  // namespace tracer::nmpc

#pragma once
// Internal to core/model (the URDF reader's files): how the reader words its
// errors, so that every message names the file first and prints numbers alike.

#include <locale>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "core/common/error.h"

namespace tracer::urdf_internal {

[[noreturn]] inline void Fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

/// Numbers in messages: 6 significant digits, C locale.
inline std::string Num(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(6);
  os << v;
  return os.str();
}

inline std::string Vec(const Eigen::Vector3d& v) { return Num(v[0]) + " " + Num(v[1]) + " " + Num(v[2]); }

}  // namespace tracer::urdf_internal

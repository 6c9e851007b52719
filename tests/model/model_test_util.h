#pragma once
// Shared by the robot-model and URDF-reader tests: the shipped robot files,
// reading a fixture, editing it in one place, and the message of the
// InputError a call throws.

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace tracer::testing {

inline const std::string kGo2 = std::string(TRACER_SOURCE_DIR) + "/experiments/robots/go2.urdf";
inline const std::string kAliengo = std::string(TRACER_SOURCE_DIR) + "/experiments/robots/aliengo.urdf";

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `s` with the first `from` replaced by `to`; a fixture edit that finds
/// nothing to replace fails the test.
inline std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture edit failed: " << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

/// Message of the InputError thrown by `f`, or "" if none.
template <typename F>
std::string InputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tracer::testing

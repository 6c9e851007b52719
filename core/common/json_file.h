#pragma once
// Shared by the model-file and fit-spec readers: a file's bytes, and
// the error that names the file, the JSON pointer, what was expected and
// what was found.

#include <filesystem>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/common/error.h"

namespace tracer::json_io {

/// The whole file, after the input-file rule (core/common/input_file.h: a
/// regular file within the size cap); InputError "<file>: cannot read
/// <what>: <why>" otherwise.
std::string ReadText(const std::filesystem::path& path, const std::string& what);

/// `text` parsed as JSON; InputError "<file>: not JSON (<what>): <parser's
/// message with line and column>" otherwise.
nlohmann::json ParseText(const std::string& text, const std::string& file, const std::string& what);

/// A found value as messages show it: its JSON text, cut to about 120
/// characters ("nothing" for null).
std::string Found(const nlohmann::json& found);

[[noreturn]] inline void Bad(const std::string& file, const std::string& pointer, const std::string& expected,
                             const nlohmann::json& found) {
  throw InputError(file + ": " + pointer + ": expected " + expected + ", found " + Found(found));
}

/// The range a scale (a standard deviation used to normalise, a feature
/// scale) read from a model file must lie in: a subnormal or huge scale
/// turns every normalised value into an overflow or a constant.
inline constexpr double kMinScale = 1e-12, kMaxScale = 1e12;
inline constexpr const char* kScaleRange = "a scale in [1e-12, 1e12]";

/// An integer in [min, max] at `pointer`, range-checked before any
/// narrowing (2^32 + 1 is refused, never read as 1).
std::int64_t Integer(const nlohmann::json& j, const std::string& file, const std::string& pointer, std::int64_t min,
                     std::int64_t max);

/// An array of `size` finite numbers (any size when 0) at `pointer`.
std::vector<double> Numbers(const nlohmann::json& j, const std::string& file, const std::string& pointer,
                            std::size_t size);
/// A matrix as an array of rows, and back (`rows` × `cols`, finite).
nlohmann::json MatrixJson(const Eigen::MatrixXd& m);
Eigen::MatrixXd MatrixFrom(const nlohmann::json& j, const std::string& file, const std::string& pointer,
                           Eigen::Index rows, Eigen::Index cols);

}  // namespace tracer::json_io

#pragma once
// Shared by the model-file and fit-spec readers: a file's bytes, and
// the error that names the file, the JSON pointer, what was expected and
// what was found.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/common/error.h"

namespace tracer::json_io {

/// The whole file; InputError "<file>: cannot read <what>" when it cannot be opened.
inline std::string ReadText(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read " + what);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

[[noreturn]] inline void Bad(const std::string& file, const std::string& pointer, const std::string& expected,
                             const nlohmann::json& found) {
  throw InputError(file + ": " + pointer + ": expected " + expected + ", found " +
                   (found.is_null() ? std::string("nothing") : found.dump()));
}

/// An array of `size` finite numbers (any size when 0) at `pointer`.
std::vector<double> Numbers(const nlohmann::json& j, const std::string& file, const std::string& pointer,
                            std::size_t size);
/// A matrix as an array of rows, and back (`rows` × `cols`, finite).
nlohmann::json MatrixJson(const Eigen::MatrixXd& m);
Eigen::MatrixXd MatrixFrom(const nlohmann::json& j, const std::string& file, const std::string& pointer,
                           Eigen::Index rows, Eigen::Index cols);

/// What every fit spec (`tracer fit ...`) shares: a JSON object with a
/// string "name", an optional "description", the paths "train_db",
/// "validation_db" and "output" (relative to the spec's folder), and only
/// the further keys `own_keys`, which the caller reads from `json`.
/// The fields every fit spec has (the spec structs derive from it).
struct FitSpecPaths {
  std::filesystem::path file;  ///< the spec file itself
  std::string name;
  std::filesystem::path train_db, validation_db, output;  ///< resolved against the spec's folder
  std::string sha256;  ///< of the spec file's bytes
};
struct FitSpecHeader {
  nlohmann::json json;
  FitSpecPaths paths;
};
FitSpecHeader ReadFitSpecHeader(const std::filesystem::path& path, const std::string& kind,
                                const std::vector<std::string>& own_keys);

}  // namespace tracer::json_io

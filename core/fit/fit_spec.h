#pragma once
// What every fit spec (`tracer fit interaction|objective`) shares: a JSON
// object with a string "name", an optional "description", the paths
// "train_db", "validation_db" and "output" (relative to the spec's folder),
// and only the further keys the fit reads itself.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tracer {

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
/// Refuses (InputError naming the spec and the key) a train_db equal to
/// validation_db, and an output that is an input of the fit (either
/// database or the spec itself) or an existing file other than a model of
/// `output_format` (core/common/output_file.h).
FitSpecHeader ReadFitSpecHeader(const std::filesystem::path& path, const std::string& kind,
                                const std::vector<std::string>& own_keys, const std::string& output_format);

}  // namespace tracer

#pragma once
// Search folders shared by everything tracer finds at run time (plugins,
// robot files): a colon-separated environment variable first, then a folder
// of the installation the running executable belongs to.

#include <filesystem>
#include <optional>
#include <vector>

namespace tracer {

/// The non-empty entries of the colon-separated environment variable
/// `variable`, in order; empty when it is unset.
std::vector<std::filesystem::path> PathsFromEnvironment(const char* variable);

/// <prefix>/`relative` when the running executable is <prefix>/bin/<name>
/// and that folder exists (an installed tracer, relocatable); empty
/// otherwise (e.g. a build tree's executable).
std::optional<std::filesystem::path> InstalledFolder(const std::filesystem::path& relative);

}  // namespace tracer

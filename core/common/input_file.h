#pragma once
// Files a spec references (robot URDF, policy, command and model files) are
// data from someone else: they must be regular files under a size cap,
// checked with stat(2) before anything opens them, so that a FIFO never
// blocks and /dev/zero is never read until memory runs out.

#include <cstdint>
#include <filesystem>
#include <string>

namespace tracer {

/// Empty when `path` names a regular file of at most kMaxInputFileBytes
/// (core/common/param.h); else what it is instead, e.g. "a FIFO (named
/// pipe), not a regular file" or "a file of 80 MiB, above the 64 MiB cap".
std::string InputFileProblem(const std::filesystem::path& path);

/// The same rule with another size cap (a result database has none:
/// pass UINTMAX_MAX).
std::string InputFileProblem(const std::filesystem::path& path, std::uintmax_t max_bytes);

/// InputFileProblem for a result database (no size cap): empty when
/// `path` is a regular file.
std::string DatabaseFileProblem(const std::filesystem::path& path);

}  // namespace tracer

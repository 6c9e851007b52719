#pragma once
// SHA-256 (FIPS 180-4), used to fingerprint plugin files and specs so every
// result row can be traced to the exact code and input that produced it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace tracer {

/// Lower-case hex digest of `data`.
std::string Sha256Hex(std::string_view data);

/// Lower-case hex digest of a file's bytes. Throws InputError if unreadable.
std::string Sha256FileHex(const std::filesystem::path& file);

}  // namespace tracer

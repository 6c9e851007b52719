#include "core/common/input_file.h"

#include <system_error>

#include "core/common/param.h"

namespace tracer {

namespace fs = std::filesystem;

std::string InputFileProblem(const fs::path& path) { return InputFileProblem(path, kMaxInputFileBytes); }

std::string DatabaseFileProblem(const fs::path& path) { return InputFileProblem(path, UINTMAX_MAX); }

std::string InputFileProblem(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // stat(2): follows links, opens nothing
  if (ec || st.type() == fs::file_type::not_found) return "no such file";
  switch (st.type()) {
    case fs::file_type::regular: break;
    case fs::file_type::directory: return "a directory, not a regular file";
    case fs::file_type::fifo: return "a FIFO (named pipe), not a regular file";
    case fs::file_type::character:
    case fs::file_type::block: return "a device, not a regular file";
    case fs::file_type::socket: return "a socket, not a regular file";
    default: return "not a regular file";
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return "unreadable (" + ec.message() + ")";
  if (size > max_bytes) {
    const auto mib = [](std::uintmax_t b) { return b >= (1u << 20) ? std::to_string(b >> 20) + " MiB" : std::to_string(b) + " bytes"; };
    return "a file of " + mib(size) + ", above the " + mib(max_bytes) + " cap";
  }
  return {};
}

}  // namespace tracer

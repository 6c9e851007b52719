#include "core/common/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <atomic>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/common/json_file.h"

namespace tracer {

namespace fs = std::filesystem;

namespace {

std::string SystemReason(int err) { return std::strerror(err); }

fs::path Normalised(const fs::path& p) {
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  return (ec ? p : abs).lexically_normal();
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return Normalised(a) == Normalised(b);
}

[[noreturn]] void Refuse(const fs::path& path, const OutputRule& rule, const std::string& why) {
  throw InputError(path.string() + ": refusing to write " + rule.what + " there: " + why);
}

// The temporary's name: hidden, next to the destination (so the rename
// stays on one file system), unique per process and attempt.
fs::path TemporaryFor(const fs::path& path) {
  static std::atomic<unsigned> attempt{0};
  return path.parent_path() / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                               std::to_string(attempt++));
}

}  // namespace

void CheckOutputFile(const fs::path& path, const OutputRule& rule) {
  for (const fs::path& input : rule.inputs)
    if (!input.empty() && SameFile(path, input)) Refuse(path, rule, "it is an input of this command (" + input.string() + ")");
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(path, ec);
  if (ec || link.type() == fs::file_type::not_found) return;
  const fs::file_status st = fs::status(path, ec);
  if (ec || st.type() == fs::file_type::not_found) Refuse(path, rule, "a symbolic link to nothing");
  if (st.type() != fs::file_type::regular) {
    std::string what = InputFileProblem(path);
    Refuse(path, rule, what.empty() ? "not a regular file" : what);
  }
  if (rule.existing_problem) {
    const std::string problem = rule.existing_problem(path);
    if (!problem.empty()) Refuse(path, rule, "it holds another kind of file (" + problem + "); remove it or choose another path");
  }
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes, const std::string& what) {
  auto fail = [&](const std::string& why) -> void { throw InputError(path.string() + ": cannot write " + what + ": " + why); };
  std::error_code ec;
  if (!path.parent_path().empty()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) fail("cannot create the folder " + path.parent_path().string() + " (" + ec.message() + ")");
  }
  const fs::path tmp = TemporaryFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail(SystemReason(errno));
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  // The data must be on disk before the rename makes it the file.
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail(SystemReason(err));
  }
}

void WriteFileUnder(const fs::path& root, const fs::path& relative, std::string_view bytes, const std::string& what) {
  if (relative.is_absolute() || relative.empty())
    throw InputError(relative.string() + ": expected a path relative to " + root.string());
  fs::path at = root;
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) throw InputError(root.string() + ": cannot create the folder (" + ec.message() + ")");
  const fs::path folder = relative.parent_path();
  for (const fs::path& part : folder) {
    if (part == ".." || part == ".") throw InputError(relative.string() + ": expected a path without '.' or '..'");
    at /= part;
    const fs::file_status st = fs::symlink_status(at, ec);
    if (st.type() == fs::file_type::symlink)
      throw InputError(at.string() + ": refusing to write " + what + " through a symbolic link");
    if (st.type() == fs::file_type::not_found) {
      if (!fs::create_directory(at, ec) && ec)
        throw InputError(at.string() + ": cannot create the folder (" + ec.message() + ")");
    } else if (st.type() != fs::file_type::directory) {
      throw InputError(at.string() + ": refusing to write " + what + " there: not a folder");
    }
  }
  const fs::path file = at / relative.filename();
  const fs::file_status st = fs::symlink_status(file, ec);
  if (st.type() == fs::file_type::symlink)
    throw InputError(file.string() + ": refusing to write " + what + " through a symbolic link");
  if (st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular)
    throw InputError(file.string() + ": refusing to write " + what + " there: not a regular file");
  // rename(2) replaces a name, never the target of a link at that name.
  WriteFileAtomically(file, bytes, what);
}

std::string JsonFormatProblem(const fs::path& path, const std::string& format) {
  if (const std::string p = InputFileProblem(path); !p.empty()) return p;
  std::string text;
  try {
    text = json_io::ReadText(path, "the file");
  } catch (const InputError& e) {
    return e.what();
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return "not JSON";
  if (!j.is_object() || !j.contains("format")) return "JSON without a \"format\"";
  if (j["format"] != format) return "format " + j["format"].dump() + ", not \"" + format + "\"";
  return {};
}

}  // namespace tracer

#pragma once
// Every file a command writes goes through here. Two rules:
//
// 1. Refuse before computing: an output path that names one of the
//    command's inputs (the training database of a fit, say), or an existing
//    file that is not the command's own kind of output, is an error before
//    anything is read or written. A FIFO, a device or a directory at the
//    output path is refused too (opening one for writing blocks or fails
//    half-way).
// 2. Write whole or not at all: the bytes go to a temporary file in the
//    destination folder, are flushed to disk, and the temporary is renamed
//    over the destination. A reader (or a policy that references a model by
//    its SHA-256) sees the previous file or the new one, never a truncated
//    one, whatever happens meanwhile (disk full, a kill).
//
// Paths below an output folder (a report, a replay) are written without
// following symbolic links: a link planted at `out/replay` or
// `out/replay/x/index.html` is refused, never written through.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace tracer {

/// What CheckOutputFile needs to know about one output.
struct OutputRule {
  /// For messages: "the interaction model", "the Fixed command".
  std::string what;
  /// Files the command reads; the output may be none of them (compared by
  /// file identity when both exist, else by normalised absolute path).
  std::vector<std::filesystem::path> inputs;
  /// Asked of an existing regular file at the output path: empty when it is
  /// this command's own kind of output (e.g. a model file of the same
  /// format), else why not. Unset: any regular file may be replaced.
  std::function<std::string(const std::filesystem::path&)> existing_problem;
};

/// Throws InputError "<path>: refusing to write <what> there: <why>" when
/// the output path names an input, is a directory, FIFO, device or socket,
/// or holds a file `rule.existing_problem` does not recognise. A path that
/// does not exist yet passes (its folder is created when writing).
void CheckOutputFile(const std::filesystem::path& path, const OutputRule& rule);

/// Writes `bytes` to `path` through a temporary file in the same folder and
/// a rename (the folder is created if missing). On failure the previous
/// file is unchanged, the temporary is removed, and InputError says
/// "<path>: cannot write <what>: <reason>" with the system's reason.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes, const std::string& what);

/// WriteFileAtomically of `root / relative` where no component below
/// `root` may be a symbolic link (folders are created as needed). `root`
/// itself is the user's choice and may be a link. `relative` must be a
/// relative path without "..".
void WriteFileUnder(const std::filesystem::path& root, const std::filesystem::path& relative, std::string_view bytes,
                    const std::string& what);

/// For OutputRule::existing_problem of JSON outputs: empty when `path` is a
/// JSON object whose "format" is `format` (read within the input-file
/// cap), else what it is instead.
std::string JsonFormatProblem(const std::filesystem::path& path, const std::string& format);

}  // namespace tracer

#pragma once
// Drives a ParamVisitor from a JSON object: type and range checks, required
// keys, and unknown keys with a did-you-mean. Never throws on bad input;
// every problem becomes a ValidationIssue so that all are reported at once.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/param.h"

namespace tracer {

class JsonParamReader final : public ParamVisitor {
 public:
  /// `object` is the JSON object holding the parameters (may be null: all
  /// defaults); `pointer` is its JSON pointer inside `file`.
  JsonParamReader(const nlohmann::json* object, std::string file, std::string pointer,
                  std::vector<ValidationIssue>* issues);

  void Visit(const ParamSpec& spec, double& value) override;
  void Visit(const ParamSpec& spec, std::int64_t& value) override;
  void Visit(const ParamSpec& spec, bool& value) override;
  void Visit(const ParamSpec& spec, std::string& value, const std::vector<std::string>& choices) override;
  void Visit(const ParamSpec& spec, std::vector<double>& value, std::size_t length) override;
  void VisitSimplex3(const ParamSpec& spec, std::array<double, 3>& value) override;
  void BeginGroup(const std::string& name, const std::string& description) override;
  void EndGroup() override;
  /// Reads a JSON array of objects: each element is read like a group at
  /// /name/i (unknown keys and required keys reported there); a missing key
  /// leaves the array as it was, a present one replaces it. Inside an
  /// element a null real that is not required counts as absent (what
  /// ParamLister writes for a NaN "not given").
  void VisitObjectArray(const ParamSpec& spec, ParamObjectArray& items) override;
  void Visit(const ParamSpec& spec, std::optional<double>& value) override;

  /// Marks `key` of the current object as handled elsewhere (structured
  /// members the caller validates itself), so it is not reported unknown.
  void MarkKnown(const std::string& key) { stack_.back().consumed.insert(key); }

  /// Reports every key of the object (and of visited groups) that no Visit
  /// consumed. Call once after the visit.
  void ReportUnknownKeys();

  /// File parameters (ParamSpec::file) resolve against `dir` and are
  /// checked to be regular files under the size cap (InputFileProblem).
  void ResolveFilesAgainst(std::filesystem::path dir) { file_dir_ = std::move(dir); }
  /// A file parameter that was given: its JSON pointer and resolved path.
  struct FileParam {
    std::string pointer;
    std::filesystem::path path;
  };
  /// The file parameters read so far, in visiting order.
  const std::vector<FileParam>& files() const { return files_; }

 private:
  struct Frame {
    const nlohmann::json* object;  // null when absent
    std::string pointer;
    std::set<std::string> consumed;
    bool present;
    bool array_element = false;  // an element of VisitObjectArray
  };
  const nlohmann::json* Find(const ParamSpec& spec);  // null when absent; records a missing required key
  std::string PointerOf(const std::string& key) const;
  void Issue(const std::string& pointer, std::string expected, std::string found, std::string hint = {});
  bool CheckRange(const ParamSpec& spec, double v, const std::string& pointer);  // false = issue recorded
  void ReportUnknown(const Frame& f);

  std::string file_;
  std::filesystem::path file_dir_;
  std::vector<FileParam> files_;
  std::vector<ValidationIssue>* issues_;
  std::vector<Frame> stack_;
  std::vector<Frame> finished_;
};

/// "found" text for a JSON value in an error message: type and short value.
std::string DescribeJson(const nlohmann::json& v);

/// Levenshtein distance, for did-you-mean hints.
std::size_t EditDistance(const std::string& a, const std::string& b);

/// "did you mean 'x'?" for the closest candidate within a small distance, else "".
std::string DidYouMean(const std::string& key, const std::vector<std::string>& candidates);

/// Escapes a key for use inside a JSON pointer (RFC 6901).
std::string EscapePointerToken(const std::string& key);

}  // namespace tracer

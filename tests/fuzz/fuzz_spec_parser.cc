// libFuzzer target: the experiment-spec parser (docs/reliability.md).
//
// Input: optional leading lines "--set PATH=VALUE" (the CLI's overrides),
// then a JSON document. The target runs what `tracer validate` runs:
// ApplyOverrides, then LoadSpecText (JSON parsing, every visitor, plugin
// resolution, instantiation and Configure against the robot model) and,
// for a training spec, ParseTrainingOptions.
//
// Contract checked: bad input raises InputError (or a subclass) and nothing
// else; anything else that escapes, and every sanitizer report, is a finding.
//
// Filesystem: the document is never written to disk. So that mutations
// cannot make the parser read arbitrary files (a /dev/zero "robot" would
// hang it) or dlopen arbitrary libraries, after the overrides are applied
// every "path" member (explicit plugin file) is removed and every "robot"
// or "file" string is replaced by the file of that base name in one of the
// repository's fixture folders, or by a missing file there. So the
// filesystem read is limited to those folders and the plugin folder.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/experiment/spec.h"
#include "core/learning/trainer.h"
#include "core/plugin/registry.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = TRACER_SOURCE_DIR;
// Relative paths in the document resolve against this (never read) file's folder.
const fs::path kLabel = kSource / "tests/fixtures/specs/fuzz_input.json";

fs::path Allowed(const std::string& value) {
  static const std::vector<fs::path> kDirs = {kSource / "experiments/robots", kSource / "experiments/policies",
                                              kSource / "tests/fixtures/robots", kSource / "tests/fixtures/policies"};
  const fs::path name = fs::path(value).filename();
  if (!name.empty() && name != "." && name != "..") {
    for (const fs::path& d : kDirs) {
      std::error_code ec;
      if (fs::is_regular_file(d / name, ec)) return d / name;
    }
  }
  return kSource / "tests/fixtures/robots/no_such_file";
}

void Confine(json& j) {
  if (j.is_object()) {
    j.erase("path");
    for (auto& [key, value] : j.items()) {
      if ((key == "robot" || key == "file") && value.is_string()) value = Allowed(value.get<std::string>()).string();
      else Confine(value);
    }
  } else if (j.is_array()) {
    for (json& e : j) Confine(e);
  }
}

tracer::PluginRegistry& Registry() {
  // One registry for the process: plugins stay loaded (as in the CLI).
  static tracer::PluginRegistry* registry = new tracer::PluginRegistry({fs::path(TRACER_PLUGIN_DIR)});
  return *registry;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  while (text.rfind("--set ", 0) == 0) {
    const std::size_t nl = text.find('\n');
    overrides.push_back(text.substr(6, nl == std::string::npos ? std::string::npos : nl - 6));
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  try {
    json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) {
      // Not JSON: exercises the parse-error message (line/column); reads no file.
      tracer::LoadSpecText(text, kLabel, overrides, Registry());
      std::abort();  // must have thrown
    }
    std::vector<tracer::ValidationIssue> issues;
    tracer::ApplyOverrides(doc, overrides, kLabel.string(), &issues);
    if (!issues.empty()) throw tracer::ValidationError(std::move(issues));
    Confine(doc);
    const auto kind = doc.is_object() && doc.contains("training") ? tracer::SpecKind::kTraining
                                                                  : tracer::SpecKind::kExperiment;
    const tracer::ExperimentSpec spec = tracer::LoadSpecText(doc.dump(), kLabel, {}, Registry(), kind);
    if (kind == tracer::SpecKind::kTraining) tracer::learning::ParseTrainingOptions(spec);
  } catch (const tracer::InputError&) {
    // The documented outcome for bad input.
  }
  return 0;
}

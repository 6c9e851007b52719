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
// Filesystem: the document is never written to disk. File references stay
// file references, but confined to a scratch folder made at start-up: every
// "robot", "file" and "path" string keeps only its base name and resolves
// inside that folder, which holds valid robots and policies, a FIFO, a
// directory, a link to /dev/zero, a sparse file above the 64 MiB cap, a
// text file named like a plugin and nothing else. So mutations exercise the
// regular-file and size checks (a FIFO must be refused, not block) without
// reading or loading anything outside the folder and the plugin folder.
#include <cstddef>
#include <cstdint>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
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

// The scratch folder of file references (see the top of the file).
const fs::path& Scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("tracer_fuzz_files_" + std::to_string(::getpid()));
    fs::create_directories(d / "a_directory");
    for (const char* f : {"experiments/robots/go2.urdf", "experiments/robots/aliengo.urdf",
                          "experiments/policies/go2_hl.json", "experiments/policies/fixed_command.json",
                          "tests/fixtures/robots/broken.urdf"})
      fs::copy_file(kSource / f, d / fs::path(f).filename(), fs::copy_options::overwrite_existing);
    ::mkfifo((d / "a_fifo").c_str(), 0600);
    fs::create_symlink("/dev/zero", d / "dev_zero");
    {
      std::ofstream big(d / "too_big.json");
      big.seekp((65ll << 20), std::ios::beg);  // sparse: no disk used
      big << '}';
    }
    std::ofstream(d / "tracer_fake.so") << "not a shared object\n";
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(Scratch(), ec);
    });
    return d;
  }();
  return dir;
}

fs::path Confined(const std::string& value) {
  const fs::path name = fs::path(value).filename();
  if (name.empty() || name == "." || name == "..") return Scratch() / "no_such_file";
  return Scratch() / name;
}

void Confine(json& j) {
  if (j.is_object()) {
    for (auto& [key, value] : j.items()) {
      if ((key == "robot" || key == "file" || key == "path") && value.is_string())
        value = Confined(value.get<std::string>()).string();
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

#include "core/fit/fit_spec.h"

#include <algorithm>
#include <system_error>

#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/common/sha256.h"

namespace tracer {

using json_io::Bad;
using json_io::ParseText;
using json_io::ReadText;

FitSpecHeader ReadFitSpecHeader(const std::filesystem::path& path, const std::string& kind,
                                const std::vector<std::string>& own_keys, const std::string& output_format) {
  const std::string file = path.string();
  const std::string text = ReadText(path, "the fit spec");
  FitSpecHeader h;
  h.json = ParseText(text, file, kind);
  const nlohmann::json& j = h.json;
  if (!j.is_object()) Bad(file, "", "a JSON object (" + kind + ")", j);
  h.paths.file = path;
  h.paths.sha256 = Sha256Hex(text);
  std::vector<std::string> keys = {"name", "description", "train_db", "validation_db", "output"};
  keys.insert(keys.end(), own_keys.begin(), own_keys.end());
  std::string listed;
  for (const std::string& k : keys) listed += (listed.empty() ? "" : ", ") + k;
  for (const auto& [key, value] : j.items())
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      Bad(file, "/" + key, "one of " + listed, nlohmann::json("unknown key '" + key + "'"));
  const std::filesystem::path dir = path.parent_path();
  auto path_of = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string() || j[key].get<std::string>().empty())
      Bad(file, std::string("/") + key, "a path (relative to the spec)", j.value(key, nlohmann::json()));
    const std::filesystem::path p = j[key].get<std::string>();
    return p.is_absolute() ? p : dir / p;
  };
  if (!j.contains("name") || !j["name"].is_string()) Bad(file, "/name", "a string", j.value("name", nlohmann::json()));
  h.paths.name = j["name"].get<std::string>();
  h.paths.train_db = path_of("train_db");
  h.paths.validation_db = path_of("validation_db");
  h.paths.output = path_of("output");
  std::error_code ec;
  if (h.paths.train_db.lexically_normal() == h.paths.validation_db.lexically_normal() ||
      std::filesystem::equivalent(h.paths.train_db, h.paths.validation_db, ec))
    Bad(file, "/validation_db", "a database other than train_db (choices are made on validation data)",
        j["validation_db"]);
  try {
    CheckOutputFile(h.paths.output, {"the model", {path, h.paths.train_db, h.paths.validation_db},
                                     [&](const std::filesystem::path& p) { return JsonFormatProblem(p, output_format); }});
  } catch (const InputError& e) {
    throw InputError(file + ": /output: " + e.what());
  }
  return h;
}

}  // namespace tracer

#include "core/common/json_file.h"

#include <algorithm>

#include "core/common/sha256.h"

namespace tracer::json_io {

FitSpecHeader ReadFitSpecHeader(const std::filesystem::path& path, const std::string& kind,
                                const std::vector<std::string>& own_keys) {
  const std::string file = path.string();
  const std::string text = ReadText(path, "the fit spec");
  FitSpecHeader h;
  h.json = nlohmann::json::parse(text, nullptr, false);
  const nlohmann::json& j = h.json;
  if (j.is_discarded() || !j.is_object()) throw InputError(file + ": expected a JSON object (" + kind + ")");
  h.sha256 = Sha256Hex(text);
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
  h.name = j["name"].get<std::string>();
  h.train_db = path_of("train_db");
  h.validation_db = path_of("validation_db");
  h.output = path_of("output");
  return h;
}

}  // namespace tracer::json_io

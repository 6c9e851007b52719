#include "core/common/json_file.h"

#include <algorithm>
#include <cmath>

#include <fstream>
#include <sstream>

#include "core/common/input_file.h"
#include "core/common/output_file.h"
#include "core/common/sha256.h"

namespace tracer::json_io {

std::string ReadText(const std::filesystem::path& path, const std::string& what) {
  if (const std::string problem = InputFileProblem(path); !problem.empty())
    throw InputError(path.string() + ": cannot read " + what + ": " + problem);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read " + what + ": cannot open it");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json ParseText(const std::string& text, const std::string& file, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // The parser's message carries the line and column of the problem.
    std::string why = e.what();
    if (const std::size_t at = why.find("] "); at != std::string::npos) why = why.substr(at + 2);
    throw InputError(file + ": not JSON (" + what + "): " + why);
  }
}

std::string Found(const nlohmann::json& found) {
  if (found.is_null()) return "nothing";
  std::string text = found.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 120) text = text.substr(0, 117) + "...";
  if (found.is_array()) text += " (an array of " + std::to_string(found.size()) + ")";
  return text;
}

std::int64_t Integer(const nlohmann::json& j, const std::string& file, const std::string& pointer, std::int64_t min,
                     std::int64_t max) {
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!j.is_number_integer()) Bad(file, pointer, expected, j);  // unsigned counts as integer too
  if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) Bad(file, pointer, expected, j);
  const std::int64_t v = j.get<std::int64_t>();
  if (v < min || v > max) Bad(file, pointer, expected, j);
  return v;
}

std::vector<double> Numbers(const nlohmann::json& j, const std::string& file, const std::string& pointer,
                            std::size_t size) {
  if (!j.is_array() || (size != 0 && j.size() != size))
    Bad(file, pointer, "an array of " + (size ? std::to_string(size) : std::string("some")) + " numbers", j);
  std::vector<double> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) Bad(file, pointer + "/" + std::to_string(i), "a number", j[i]);
    const double v = j[i].get<double>();
    if (!std::isfinite(v)) Bad(file, pointer + "/" + std::to_string(i), "a finite number", j[i]);
    out.push_back(v);
  }
  return out;
}

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXd MatrixFrom(const nlohmann::json& j, const std::string& file, const std::string& pointer, Eigen::Index rows,
                           Eigen::Index cols) {
  if (!j.is_array() || static_cast<Eigen::Index>(j.size()) != rows)
    Bad(file, pointer, "an array of " + std::to_string(rows) + " rows", j.is_array() ? nlohmann::json(j.size()) : j);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const std::vector<double> row = Numbers(j[i], file, pointer + "/" + std::to_string(i), cols);
    for (Eigen::Index k = 0; k < cols; ++k) m(i, k) = row[k];
  }
  return m;
}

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

}  // namespace tracer::json_io

#include "core/common/json_file.h"

#include <algorithm>
#include <cmath>

#include <fstream>
#include <sstream>

#include "core/common/input_file.h"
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

}  // namespace tracer::json_io

#include "analysis/common/text.h"

#include <fmt/core.h>

#include <cmath>

namespace tracer::analysis {

std::string ShellQuote(std::string_view s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string CsvField(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvNumber(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

std::string FixedOrDash(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "—";
}

std::string FormatBounds(const std::array<double, 2>& ci, int decimals) {
  if (!std::isfinite(ci[0]) || !std::isfinite(ci[1])) return "—";
  return fmt::format("[{:.{}f}, {:.{}f}]", ci[0], decimals, ci[1], decimals);
}

std::string FormatPercentInterval(const std::array<double, 2>& ci) {
  if (!std::isfinite(ci[0]) || !std::isfinite(ci[1])) return "—";
  return fmt::format("[{:.2f} %, {:.2f} %]", 100 * ci[0], 100 * ci[1]);
}

std::string FormatP(double p) { return p >= 0.0001 ? fmt::format("{:.4f}", p) : fmt::format("{:.1e}", p); }

}  // namespace tracer::analysis

#include "analysis/common/svg.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace tracer::analysis::svg {

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "0";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

namespace {
enum class Seg { kText, kSub, kSup };
std::vector<std::pair<Seg, std::string>> Segments(std::string_view text) {
  std::vector<std::pair<Seg, std::string>> out;
  std::string cur;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((text[i] == '_' || text[i] == '^') && i + 1 < text.size() && text[i + 1] == '{') {
      const std::size_t close = text.find('}', i + 2);
      if (close != std::string_view::npos) {
        if (!cur.empty()) out.emplace_back(Seg::kText, std::move(cur));
        cur.clear();
        out.emplace_back(text[i] == '_' ? Seg::kSub : Seg::kSup, std::string(text.substr(i + 2, close - i - 2)));
        i = close;
        continue;
      }
    }
    cur += text[i];
  }
  if (!cur.empty()) out.emplace_back(Seg::kText, std::move(cur));
  return out;
}
}  // namespace

std::string RichSvg(std::string_view text) {
  // Baseline offsets in the text's em (positive = down); a script's own dy is
  // in its smaller em, hence the division by its relative size.
  constexpr double kScriptSize = 0.75, kSubShift = 0.3, kSupShift = -0.45;
  std::string out;
  double shift = 0.0;
  for (const auto& [kind, s] : Segments(text)) {
    const double target = kind == Seg::kSub ? kSubShift : kind == Seg::kSup ? kSupShift : 0.0;
    const double size = kind == Seg::kText ? 1.0 : kScriptSize;
    const double dy = (target - shift) / size;
    shift = target;
    if (kind == Seg::kText && dy == 0.0) {
      out += Escape(s);
      continue;
    }
    out += "<tspan";
    if (dy != 0.0) out += " dy=\"" + Num(dy, 3) + "em\"";
    if (size != 1.0) out += " font-size=\"75%\"";
    out += ">" + Escape(s) + "</tspan>";
  }
  return out;
}

std::string RichHtml(std::string_view text) {
  std::string out;
  for (const auto& [kind, s] : Segments(text)) {
    if (kind == Seg::kText) out += Escape(s);
    else if (kind == Seg::kSub) out += "<sub>" + Escape(s) + "</sub>";
    else out += "<sup>" + Escape(s) + "</sup>";
  }
  return out;
}

std::string Plain(std::string_view text) {
  std::string out;
  for (const auto& [kind, s] : Segments(text)) {
    if (kind == Seg::kSub) out += "_";
    if (kind == Seg::kSup) out += "^";
    out += s;
  }
  return out;
}

double TextWidth(std::string_view text, double font_px) {
  double em = 0;
  for (const auto& [kind, s] : Segments(text)) {
    double glyphs = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      if ((c & 0xC0) == 0x80) continue;  // UTF-8 continuation byte
      // Combining diacritics U+0300-U+036F (UTF-8 CC 80 - CD AF) take no width.
      if ((c == 0xCC || c == 0xCD) && i + 1 < s.size()) {
        const auto d = static_cast<unsigned char>(s[i + 1]);
        if (c == 0xCC || d <= 0xAF) continue;
      }
      // DejaVu Sans advance widths, roughly: narrow, wide and average glyphs.
      if (std::string_view("iljtfrI.,:;!|' ()[]").find(static_cast<char>(c)) != std::string_view::npos) glyphs += 0.55;
      else if (std::string_view("mwMW").find(static_cast<char>(c)) != std::string_view::npos) glyphs += 1.5;
      else glyphs += 1;
    }
    em += glyphs * (kind == Seg::kText ? 1.0 : 0.75);
  }
  return 0.6 * font_px * em;
}

std::string SafeId(std::string_view name) {
  std::string out;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  return out.empty() ? "_" : out;
}

Writer::Writer(double width_px, double height_px, std::string_view id, std::string_view title,
               std::string_view description) {
  out_ = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" class=\"figure\" width=\"{}\" height=\"{}\" "
      "viewBox=\"0 0 {} {}\" role=\"img\" aria-labelledby=\"{}-title\" font-family=\"DejaVu Sans, Verdana, "
      "sans-serif\" font-size=\"12\">\n<title id=\"{}-title\">{}</title>\n<desc>{}</desc>\n",
      Escape(id), Num(width_px), Num(height_px), Num(width_px), Num(height_px), Escape(id), Escape(id),
      Escape(Plain(title)), Escape(Plain(description)));
  open_.push_back("svg");
}

void Writer::Open(std::string_view tag, const Attrs& attrs) {
  out_ += '<';
  out_ += tag;
  for (const Attr& a : attrs) out_ += fmt::format(" {}=\"{}\"", a.name, Escape(a.value));
  out_ += ">\n";
  open_.emplace_back(tag);
}

void Writer::Close() {
  TRACER_CHECK_MSG(open_.size() > 1, "svg::Writer::Close without a matching Open");
  out_ += "</" + open_.back() + ">\n";
  open_.pop_back();
}

void Writer::Element(std::string_view tag, const Attrs& attrs, std::string_view tooltip) {
  out_ += '<';
  out_ += tag;
  for (const Attr& a : attrs) out_ += fmt::format(" {}=\"{}\"", a.name, Escape(a.value));
  if (tooltip.empty()) {
    out_ += "/>\n";
  } else {
    out_ += fmt::format("><title>{}</title></{}>\n", Escape(Plain(tooltip)), tag);
  }
}

void Writer::Text(double x, double y, std::string_view text, const Attrs& attrs) {
  out_ += fmt::format("<text x=\"{}\" y=\"{}\"", Num(x, 1), Num(y, 1));
  for (const Attr& a : attrs) out_ += fmt::format(" {}=\"{}\"", a.name, Escape(a.value));
  out_ += ">" + RichSvg(text) + "</text>\n";
}

void Writer::Raw(std::string_view svg) { out_ += svg; }

std::string Writer::Finish() {
  while (!open_.empty()) {
    out_ += "</" + open_.back() + ">\n";
    open_.pop_back();
  }
  return std::move(out_);
}

double LinearScale::operator()(double v) const {
  if (d1 == d0) return 0.5 * (r0 + r1);
  return r0 + (v - d0) / (d1 - d0) * (r1 - r0);
}

namespace {
double NiceStep(double lo, double hi, int target) {
  double span = hi - lo;
  if (!(span > 0)) span = std::max(std::abs(lo), 1.0);
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag * (1 + 1e-9)) return m * mag;
  return 10 * mag;
}
}  // namespace

namespace {
// Pads a degenerate range so that it has a width.
std::pair<double, double> Padded(double lo, double hi) {
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  return {lo, hi};
}
}  // namespace

std::pair<double, double> NiceRange(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  const auto [l, h] = Padded(lo, hi);
  const double step = NiceStep(l, h, target);
  return {std::stod(fmt::format("{:.12g}", std::floor(l / step + 1e-9) * step)),
          std::stod(fmt::format("{:.12g}", std::ceil(h / step - 1e-9) * step))};
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  const auto [l, h] = Padded(lo, hi);
  const double step = NiceStep(l, h, target);
  std::vector<double> ticks;
  const long first = std::lround(std::ceil(l / step - 1e-9));
  const long last = std::lround(std::floor(h / step + 1e-9));
  // Round-tripped through 12 significant digits so that ticks are the
  // decimal values they print as (3 × 0.2 would be 0.6000000000000001).
  for (long k = first; k <= last; ++k) ticks.push_back(k == 0 ? 0.0 : std::stod(fmt::format("{:.12g}", k * step)));
  return ticks;
}

std::string Rgb(double r, double g, double b) {
  auto c = [](double v) { return static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
  return fmt::format("#{:02x}{:02x}{:02x}", c(r), c(g), c(b));
}

}  // namespace tracer::analysis::svg

#include "analysis/common/figure_kit.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "analysis/common/text.h"

namespace tracer::analysis::fig {

using svg::Attrs;
using svg::LinearScale;
using svg::Num;
using svg::Writer;

int TickDecimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = std::abs(ticks[1] - ticks[0]);
  for (int d = 0; d <= 6; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 6;
}

void Axis(Writer& w, bool vertical, const LinearScale& s, const std::vector<double>& ticks, double at, double far,
          const std::string& label) {
  const int dec = TickDecimals(ticks);
  // (a, b) along the axis, (c, d) across it: the line's ends.
  auto line = [&](double a, double b, double c, double d, const char* stroke) {
    w.Element("line", vertical ? Attrs{{"x1", c}, {"x2", d}, {"y1", a}, {"y2", b}, {"stroke", stroke}}
                               : Attrs{{"x1", a}, {"x2", b}, {"y1", c}, {"y2", d}, {"stroke", stroke}});
  };
  w.Open("g", {{"class", vertical ? "axis axis-y" : "axis axis-x"}});
  for (double t : ticks) {
    const double p = s(t);
    const char* grid = t == 0.0 ? "#bbbbbb" : kGrid;
    if (vertical) {
      line(p, p, at, far, grid);
      line(p, p, at - 4, at, kInk);
      w.Text(at - 6, p + 4, Num(t, dec), {{"text-anchor", "end"}, {"font-size", "11"}});
    } else {
      line(p, p, far, at, grid);
      line(p, p, at, at + 4, kInk);
      w.Text(p, at + 16, Num(t, dec), {{"text-anchor", "middle"}, {"font-size", "11"}});
    }
  }
  line(s.r0, s.r1, at, at, kInk);
  const double mid = 0.5 * (s.r0 + s.r1);
  if (!label.empty() && vertical)
    w.Text(at - 44, mid, label,
           {{"text-anchor", "middle"}, {"transform", fmt::format("rotate(-90 {} {})", Num(at - 44, 1), Num(mid, 1))}});
  if (!label.empty() && !vertical) w.Text(mid, at + 34, label, {{"text-anchor", "middle"}});
  w.Close();
}

void Title(Writer& w, double x, double y, const std::string& text) {
  w.Text(x, y, text, {{"font-size", "14"}, {"font-weight", "bold"}, {"fill", kInk}});
}

std::string MarkerPath(int shape, double cx, double cy, double r) {
  switch (shape % 6) {
    case 0:  // circle (two arcs)
      return fmt::format("M{} {}a{} {} 0 1 0 {} 0a{} {} 0 1 0 {} 0Z", Num(cx - r), Num(cy), Num(r), Num(r),
                         Num(2 * r), Num(r), Num(r), Num(-2 * r));
    case 1:  // triangle up
      return fmt::format("M{} {}L{} {}L{} {}Z", Num(cx), Num(cy - 1.2 * r), Num(cx + 1.1 * r), Num(cy + 0.8 * r),
                         Num(cx - 1.1 * r), Num(cy + 0.8 * r));
    case 2:  // square
      return fmt::format("M{} {}h{}v{}h{}Z", Num(cx - 0.9 * r), Num(cy - 0.9 * r), Num(1.8 * r), Num(1.8 * r),
                         Num(-1.8 * r));
    case 3:  // diamond
      return fmt::format("M{} {}L{} {}L{} {}L{} {}Z", Num(cx), Num(cy - 1.25 * r), Num(cx + 1.25 * r), Num(cy),
                         Num(cx), Num(cy + 1.25 * r), Num(cx - 1.25 * r), Num(cy));
    case 4:  // triangle down
      return fmt::format("M{} {}L{} {}L{} {}Z", Num(cx), Num(cy + 1.2 * r), Num(cx + 1.1 * r), Num(cy - 0.8 * r),
                         Num(cx - 1.1 * r), Num(cy - 0.8 * r));
    default:  // plus
      return fmt::format("M{} {}h{}v{}h{}v{}h{}v{}h{}v{}h{}v{}Z", Num(cx - 0.35 * r), Num(cy - r), Num(0.7 * r),
                         Num(0.65 * r), Num(0.65 * r), Num(0.7 * r), Num(-0.65 * r), Num(0.65 * r), Num(-0.7 * r),
                         Num(-0.65 * r), Num(-0.65 * r), Num(-0.7 * r));
  }
}

double Legend(Writer& w, double x, double y, const std::vector<std::string>& conditions,
              const ConditionPalette& palette, Swatch kind, const std::set<std::string>& hollow) {
  w.Open("g", {{"class", "legend"}});
  for (const std::string& k : conditions) {
    const std::string c = palette.Colour(k);
    if (kind == Swatch::kBox) {
      w.Element("rect", {{"x", x}, {"y", y - 9}, {"width", 12}, {"height", 12}, {"fill", c}});
    } else if (kind == Swatch::kLine) {
      Attrs a = {{"x1", x - 4}, {"x2", x + 18}, {"y1", y - 3}, {"y2", y - 3}, {"stroke", c}, {"stroke-width", 2.5}};
      if (!palette.Dash(k).empty()) a.push_back({"stroke-dasharray", palette.Dash(k)});
      w.Element("line", a);
      x += 6;
    } else {
      const bool h = hollow.count(k) > 0;
      w.Element("path", {{"d", MarkerPath(palette.Shape(k), x + 6, y - 3, 5)}, {"fill", h ? "#ffffff" : c},
                         {"stroke", h ? c : "#ffffff"}, {"stroke-width", h ? 1.6 : 0.8}});
    }
    w.Text(x + 17, y + 1, k);
    x += 17 + svg::TextWidth(k) + 22;
  }
  w.Close();
  return x;
}

std::string SvgLabel(const std::string& q) { return QuantityLabel(q, "_{", "}"); }

std::string Capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

std::string PValue(double p) { return "p = " + FormatP(p); }

}  // namespace tracer::analysis::fig

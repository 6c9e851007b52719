// Capability figure: one row of panels per terrain family (success rate,
// C̄_M, C̄_S, C̄_E against the family's difficulty), one line per condition.

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <tuple>

#include "analysis/common/figure_kit.h"

namespace tracer::analysis {

namespace {

// The four panels of a family's row.
struct Metric {
  const char* key;
  const char* label;
  double CapabilityPoint::*member;
};
const Metric kMetrics[] = {{"success_rate", "success rate", &CapabilityPoint::success_rate},
                           {"cbar_m", "C̄_{M}", &CapabilityPoint::cbar_m},
                           {"cbar_s", "C̄_{S}", &CapabilityPoint::cbar_s},
                           {"cbar_e", "C̄_{E}", &CapabilityPoint::cbar_e}};

using fig::Finite;
using svg::LinearScale;
using svg::Num;
using svg::Writer;

constexpr double kCellW = 232, kCellH = 206, kPlotW = 158, kPlotH = 124, kTop = 74, kLeft = 16;

// Stiffness spans decades: drawn as log10 (the tables keep the value).
bool LogAxis(const CapabilityFamily& f) { return f.unit == "N/m"; }

double X(const CapabilityFamily& f, double difficulty) {
  return LogAxis(f) ? (difficulty > 0 ? std::log10(difficulty) : std::numeric_limits<double>::quiet_NaN())
                    : difficulty;
}

std::string XLabel(const CapabilityFamily& f) {
  return fmt::format("{}{} [{}]", LogAxis(f) ? "log10 " : "", f.parameter, f.unit);
}

std::pair<double, double> Extent(const CapabilityFamily& f, const std::function<double(const CapabilityPoint&)>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const CapabilityCurve& c : f.curves)
    for (const CapabilityPoint& p : c.points)
      if (Finite(v(p))) {
        lo = std::min(lo, v(p));
        hi = std::max(hi, v(p));
      }
  if (!(hi >= lo)) return {0.0, 1.0};
  return {lo, hi};
}

void DrawCurves(Writer& w, const CapabilityFamily& f, const Metric& m, const LinearScale& x, const LinearScale& y,
                const ConditionPalette& palette) {
  for (const CapabilityCurve& c : f.curves) {
    const std::string colour = palette.Colour(c.condition);
    std::string pts;
    for (const CapabilityPoint& p : c.points)
      if (Finite(X(f, p.difficulty)) && Finite(p.*(m.member)))
        pts += (pts.empty() ? "" : " ") + Num(x(X(f, p.difficulty)), 1) + "," + Num(y(p.*(m.member)), 1);
    svg::Attrs a = {{"points", pts},  {"fill", "none"}, {"stroke", colour}, {"stroke-width", 2},
               {"class", "cap-line"}, {"data-condition", c.condition}};
    if (!palette.Dash(c.condition).empty()) a.push_back({"stroke-dasharray", palette.Dash(c.condition)});
    w.Element("polyline", a);
    for (const CapabilityPoint& p : c.points) {
      if (!Finite(X(f, p.difficulty)) || !Finite(p.*(m.member))) continue;
      w.Element("path",
                {{"d", fig::MarkerPath(palette.Shape(c.condition), x(X(f, p.difficulty)),
                                       y(p.*(m.member)), 4)},
                 {"fill", colour}, {"stroke", "#ffffff"}, {"stroke-width", 0.8}, {"class", "cap-pt"},
                 {"data-condition", c.condition}},
                fmt::format("{}, {} = {}: {} = {:.4f} ({} of {} episodes reached the goal; {} contexts)",
                            c.condition, f.parameter, p.difficulty, svg::Plain(m.label), p.*(m.member), p.n_goal,
                            p.n_stored, p.contexts.size()));
    }
  }
}

void Panel(Writer& w, const CapabilityFamily& f, const Metric& m, double x0, double y0,
           const ConditionPalette& palette) {
  const auto [dlo, dhi] = Extent(f, [&](const CapabilityPoint& p) { return X(f, p.difficulty); });
  const auto [xa, xb] = svg::NiceRange(dlo, dhi, 4);
  double ya = 0, yb = 1;
  if (std::string_view(m.key) != "success_rate") {
    const auto [lo, hi] = Extent(f, [&](const CapabilityPoint& p) { return p.*(m.member); });
    std::tie(ya, yb) = svg::NiceRange(std::min(0.0, lo), hi, 4);
  }
  const double left = x0 + 56, top = y0 + 26;
  const LinearScale x{xa, xb, left, left + kPlotW}, y{ya, yb, top + kPlotH, top};
  w.Open("g", {{"class", "panel"}, {"data-family", f.family}, {"data-metric", m.key}});
  w.Text(left, y0 + 14, fmt::format("{}: {}", f.family, m.label), {{"font-weight", "bold"}});
  fig::Axis(w, true, y, svg::NiceTicks(ya, yb, 4), left, left + kPlotW, "");
  fig::Axis(w, false, x, svg::NiceTicks(xa, xb, 4), top + kPlotH, top, XLabel(f));
  DrawCurves(w, f, m, x, y, palette);
  w.Close();
}

}  // namespace

Figure BuildCapabilityFigure(const CapabilityReport& r) {
  Figure f{"fig-capability", "fig_capability.svg",
           "Capability: success rate and rollout-mean costs against difficulty, per terrain family", "", ""};
  f.caption =
      "One row per terrain family, its contexts placed by the difficulty read from their stored spec (stiffness on "
      "a log10 axis). Per condition, the share of stored episodes that reached the goal (a failed episode did not), "
      "and the mean over completed episodes of C̄_{M}, C̄_{S} and C̄_{E}; contexts at the same difficulty are "
      "pooled. Lower friction and lower stiffness are harder; mixed contexts (two difficulties at once) are not "
      "drawn.";
  const double rows = static_cast<double>(std::max<std::size_t>(r.families.size(), 1));
  Writer w(kLeft * 2 + 4 * kCellW, kTop + rows * kCellH + 10, f.id, f.title, f.caption);
  fig::Title(w, 12, 22, f.title);
  fig::Legend(w, kLeft + 56, 50, r.conditions, r.palette, fig::Swatch::kLine);
  if (r.families.empty())
    w.Text(kLeft + 56, kTop + 40, "no context sets a terrain family difficulty", {{"class", "note"}});
  for (std::size_t i = 0; i < r.families.size(); ++i)
    for (std::size_t k = 0; k < std::size(kMetrics); ++k)
      Panel(w, r.families[i], kMetrics[k], kLeft + kCellW * static_cast<double>(k),
            kTop + kCellH * static_cast<double>(i), r.palette);
  f.svg = w.Finish();
  return f;
}

}  // namespace tracer::analysis

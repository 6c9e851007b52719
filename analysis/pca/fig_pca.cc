// (b) Strategy authority: every (context, condition) mean action on the
// first two principal components, the objective-induced directions as
// arrows, Fixed projected as hollow markers, and a panel with the PC1
// loading, the explained variance and the cosines.

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "analysis/common/figure_kit.h"

namespace tracer::analysis::fig {

namespace {

using svg::LinearScale;
using svg::Num;
using svg::Writer;

struct Plot {
  LinearScale x, y;
};

// Scales over every score (fit and projected) with 8 % margins, and at least
// 0.2 normalised units so a degenerate cloud (every mean action equal) still
// gets a readable axis.
Plot ScorePlot(const PcaReport& p, double left, double top, double pw, double ph) {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  for (const auto* set : {&p.points, &p.projected})
    for (const auto& pt : *set) {
      if (!Finite(pt.scores(0)) || !Finite(pt.scores(1))) continue;
      x_lo = std::min(x_lo, pt.scores(0));
      x_hi = std::max(x_hi, pt.scores(0));
      y_lo = std::min(y_lo, pt.scores(1));
      y_hi = std::max(y_hi, pt.scores(1));
    }
  const auto pad = [](double& lo, double& hi) {
    const double m = 0.08 * (hi - lo);
    lo -= m;
    hi += m;
    if (hi - lo < 0.2) {
      const double c = 0.5 * (lo + hi);
      lo = c - 0.1;
      hi = c + 0.1;
    }
  };
  pad(x_lo, x_hi);
  pad(y_lo, y_hi);
  const auto [xa, xb] = svg::NiceRange(x_lo, x_hi, 6);
  const auto [ya, yb] = svg::NiceRange(y_lo, y_hi, 5);
  return {LinearScale{xa, xb, left, left + pw}, LinearScale{ya, yb, top + ph, top}};
}

// Objective-induced directions: Balanced centroid → objective centroid.
void DrawDirections(Writer& w, const PcaReport& p, const Plot& plot, const ConditionPalette& palette) {
  std::map<std::string, Eigen::Vector2d> centroid;
  std::map<std::string, int> count;
  for (const auto& pt : p.points) {
    if (!centroid.count(pt.condition)) centroid[pt.condition] = Eigen::Vector2d::Zero();
    centroid[pt.condition] += Eigen::Vector2d(pt.scores(0), pt.scores(1));
    ++count[pt.condition];
  }
  w.Open("g", {{"class", "directions"}});
  const std::string& balanced = p.conditions.front();
  if (count[balanced] > 0) {
    const Eigen::Vector2d b = centroid[balanced] / count[balanced];
    for (const auto& [k, condition] : p.condition_of) {
      if (count[condition] == 0 || !p.directions.count(k)) continue;
      const Eigen::Vector3d dk = p.components.transpose() * p.directions.at(k);
      const Eigen::Vector2d e = b + dk.head<2>();
      const double x0 = plot.x(b(0)), y0 = plot.y(b(1)), x1 = plot.x(e(0)), y1 = plot.y(e(1));
      const double len = std::hypot(x1 - x0, y1 - y0);
      if (!(len > 8)) continue;
      const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
      const std::string c = palette.Colour(condition);
      w.Element("line", {{"x1", x0}, {"y1", y0}, {"x2", x1 - 7 * ux}, {"y2", y1 - 7 * uy}, {"stroke", c},
                         {"stroke-width", 1.6}, {"stroke-opacity", 0.85}});
      w.Element("path",
                {{"d", fmt::format("M{} {}L{} {}L{} {}Z", Num(x1), Num(y1), Num(x1 - 9 * ux - 4 * uy),
                                   Num(y1 - 9 * uy + 4 * ux), Num(x1 - 9 * ux + 4 * uy), Num(y1 - 9 * uy - 4 * ux))},
                 {"fill", c}},
                fmt::format("direction {} − balanced (mean over contexts)", k));
    }
  }
  w.Close();
}

void DrawPoints(Writer& w, const PcaReport& p, const Plot& plot, const ReportData& d) {
  w.Open("g", {{"class", "points"}});
  auto draw = [&](const PcaReport::Point& pt, bool hollow) {
    if (!Finite(pt.scores(0)) || !Finite(pt.scores(1))) return;
    const std::string c = d.palette.Colour(pt.condition);
    const CellMeans* cell = FindCell(d.table1.cells, pt.context, pt.condition);
    const std::string tip = fmt::format(
        "{} / {}: PC1 {:.3f}, PC2 {:.3f}; mean v_x {:.3f} m/s, ω_z {:.3f} rad/s, h_body {:.3f} m", pt.context,
        pt.condition, pt.scores(0), pt.scores(1), cell ? cell->mean_action(0) : NAN,
        cell ? cell->mean_action(1) : NAN, cell ? cell->mean_action(2) : NAN);
    w.Element("path",
              {{"d", MarkerPath(d.palette.Shape(pt.condition), plot.x(pt.scores(0)),
                                plot.y(pt.scores(1)), 5.5)},
               {"fill", hollow ? "#ffffff" : c}, {"fill-opacity", hollow ? 1.0 : 0.85},
               {"stroke", hollow ? c : "#ffffff"}, {"stroke-width", hollow ? 1.6 : 0.8},
               {"class", hollow ? "pt projected" : "pt"}, {"data-condition", pt.condition},
               {"data-context", pt.context}},
              tip);
  };
  for (const auto& pt : p.projected) draw(pt, true);
  for (const auto& pt : p.points) draw(pt, false);
  w.Close();
}

// Right panel: PC1 loading as bars, explained variance, cosines.
void DrawLoadingPanel(Writer& w, const PcaReport& p, double rx, double rw, double top) {
  w.Open("g", {{"class", "loading"}});
  w.Text(rx, top + 4, "PC1 loading", {{"font-weight", "bold"}});
  const LinearScale lx{-1.0, 1.0, rx + 52, rx + rw - 52};
  const char* names[3] = {"v̂_{x}", "ω̂_{z}", "ĥ_{body}"};
  for (int i = 0; i < 3; ++i) {
    const double yy = top + 26 + 26.0 * i;
    const double v = p.pc1(i);
    w.Text(rx, yy + 12, names[i]);
    w.Element("rect", {{"x", std::min(lx(0), lx(v))}, {"y", yy}, {"width", std::abs(lx(v) - lx(0))}, {"height", 16},
                       {"fill", "#555555"}, {"class", "loading-bar"}},
              fmt::format("{} loading {:.3f}", names[i], v));
    w.Text(rx + rw, yy + 12, fmt::format("{:.3f}", v), {{"font-size", "11"}, {"text-anchor", "end"}});
  }
  w.Element("line", {{"x1", lx(0)}, {"x2", lx(0)}, {"y1", top + 20}, {"y2", top + 26 + 78}, {"stroke", kInk}});
  w.Element("line", {{"x1", lx(-1)}, {"x2", lx(1)}, {"y1", top + 106}, {"y2", top + 106}, {"stroke", "#999999"}});
  w.Text(lx(-1), top + 119, "−1", {{"font-size", "10"}, {"fill", kMuted}, {"text-anchor", "middle"}});
  w.Text(lx(0), top + 119, "0", {{"font-size", "10"}, {"fill", kMuted}, {"text-anchor", "middle"}});
  w.Text(lx(1), top + 119, "+1", {{"font-size", "10"}, {"fill", kMuted}, {"text-anchor", "middle"}});
  w.Text(rx, top + 138, "sign rule: v̂_{x} entry ≥ 0", {{"font-size", "11"}, {"fill", kMuted}});
  double yy = top + 170;
  w.Text(rx, yy, "explained variance", {{"font-weight", "bold"}});
  for (int i = 0; i < 3; ++i)
    w.Text(rx, yy + 18 * (i + 1), fmt::format("PC{}  {:.2f} %", i + 1, 100 * p.explained_ratio(i)));
  yy += 98;
  w.Text(rx, yy, "cosines of directions vs Balanced", {{"font-weight", "bold"}});
  w.Text(rx, yy + 18, fmt::format("cos(M, S) = {:.3f}", p.cos_m_s));
  w.Text(rx, yy + 36, fmt::format("cos(M, E) = {:.3f}", p.cos_m_e));
  w.Text(rx, yy + 54, fmt::format("cos(S, E) = {:.3f}", p.cos_s_e));
  w.Close();
}

std::string BoundsNote(const ActionBounds& bounds) {
  return fmt::format(
      "v̂_{{x}}, ω̂_{{z}}, ĥ_{{body}}: v_{{x}} ∈ [{}, {}] m/s, ω_{{z}} ∈ [{}, {}] rad/s, h_{{body}} ∈ [{}, {}] m, each "
      "mapped linearly to [−1, 1]",
      Num(bounds.lower(0)), Num(bounds.upper(0)), Num(bounds.lower(1)), Num(bounds.upper(1)), Num(bounds.lower(2)),
      Num(bounds.upper(2)));
}

std::string PcaCaption(const PcaReport& p) {
  std::string caption = fmt::format(
      "Each marker is one (context, condition): the mean Strategy action over the episode's decisions, each "
      "component normalised to [−1, 1] over the policy bounds, projected on the first two principal components of "
      "the {} points of the four conditioned anchors (Balanced, Motion, Stability, Energy). Arrows run from the "
      "Balanced centroid to each objective's centroid: the objective-induced directions whose cosines are listed "
      "right. Hollow markers: Fixed, projected on the same components but not part of the fit.",
      p.n_points);
  if (p.centring == PcaCentring::kPerContext)
    caption += fmt::format(
        " Centred per context: each of the {} contexts' mean over the four anchors is subtracted before the fit (and "
        "from Fixed before projecting), so what remains is the variation within a context.",
        p.contexts.size());
  return caption;
}

Figure NoPcaFigure(Figure f, const std::string& note) {
  f.caption = "The PCA could not be computed: " + note;
  Writer w(800, 160, f.id, f.title, f.caption);
  Title(w, 12, 22, f.title);
  w.Text(20, 70, f.caption, {{"class", "note"}});
  f.svg = w.Finish();
  return f;
}

}  // namespace

Figure PcaFigure(const ReportData& d, PcaCentring centring) {
  const bool centred = centring == PcaCentring::kPerContext;
  Figure f;
  f.id = centred ? "fig-pca-centred" : "fig-pca";
  f.file = centred ? "fig_pca_centred.svg" : "fig_pca.svg";
  f.title = centred ? "Strategy authority, centred per context: PCA of mean actions [v̂_{x}, ω̂_{z}, ĥ_{body}]"
                    : "Strategy authority: PCA of per-context mean actions [v̂_{x}, ω̂_{z}, ĥ_{body}]";
  if (!d.pca) return NoPcaFigure(f, d.pca_note);
  if (centred && !d.pca->centred) return NoPcaFigure(f, d.pca->centred_note);
  const PcaReport& p = centred ? *d.pca->centred : d.pca->pooled;
  const double W = 800, H = 460;
  const double left = 70, top = 74, pw = 440, ph = 300;
  f.caption = PcaCaption(p);
  Writer w(W, H, f.id, f.title, f.caption);
  Title(w, 12, 22, f.title);
  const Plot plot = ScorePlot(p, left, top, pw, ph);
  std::vector<std::string> legend = p.conditions;
  if (!p.projected.empty()) legend.insert(legend.begin(), p.fixed);
  Legend(w, left, 50, legend, d.palette, Swatch::kMarker, {p.fixed});
  Axis(w, true, plot.y, svg::NiceTicks(plot.y.d0, plot.y.d1, 5), left, left + pw,
       fmt::format("PC2 score ({:.1f} % of variance)", 100 * p.explained_ratio(1)));
  Axis(w, false, plot.x, svg::NiceTicks(plot.x.d0, plot.x.d1, 6), top + ph, top,
       fmt::format("PC1 score ({:.1f} % of variance; normalised action units)", 100 * p.explained_ratio(0)));
  if (p.explained_ratio(0) == 0.0)
    w.Text(left + 10, top + 18, "no variation: every (context, condition) has the same mean action",
           {{"class", "note"}, {"fill", "#a00000"}});
  DrawDirections(w, p, plot, d.palette);
  DrawPoints(w, p, plot, d);
  DrawLoadingPanel(w, p, left + pw + 50, W - (left + pw + 50) - 20, top);
  w.Text(left, H - 12, BoundsNote(p.bounds), {{"font-size", "11"}, {"fill", kMuted}});
  f.svg = w.Finish();
  return f;
}

}  // namespace tracer::analysis::fig

// The report's figures, drawn with analysis/svg.h from ReportData. Layout
// constants are in pixels (SVG user units); data are in their own units
// (metres, counts, dimensionless costs), mapped by LinearScale.

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include "analysis/report.h"
#include "analysis/svg.h"

namespace tracer::analysis {

namespace {

using svg::Attr;
using svg::Attrs;
using svg::LinearScale;
using svg::Num;
using svg::Writer;

constexpr const char* kInk = "#222222";
constexpr const char* kGrid = "#e3e3e3";
constexpr const char* kMuted = "#666666";
// Paul Tol's bright/muted colours for the two Table I bar kinds (distinct
// from the condition colours, so a bar is never mistaken for a condition).
constexpr const char* kRewardColour = "#332288";
constexpr const char* kPhysicalColour = "#88CCEE";

// Okabe & Ito (2008), "Color Universal Design".
const std::vector<std::pair<std::string, std::string>> kNamedColours = {
    {"fixed", "#000000"}, {"balanced", "#0072B2"}, {"motion", "#D55E00"}, {"stability", "#009E73"},
    {"energy", "#E69F00"}};
const std::vector<std::string> kSpareColours = {"#56B4E9", "#CC79A7", "#F0E442", "#999999"};

bool Finite(double v) { return std::isfinite(v); }

int TickDecimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 2;
  const double step = std::abs(ticks[1] - ticks[0]);
  for (int d = 0; d <= 6; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 6;
}

// Axis with ticks, tick labels, gridlines across the plot and a label.
void AxisLeft(Writer& w, const LinearScale& y, const std::vector<double>& ticks, double x0, double x1,
              const std::string& label) {
  const int dec = TickDecimals(ticks);
  w.Open("g", {{"class", "axis axis-y"}});
  for (double t : ticks) {
    const double py = y(t);
    w.Element("line", {{"x1", x0}, {"x2", x1}, {"y1", py}, {"y2", py}, {"stroke", t == 0.0 ? "#bbbbbb" : kGrid}});
    w.Element("line", {{"x1", x0 - 4}, {"x2", x0}, {"y1", py}, {"y2", py}, {"stroke", kInk}});
    w.Text(x0 - 6, py + 4, Num(t, dec), {{"text-anchor", "end"}, {"font-size", "11"}});
  }
  w.Element("line", {{"x1", x0}, {"x2", x0}, {"y1", y.r0}, {"y2", y.r1}, {"stroke", kInk}});
  const double mid = 0.5 * (y.r0 + y.r1);
  w.Text(x0 - 44, mid, label,
         {{"text-anchor", "middle"}, {"transform", fmt::format("rotate(-90 {} {})", Num(x0 - 44, 1), Num(mid, 1))}});
  w.Close();
}

void AxisBottom(Writer& w, const LinearScale& x, const std::vector<double>& ticks, double y0, double y1,
                const std::string& label) {
  const int dec = TickDecimals(ticks);
  w.Open("g", {{"class", "axis axis-x"}});
  for (double t : ticks) {
    const double px = x(t);
    w.Element("line", {{"x1", px}, {"x2", px}, {"y1", y1}, {"y2", y0}, {"stroke", t == 0.0 ? "#bbbbbb" : kGrid}});
    w.Element("line", {{"x1", px}, {"x2", px}, {"y1", y0}, {"y2", y0 + 4}, {"stroke", kInk}});
    w.Text(px, y0 + 16, Num(t, dec), {{"text-anchor", "middle"}, {"font-size", "11"}});
  }
  w.Element("line", {{"x1", x.r0}, {"x2", x.r1}, {"y1", y0}, {"y2", y0}, {"stroke", kInk}});
  w.Text(0.5 * (x.r0 + x.r1), y0 + 34, label, {{"text-anchor", "middle"}});
  w.Close();
}

void Title(Writer& w, double x, double y, const std::string& text) {
  w.Text(x, y, text, {{"font-size", "14"}, {"font-weight", "bold"}, {"fill", kInk}});
}

// Marker shapes per condition: colour is never the only cue.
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

int ConditionShape(const std::string& condition, const std::vector<std::string>& all) {
  static const std::vector<std::string> known = {"fixed", "balanced", "motion", "stability", "energy"};
  const auto it = std::find(known.begin(), known.end(), condition);
  if (it != known.end()) return static_cast<int>(it - known.begin());
  const auto jt = std::find(all.begin(), all.end(), condition);
  return 5 + static_cast<int>(jt - all.begin());
}

std::string Dash(const std::string& condition) {
  if (condition == "fixed") return "7 3";
  if (condition == "motion") return "10 3 2 3";
  if (condition == "stability") return "3 2";
  if (condition == "energy") return "12 4";
  return "";
}

// One row of legend entries starting at (x, y); returns the x after the last.
enum class Swatch { kBox, kLine, kMarker };
double Legend(Writer& w, double x, double y, const std::vector<std::string>& conditions,
              const std::vector<std::string>& all, Swatch kind, const std::set<std::string>& hollow = {}) {
  w.Open("g", {{"class", "legend"}});
  for (const std::string& k : conditions) {
    const std::string c = ConditionColour(k, all);
    if (kind == Swatch::kBox) {
      w.Element("rect", {{"x", x}, {"y", y - 9}, {"width", 12}, {"height", 12}, {"fill", c}});
    } else if (kind == Swatch::kLine) {
      Attrs a = {{"x1", x - 4}, {"x2", x + 18}, {"y1", y - 3}, {"y2", y - 3}, {"stroke", c}, {"stroke-width", 2.5}};
      if (!Dash(k).empty()) a.push_back({"stroke-dasharray", Dash(k)});
      w.Element("line", a);
      x += 6;
    } else {
      const bool h = hollow.count(k) > 0;
      w.Element("path", {{"d", MarkerPath(ConditionShape(k, all), x + 6, y - 3, 5)}, {"fill", h ? "#ffffff" : c},
                         {"stroke", h ? c : "#ffffff"}, {"stroke-width", h ? 1.6 : 0.8}});
    }
    w.Text(x + 17, y + 1, k);
    x += 17 + svg::TextWidth(k) + 22;
  }
  w.Close();
  return x;
}

const CellMeans* FindCell(const Table1& t, const std::string& ctx, const std::string& k) {
  const auto it = t.cells.find(ctx);
  if (it == t.cells.end()) return nullptr;
  const auto jt = it->second.find(k);
  return jt == it->second.end() ? nullptr : &jt->second;
}

// A quantity's name in the SVG label markup (svg.h): C̄_{M}.
std::string SvgLabel(const std::string& q) { return QuantityLabel(q, "_{", "}"); }

std::string Capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

std::string PValue(double p) { return p >= 0.0001 ? fmt::format("p = {:.4f}", p) : fmt::format("p = {:.1e}", p); }

// ---- (a) Table I -----------------------------------------------------------

Figure Table1Figure(const ReportData& d) {
  const Table1& t = d.table1;
  struct Bar { const Comparison* c; bool reward; };
  struct Group { std::string label; std::vector<Bar> bars; };
  std::vector<Group> groups;
  int n_max = 1, n_bars = 0;
  for (const ObjectiveRow& r : t.rows) {
    Group g{fmt::format("{} (β^{{{}}})", Capitalised(r.objective), static_cast<char>(std::toupper(r.objective[0]))), {}};
    g.bars.push_back({&r.reward_side, true});
    for (const Comparison& c : r.physical) g.bars.push_back({&c, false});
    for (const Bar& b : g.bars) n_max = std::max(n_max, b.c->n_contexts);
    n_bars += static_cast<int>(g.bars.size());
    groups.push_back(std::move(g));
  }
  const double W = 760, H = 420;
  const double left = 70, right = W - 20, top = 100, bottom = H - 96;
  Figure f;
  f.id = "fig-table1";
  f.file = "fig_table1.svg";
  f.title = fmt::format("Table I: contexts improved relative to Balanced ({} contexts)", t.contexts.size());
  const double tie_band = t.rows.empty() || t.rows[0].physical.empty() ? 0.2 : t.rows[0].physical[0].tie_band;
  f.caption = fmt::format(
      "Per objective i, the dark bar counts contexts where the objective-conditioned policy β^{{(i)}} has a lower "
      "rollout-mean cost C̄_{{i}} than Balanced (reward side, Interface I); the light bars count contexts where the "
      "matching episode outcome J is lower than under Balanced (physical side, Interface II). Hatched: ties "
      "(completion time: |Δ| < {} s, one decision step; other quantities: exactly equal), dropped from the exact "
      "two-sided sign test whose p is printed under each bar. The grey frame is the number of contexts compared.",
      Num(tie_band, 3));
  Writer w(W, H, f.id, f.title, f.caption);
  w.Raw(
      "<defs><pattern id=\"fig-table1-hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#ffffff\"/><line x1=\"0\" y1=\"0\" "
      "x2=\"0\" y2=\"6\" stroke=\"#777777\" stroke-width=\"2.5\"/></pattern></defs>\n");
  Title(w, 12, 22, f.title);
  // Legend.
  {
    w.Open("g", {{"class", "legend"}});
    double x = left;
    const std::vector<std::pair<std::string, std::string>> items = {
        {kRewardColour, "reward side: C̄_{i}(β^{(i)}) < C̄_{i}(β_{bal})"},
        {kPhysicalColour, "physical outcome J lower"},
        {"url(#fig-table1-hatch)", "tie"}};
    for (const auto& [fill, label] : items) {
      w.Element("rect", {{"x", x}, {"y", 40}, {"width", 14}, {"height", 14}, {"fill", fill}, {"stroke", kMuted},
                         {"stroke-width", 0.6}});
      w.Text(x + 20, 52, label);
      x += 20 + svg::TextWidth(label) + 28;
    }
    w.Close();
  }
  const std::vector<double> ticks = n_max <= 12 ? [&] {
    std::vector<double> v;
    for (int i = 0; i <= n_max; ++i) v.push_back(i);
    return v;
  }() : svg::NiceTicks(0, n_max, 6);
  const LinearScale y{0.0, std::max<double>(n_max, ticks.back()), bottom, top};
  AxisLeft(w, y, ticks, left, right, "contexts (count)");
  // Slots: one per bar, one empty slot between groups.
  const double slots = n_bars + static_cast<double>(groups.size()) - 1 + 1.0;
  const double slot = (right - left) / slots;
  double cx = left + slot;  // centre of the first bar
  w.Open("g", {{"class", "bars"}});
  for (const Group& g : groups) {
    const double g_start = cx;
    for (const Bar& b : g.bars) {
      const Comparison& c = *b.c;
      const double bw = slot * 0.72;
      const double x0 = cx - bw / 2;
      w.Element("rect", {{"x", x0 - 2}, {"y", y(c.n_contexts)}, {"width", bw + 4},
                         {"height", y(0) - y(c.n_contexts)}, {"fill", "#f4f4f4"}, {"stroke", "#b0b0b0"},
                         {"class", "frame"}});
      const std::string tip = fmt::format("{} vs balanced, {}: lower in {}/{}, higher in {}, ties {}; {}",
                                          c.candidate, SvgLabel(c.quantity), c.better, c.n_contexts, c.worse,
                                          c.ties, PValue(c.p_value));
      w.Element("rect",
                {{"x", x0}, {"y", y(c.better)}, {"width", bw}, {"height", y(0) - y(c.better)},
                 {"fill", b.reward ? kRewardColour : kPhysicalColour}, {"stroke", b.reward ? kRewardColour : "#3a7c99"},
                 {"class", "bar"}, {"data-kind", b.reward ? "reward" : "physical"}, {"data-quantity", c.quantity},
                 {"data-better", std::to_string(c.better)}},
                tip);
      if (c.ties > 0)
        w.Element("rect", {{"x", x0}, {"y", y(c.better + c.ties)}, {"width", bw},
                           {"height", y(c.better) - y(c.better + c.ties)}, {"fill", "url(#fig-table1-hatch)"},
                           {"stroke", "#777777"}, {"class", "ties"}},
                  fmt::format("{} ties", c.ties));
      const double label_y = y(std::max(c.n_contexts, c.better + c.ties)) - 6;
      w.Text(cx, label_y, fmt::format("{}/{}", c.better, c.n_contexts),
             {{"text-anchor", "middle"}, {"font-weight", "bold"}});
      if (c.ties > 0)
        w.Text(cx, label_y - 15, fmt::format("{} tie{}", c.ties, c.ties == 1 ? "" : "s"),
               {{"text-anchor", "middle"}, {"font-size", "10"}, {"fill", kMuted}});
      w.Text(cx, bottom + 16, SvgLabel(c.quantity), {{"text-anchor", "middle"}, {"font-size", "11"}});
      w.Text(cx, bottom + 30, PValue(c.p_value), {{"text-anchor", "middle"}, {"font-size", "10"}, {"fill", kMuted}});
      cx += slot;
    }
    const double g_end = cx - slot;
    w.Element("line", {{"x1", g_start - slot * 0.4}, {"x2", g_end + slot * 0.4}, {"y1", bottom + 42},
                       {"y2", bottom + 42}, {"stroke", "#999999"}});
    w.Text(0.5 * (g_start + g_end), bottom + 58, g.label,
           {{"text-anchor", "middle"}, {"font-weight", "bold"}});
    cx += slot;
  }
  w.Close();
  w.Text(left, H - 12,
         "reward side = Interface I (β → Θ); physical outcome = Interface II (Θ → J); lower is better for every "
         "quantity",
         {{"font-size", "11"}, {"fill", kMuted}});
  f.svg = w.Finish();
  return f;
}

// ---- (b) PCA -----------------------------------------------------------------

Figure PcaFigure(const ReportData& d) {
  Figure f;
  f.id = "fig-pca";
  f.file = "fig_pca.svg";
  f.title = "Strategy authority: PCA of per-context mean actions [v̂_{x}, ω̂_{z}, ĥ_{body}]";
  const double W = 800, H = 460;
  const double left = 70, top = 74, pw = 440, ph = 300;
  if (!d.pca) {
    f.caption = "The PCA could not be computed: " + d.pca_note;
    Writer w(W, 160, f.id, f.title, f.caption);
    Title(w, 12, 22, f.title);
    w.Text(20, 70, f.caption, {{"class", "note"}});
    f.svg = w.Finish();
    return f;
  }
  const PcaReport& p = *d.pca;
  f.caption = fmt::format(
      "Each marker is one (context, condition): the mean Strategy action over the episode's decisions, each "
      "component normalised to [−1, 1] over the policy bounds, projected on the first two principal components of "
      "the {} points of the four conditioned anchors (Balanced, Motion, Stability, Energy). Arrows run from the "
      "Balanced centroid to each objective's centroid: the objective-induced directions whose cosines are listed "
      "right. Hollow markers: Fixed, projected on the same components but not part of the fit.",
      p.n_points);
  Writer w(W, H, f.id, f.title, f.caption);
  Title(w, 12, 22, f.title);
  // Fixed, projected.
  std::vector<PcaReport::Point> projected;
  for (const std::string& ctx : d.table1.contexts)
    if (const CellMeans* c = FindCell(d.table1, ctx, kFixedCondition)) {
      const Eigen::Vector3d a = NormalizeAction(c->mean_action, ActionBounds{});
      projected.push_back({ctx, kFixedCondition, a, p.components.transpose() * (a - p.mean)});
    }
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  const std::vector<const std::vector<PcaReport::Point>*> sets = {&p.points, &projected};
  for (const auto* set : sets)
    for (const auto& pt : *set) {
      if (!Finite(pt.scores(0)) || !Finite(pt.scores(1))) continue;
      x_lo = std::min(x_lo, pt.scores(0));
      x_hi = std::max(x_hi, pt.scores(0));
      y_lo = std::min(y_lo, pt.scores(1));
      y_hi = std::max(y_hi, pt.scores(1));
    }
  // 8 % margins, and at least 0.2 normalised units so a degenerate cloud
  // (every mean action equal) still gets a readable axis.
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
  const LinearScale x{xa, xb, left, left + pw};
  const LinearScale y{ya, yb, top + ph, top};
  std::vector<std::string> legend = p.conditions;
  if (!projected.empty()) legend.insert(legend.begin(), kFixedCondition);
  Legend(w, left, 50, legend, d.conditions, Swatch::kMarker, {kFixedCondition});
  AxisLeft(w, y, svg::NiceTicks(ya, yb, 5), left, left + pw,
           fmt::format("PC2 score ({:.1f} % of variance)", 100 * p.explained_ratio(1)));
  AxisBottom(w, x, svg::NiceTicks(xa, xb, 6), top + ph, top,
             fmt::format("PC1 score ({:.1f} % of variance; normalised action units)", 100 * p.explained_ratio(0)));
  if (p.explained_ratio(0) == 0.0)
    w.Text(left + 10, top + 18, "no variation: every (context, condition) has the same mean action",
           {{"class", "note"}, {"fill", "#a00000"}});
  // Objective-induced directions: Balanced centroid → objective centroid.
  std::map<std::string, Eigen::Vector2d> centroid;
  std::map<std::string, int> count;
  for (const auto& pt : p.points) {
    if (!centroid.count(pt.condition)) centroid[pt.condition] = Eigen::Vector2d::Zero();
    centroid[pt.condition] += Eigen::Vector2d(pt.scores(0), pt.scores(1));
    ++count[pt.condition];
  }
  w.Open("g", {{"class", "directions"}});
  if (count["balanced"] > 0) {
    const Eigen::Vector2d b = centroid["balanced"] / count["balanced"];
    for (const char* k : {"motion", "stability", "energy"}) {
      if (count[k] == 0 || !p.directions.count(k)) continue;
      const Eigen::Vector3d dk = p.components.transpose() * p.directions.at(k);
      const Eigen::Vector2d e = b + dk.head<2>();
      const double x0 = x(b(0)), y0 = y(b(1)), x1 = x(e(0)), y1 = y(e(1));
      const double len = std::hypot(x1 - x0, y1 - y0);
      if (!(len > 8)) continue;
      const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
      const std::string c = ConditionColour(k, d.conditions);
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
  w.Open("g", {{"class", "points"}});
  auto draw = [&](const PcaReport::Point& pt, bool hollow) {
    if (!Finite(pt.scores(0)) || !Finite(pt.scores(1))) return;
    const std::string c = ConditionColour(pt.condition, d.conditions);
    const CellMeans* cell = FindCell(d.table1, pt.context, pt.condition);
    const std::string tip = fmt::format(
        "{} / {}: PC1 {:.3f}, PC2 {:.3f}; mean v_x {:.3f} m/s, ω_z {:.3f} rad/s, h_body {:.3f} m", pt.context,
        pt.condition, pt.scores(0), pt.scores(1), cell ? cell->mean_action(0) : NAN,
        cell ? cell->mean_action(1) : NAN, cell ? cell->mean_action(2) : NAN);
    w.Element("path",
              {{"d", MarkerPath(ConditionShape(pt.condition, d.conditions), x(pt.scores(0)), y(pt.scores(1)), 5.5)},
               {"fill", hollow ? "#ffffff" : c}, {"fill-opacity", hollow ? 1.0 : 0.85}, {"stroke", hollow ? c : "#ffffff"},
               {"stroke-width", hollow ? 1.6 : 0.8}, {"class", hollow ? "pt projected" : "pt"},
               {"data-condition", pt.condition}, {"data-context", pt.context}},
              tip);
  };
  for (const auto& pt : projected) draw(pt, true);
  for (const auto& pt : p.points) draw(pt, false);
  w.Close();
  // Right panel: PC1 loading, explained variance, cosines.
  const double rx = left + pw + 50, rw = W - rx - 20;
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
  const ActionBounds bounds;
  w.Text(left, H - 12,
         fmt::format("v̂_{{x}}, ω̂_{{z}}, ĥ_{{body}}: v_{{x}} ∈ [{}, {}] m/s, ω_{{z}} ∈ [{}, {}] rad/s, h_{{body}} ∈ "
                     "[{}, {}] m, each mapped linearly to [−1, 1]",
                     Num(bounds.lower(0)), Num(bounds.upper(0)), Num(bounds.lower(1)), Num(bounds.upper(1)),
                     Num(bounds.lower(2)), Num(bounds.upper(2))),
         {{"font-size", "11"}, {"fill", kMuted}});
  f.svg = w.Finish();
  return f;
}

// ---- (c) per-context cost bars -------------------------------------------------

Figure CostBarsFigure(const ReportData& d) {
  const Table1& t = d.table1;
  const std::vector<std::string>& conds = d.conditions;
  const double left = 78, panel_h = 150, gap = 52, top0 = 74;
  const double n_ctx = static_cast<double>(std::max<std::size_t>(t.contexts.size(), 1));
  // Fill at least 760 px; bars never thinner than 13 px.
  const double group_w =
      std::max({60.0, 13.0 * static_cast<double>(conds.size()) + 22.0, (760.0 - left - 20) / n_ctx});
  const double W = std::max(760.0, left + group_w * n_ctx + 20);
  const double H = top0 + 3 * (panel_h + gap) + 10;
  Figure f;
  f.id = "fig-costs";
  f.file = "fig_costs.svg";
  f.title = "Rollout-mean costs C̄_{M}, C̄_{S}, C̄_{E} per context and condition";
  f.caption =
      "Bars: the rollout-mean cost C̄_{i} = (1/N) Σ_{t} C_{i,t} of each (context, condition), averaged over repeats "
      "(dimensionless; lower is better). These are the values every reward-side count of Table I compares: "
      "objective i improves in a context when its own bar is below Balanced's. A cross marks a cell without a "
      "completed episode.";
  Writer w(W, H, f.id, f.title, f.caption);
  Title(w, 12, 22, f.title);
  Legend(w, left, 50, conds, conds, Swatch::kBox);
  const std::vector<std::pair<std::string, std::string>> costs = {
      {"cbar_m", "C̄_{M} (motion)"}, {"cbar_s", "C̄_{S} (stability)"}, {"cbar_e", "C̄_{E} (energy)"}};
  for (std::size_t pi = 0; pi < costs.size(); ++pi) {
    const auto& [q, label] = costs[pi];
    const double top = top0 + static_cast<double>(pi) * (panel_h + gap);
    auto value = [&](const CellMeans& c) { return q == "cbar_m" ? c.cbar_m : q == "cbar_s" ? c.cbar_s : c.cbar_e; };
    double lo = 0, hi = 0;
    for (const auto& ctx : t.contexts)
      for (const auto& k : conds)
        if (const CellMeans* c = FindCell(t, ctx, k); c && Finite(value(*c))) {
          lo = std::min(lo, value(*c));
          hi = std::max(hi, value(*c));
        }
    if (hi == lo) hi = lo + 1.0;
    const auto [a, b] = svg::NiceRange(lo, hi, 4);
    const LinearScale y{a, b, top + panel_h, top};
    const double right = left + group_w * static_cast<double>(t.contexts.size());
    w.Open("g", {{"class", "panel"}, {"data-cost", q}});
    AxisLeft(w, y, svg::NiceTicks(a, b, 4), left, right, label);
    for (std::size_t ci = 0; ci < t.contexts.size(); ++ci) {
      const std::string& ctx = t.contexts[ci];
      const double gx = left + group_w * static_cast<double>(ci) + 11;
      const double bw = (group_w - 22) / static_cast<double>(std::max<std::size_t>(conds.size(), 1));
      for (std::size_t ki = 0; ki < conds.size(); ++ki) {
        const double bx = gx + bw * static_cast<double>(ki);
        const CellMeans* c = FindCell(t, ctx, conds[ki]);
        if (!c || !Finite(value(*c))) {
          w.Text(bx + bw / 2, y(0) - 3, "×", {{"text-anchor", "middle"}, {"fill", "#a00000"}, {"class", "missing"}});
          continue;
        }
        const double v = value(*c);
        w.Element("rect",
                  {{"x", bx + 0.5}, {"y", std::min(y(v), y(0))}, {"width", std::max(bw - 1.0, 1.0)},
                   {"height", std::max(std::abs(y(0) - y(v)), 0.5)}, {"fill", ConditionColour(conds[ki], conds)},
                   {"class", "bar"}, {"data-context", ctx}, {"data-condition", conds[ki]}},
                  fmt::format("{} / {}: {} = {:.4f} (n = {})", ctx, conds[ki], SvgLabel(q), v, c->n_episodes));
      }
      w.Text(gx + (group_w - 22) / 2, top + panel_h + 15, ctx, {{"text-anchor", "middle"}, {"font-size", "11"}});
    }
    w.Close();
  }
  f.svg = w.Finish();
  return f;
}

// ---- (d) trajectories -------------------------------------------------------------

Figure TrajectoryFigure(const ReportData& d, const std::string& ctx) {
  Figure f;
  f.id = "fig-trajectory-" + svg::SafeId(ctx);
  f.file = "fig_trajectory_" + svg::SafeId(ctx) + ".svg";
  const auto traj_it = d.trajectories.find(ctx);
  static const std::vector<Trajectory> kNone;
  const std::vector<Trajectory>& paths = traj_it == d.trajectories.end() ? kNone : traj_it->second;
  const auto map_it = d.terrains.find(ctx);
  const TerrainMap* map = map_it == d.terrains.end() ? nullptr : &map_it->second;
  std::string describe;
  if (const auto s = d.context_specs.find(ctx); s != d.context_specs.end()) {
    const TerrainContext& c = s->second;
    describe = c.terrain.type == "flat" ? "flat ground" : fmt::format("{} seed {}", c.terrain.type, c.terrain.seed);
    describe += fmt::format(", μ = {}", Num(c.friction, 2));
    if (c.payload_kg > 0) describe += fmt::format(", payload {} kg", Num(c.payload_kg, 2));
  }
  f.title = fmt::format("Context {}: base paths over the terrain", ctx);
  f.caption = fmt::format(
      "Context {} ({}). Lines: the base position (world frame, metres) at the end of every decision of each "
      "completed episode, from the start (white circle) to the last decision (filled marker); the dashed circle is "
      "the goal's success radius. Shading: ground height of the context's terrain, rebuilt from its stored "
      "spec, darker is lower; white is outside the terrain grid.",
      ctx, describe.empty() ? "terrain not stored" : describe);
  // View: the paths, start and goal with a margin, at least 2 m each way.
  const Eigen::Vector2d& start = d.task.p_W_start_m;
  const Eigen::Vector2d& g = d.task.p_W_goal_m;
  double x0 = std::min(start(0), g(0)), x1 = std::max(start(0), g(0));
  double y0 = std::min(start(1), g(1)), y1 = std::max(start(1), g(1));
  for (const Trajectory& tr : paths)
    for (const auto& p : tr.p_W_base_m)
      if (Finite(p(0)) && Finite(p(1))) {
        x0 = std::min(x0, p(0));
        x1 = std::max(x1, p(0));
        y0 = std::min(y0, p(1));
        y1 = std::max(y1, p(1));
      }
  const double margin = 0.6 + d.task.success_radius_m;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  auto widen = [](double& lo, double& hi, double min_w) {
    if (hi - lo < min_w) {
      const double c = 0.5 * (lo + hi);
      lo = c - min_w / 2;
      hi = c + min_w / 2;
    }
  };
  widen(x0, x1, 2.0);
  widen(y0, y1, 2.0);
  const double ex = x1 - x0, ey = y1 - y0;
  const double scale = std::min(460.0 / ex, 340.0 / ey);  // px per metre, equal on both axes
  const double pw = ex * scale, ph = ey * scale;
  const double left = 62, top = 62, cbar_w = 96;
  const double W = std::max(left + pw + cbar_w, 560.0), H = top + ph + 56;
  Writer w(W, H, f.id, f.title, f.caption);
  Title(w, 12, 22, f.title);
  std::vector<std::string> present;
  for (const std::string& k : d.conditions)
    for (const Trajectory& tr : paths)
      if (tr.condition == k) {
        present.push_back(k);
        break;
      }
  Legend(w, left, 46, present, d.conditions, Swatch::kLine);
  const LinearScale x{x0, x1, left, left + pw};
  const LinearScale y{y0, y1, top + ph, top};
  // Height map, downsampled: at most 80 cells along the longer side and no
  // finer than the map's own grid; equal greys merged along each row.
  double h_lo = 0, h_hi = 0;
  w.Open("g", {{"class", "terrain"}, {"shape-rendering", "crispEdges"}});
  if (map && !map->is_flat()) {
    const double cell = std::max(map->spacing_m(), std::max(ex, ey) / 80.0);
    const int nx = std::max(1, static_cast<int>(std::ceil(ex / cell)));
    const int ny = std::max(1, static_cast<int>(std::ceil(ey / cell)));
    const double cx = ex / nx, cy = ey / ny;
    std::vector<double> h(static_cast<std::size_t>(nx) * ny, NAN);
    h_lo = std::numeric_limits<double>::infinity();
    h_hi = -h_lo;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double px = x0 + (i + 0.5) * cx, py = y0 + (j + 0.5) * cy;
        if (!map->Contains(px, py)) continue;
        const double v = map->HeightAt(px, py);
        h[static_cast<std::size_t>(j) * nx + i] = v;
        h_lo = std::min(h_lo, v);
        h_hi = std::max(h_hi, v);
      }
    if (!(h_hi >= h_lo)) h_lo = h_hi = 0;
    const int levels = 24;
    auto level = [&](double v) {
      if (!Finite(v)) return -1;
      if (h_hi == h_lo) return levels / 2;
      return std::clamp(static_cast<int>((v - h_lo) / (h_hi - h_lo) * levels), 0, levels - 1);
    };
    auto grey = [&](int l) {
      const double g = 0.60 + 0.37 * (l + 0.5) / levels;
      return svg::Rgb(g, g, g);
    };
    for (int j = 0; j < ny; ++j) {
      int i = 0;
      while (i < nx) {
        const int l = level(h[static_cast<std::size_t>(j) * nx + i]);
        int k = i + 1;
        while (k < nx && level(h[static_cast<std::size_t>(j) * nx + k]) == l) ++k;
        const double rx = x(x0 + i * cx), ry = y(y0 + (j + 1) * cy);
        w.Element("rect", {{"x", rx, 1}, {"y", ry, 1}, {"width", (k - i) * cx * scale + 0.4, 1},
                           {"height", cy * scale + 0.4, 1}, {"fill", l < 0 ? "#ffffff" : grey(l)}});
        i = k;
      }
    }
    // Colour bar.
    const double bx = left + pw + 22, by0 = top + 14, bh = std::min(ph - 28, 200.0);
    const LinearScale hy{h_lo, h_hi, by0 + bh, by0};
    for (int l = 0; l < levels; ++l)
      w.Element("rect", {{"x", bx}, {"y", by0 + bh * (levels - 1 - l) / levels}, {"width", 14},
                         {"height", bh / levels + 0.4}, {"fill", grey(l)}});
    w.Element("rect", {{"x", bx}, {"y", by0}, {"width", 14}, {"height", bh}, {"fill", "none"}, {"stroke", kInk},
                       {"stroke-width", 0.6}, {"class", "colourbar"}});
    const std::vector<double> ticks = svg::NiceTicks(100 * h_lo, 100 * h_hi, 4);
    const int dec = TickDecimals(ticks);
    for (double tcm : ticks) {
      const double py = hy(tcm / 100);
      if (py < by0 - 0.5 || py > by0 + bh + 0.5) continue;
      w.Element("line", {{"x1", bx + 14}, {"x2", bx + 18}, {"y1", py}, {"y2", py}, {"stroke", kInk}});
      w.Text(bx + 20, py + 4, Num(tcm, dec), {{"font-size", "10"}});
    }
    w.Text(bx - 2, by0 - 6, "height [cm]", {{"font-size", "11"}});
  } else {
    w.Element("rect", {{"x", left}, {"y", top}, {"width", pw}, {"height", ph}, {"fill", "#f0f0f0"}});
    w.Text(left + 8, top + 16,
           map ? "flat ground" : "terrain not rebuilt: " + (d.terrain_notes.count(ctx) ? d.terrain_notes.at(ctx) : ""),
           {{"font-size", "11"}, {"fill", kMuted}, {"class", "note"}});
  }
  w.Close();
  AxisLeft(w, y, svg::NiceTicks(y0, y1, 5), left, left + pw, "y [m]");
  AxisBottom(w, x, svg::NiceTicks(x0, x1, 6), top + ph, top, "x [m]");
  w.Element("rect", {{"x", left}, {"y", top}, {"width", pw}, {"height", ph}, {"fill", "none"}, {"stroke", kInk},
                     {"stroke-width", 0.8}});
  // Goal and start.
  w.Element("circle", {{"cx", x(g(0))}, {"cy", y(g(1))}, {"r", d.task.success_radius_m * scale}, {"fill", "none"},
                       {"stroke", kInk}, {"stroke-dasharray", "4 3"}, {"class", "goal"}},
            fmt::format("goal ({:.2f}, {:.2f}) m, success radius {:.2f} m", g(0), g(1), d.task.success_radius_m));
  w.Element("path", {{"d", fmt::format("M{} {}h10M{} {}v10", Num(x(g(0)) - 5), Num(y(g(1))), Num(x(g(0))),
                                       Num(y(g(1)) - 5))},
                     {"stroke", kInk}, {"stroke-width", 1.5}});
  w.Text(x(g(0)) + 6, y(g(1)) - d.task.success_radius_m * scale - 4, "goal", {{"font-size", "11"}});
  w.Open("g", {{"class", "paths"}, {"fill", "none"}, {"stroke-linejoin", "round"}, {"stroke-linecap", "round"}});
  for (const std::string& k : d.conditions)
    for (const Trajectory& tr : paths) {
      if (tr.condition != k) continue;
      std::string pts = Num(x(start(0)), 1) + "," + Num(y(start(1)), 1);
      int n = 1;
      for (const auto& p : tr.p_W_base_m) {
        if (!Finite(p(0)) || !Finite(p(1))) continue;
        pts += " " + Num(x(p(0)), 1) + "," + Num(y(p(1)), 1);
        ++n;
      }
      const std::string c = ConditionColour(k, d.conditions);
      Attrs a = {{"points", pts},         {"stroke", c},
                 {"stroke-width", 2.2},   {"class", "path"},
                 {"data-condition", k},   {"data-repeat", std::to_string(tr.repeat_index)},
                 {"data-points", std::to_string(n)}};
      if (!Dash(k).empty()) a.push_back({"stroke-dasharray", Dash(k)});
      const Eigen::Vector2d last = tr.p_W_base_m.empty() ? start : tr.p_W_base_m.back();
      w.Element("polyline", a,
                fmt::format("{} repeat {}: {} decisions, outcome {}, last position ({:.2f}, {:.2f}) m", k,
                            tr.repeat_index, tr.p_W_base_m.size(), tr.outcome, last(0), last(1)));
    }
  w.Close();
  w.Element("circle", {{"cx", x(start(0))}, {"cy", y(start(1))}, {"r", 5}, {"fill", "#ffffff"},
                       {"stroke", kInk}, {"stroke-width", 1.5}, {"class", "start"}},
            "start");
  w.Open("g", {{"class", "ends"}});
  for (const std::string& k : d.conditions)
    for (const Trajectory& tr : paths) {
      if (tr.condition != k || tr.p_W_base_m.empty()) continue;
      const Eigen::Vector2d& e = tr.p_W_base_m.back();
      if (!Finite(e(0)) || !Finite(e(1))) continue;
      w.Element("path", {{"d", MarkerPath(ConditionShape(k, d.conditions), x(e(0)), y(e(1)), 4.5)},
                         {"fill", ConditionColour(k, d.conditions)}, {"stroke", "#ffffff"}, {"stroke-width", 0.8},
                         {"class", "end"}},
                fmt::format("{} repeat {}: end, outcome {}", k, tr.repeat_index, tr.outcome));
    }
  w.Close();
  if (paths.empty())
    w.Text(left + 8, top + ph - 10, "no completed episode in this context", {{"class", "note"}, {"fill", "#a00000"}});
  f.svg = w.Finish();
  return f;
}

}  // namespace

std::string ConditionColour(const std::string& condition, const std::vector<std::string>& all_conditions) {
  for (const auto& [name, colour] : kNamedColours)
    if (name == condition) return colour;
  int spare = 0;
  for (const std::string& k : all_conditions) {
    if (k == condition) break;
    if (std::none_of(kNamedColours.begin(), kNamedColours.end(), [&](const auto& p) { return p.first == k; }))
      ++spare;
  }
  return kSpareColours[static_cast<std::size_t>(spare) % kSpareColours.size()];
}

std::vector<Figure> BuildFigures(const ReportData& data) {
  std::vector<Figure> figs = {Table1Figure(data), PcaFigure(data), CostBarsFigure(data)};
  std::set<std::string> used;
  for (const std::string& ctx : data.table1.contexts) {
    Figure f = TrajectoryFigure(data, ctx);
    // Names that differ only in characters SafeId replaces still get distinct files.
    const std::string base_id = f.id, base_file = f.file.substr(0, f.file.size() - 4);
    for (int i = 2; used.count(f.id); ++i) {
      f.id = base_id + "-" + std::to_string(i);
      f.file = base_file + "_" + std::to_string(i) + ".svg";
    }
    if (f.id != base_id) {
      // The SVG root and every inner id carry the figure id as prefix.
      std::string& s = f.svg;
      for (std::size_t pos = 0; (pos = s.find(base_id, pos)) != std::string::npos; pos += f.id.size())
        s.replace(pos, base_id.size(), f.id);
    }
    used.insert(f.id);
    figs.push_back(std::move(f));
  }
  return figs;
}

}  // namespace tracer::analysis

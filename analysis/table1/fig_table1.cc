// (a) Table I as grouped bars: per objective the reward-side count and the
// physical-outcome counts, ties hatched, the compared contexts as a frame.

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

#include "analysis/common/figure_kit.h"

namespace tracer::analysis::fig {

namespace {

using svg::LinearScale;
using svg::Num;
using svg::Writer;

// Paul Tol's bright/muted colours for the two Table I bar kinds (distinct
// from the condition colours, so a bar is never mistaken for a condition).
constexpr const char* kRewardColour = "#332288";
constexpr const char* kPhysicalColour = "#88CCEE";

struct Bar {
  const Comparison* c;
  bool reward;
};
struct Group {
  std::string label;
  std::vector<Bar> bars;
};

std::vector<Group> Groups(const Table1& t) {
  std::vector<Group> groups;
  for (const ObjectiveRow& r : t.rows) {
    Group g{fmt::format("{} (β^{{{}}})", Capitalised(r.objective), static_cast<char>(std::toupper(r.objective[0]))), {}};
    g.bars.push_back({&r.reward_side, true});
    for (const Comparison& c : r.physical) g.bars.push_back({&c, false});
    groups.push_back(std::move(g));
  }
  return groups;
}

void BarLegend(Writer& w, double left) {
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

// One bar centred at cx, `bw` wide: frame, count, ties, labels under it.
void DrawBar(Writer& w, const Bar& b, const LinearScale& y, double cx, double bw, double bottom) {
  const Comparison& c = *b.c;
  const double x0 = cx - bw / 2;
  w.Element("rect", {{"x", x0 - 2}, {"y", y(c.n_contexts)}, {"width", bw + 4}, {"height", y(0) - y(c.n_contexts)},
                     {"fill", "#f4f4f4"}, {"stroke", "#b0b0b0"}, {"class", "frame"}});
  const std::string tip = fmt::format("{} vs balanced, {}: lower in {}/{}, higher in {}, ties {}; {}", c.candidate,
                                      SvgLabel(c.quantity), c.better, c.n_contexts, c.worse, c.ties,
                                      PValue(c.p_value));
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
  w.Text(cx, label_y, fmt::format("{}/{}", c.better, c.n_contexts), {{"text-anchor", "middle"}, {"font-weight", "bold"}});
  if (c.ties > 0)
    w.Text(cx, label_y - 15, fmt::format("{} tie{}", c.ties, c.ties == 1 ? "" : "s"),
           {{"text-anchor", "middle"}, {"font-size", "10"}, {"fill", kMuted}});
  w.Text(cx, bottom + 16, SvgLabel(c.quantity), {{"text-anchor", "middle"}, {"font-size", "11"}});
  w.Text(cx, bottom + 30, PValue(c.p_value), {{"text-anchor", "middle"}, {"font-size", "10"}, {"fill", kMuted}});
}

// The bars in slots of `slot` px, an empty slot between groups; each group
// underlined and named.
void DrawGroups(Writer& w, const std::vector<Group>& groups, const LinearScale& y, double left, double slot,
                double bottom) {
  double cx = left + slot;  // centre of the first bar
  w.Open("g", {{"class", "bars"}});
  for (const Group& g : groups) {
    const double g_start = cx;
    for (const Bar& b : g.bars) {
      DrawBar(w, b, y, cx, slot * 0.72, bottom);
      cx += slot;
    }
    const double g_end = cx - slot;
    w.Element("line", {{"x1", g_start - slot * 0.4}, {"x2", g_end + slot * 0.4}, {"y1", bottom + 42},
                       {"y2", bottom + 42}, {"stroke", "#999999"}});
    w.Text(0.5 * (g_start + g_end), bottom + 58, g.label, {{"text-anchor", "middle"}, {"font-weight", "bold"}});
    cx += slot;
  }
  w.Close();
}

std::string Table1Caption(const Table1& t) {
  const double tie_band = t.rows.empty() || t.rows[0].physical.empty() ? 0.2 : t.rows[0].physical[0].tie_band;
  return fmt::format(
      "Per objective i, the dark bar counts contexts where the objective-conditioned policy β^{{(i)}} has a lower "
      "rollout-mean cost C̄_{{i}} than Balanced (reward side, Interface I); the light bars count contexts where the "
      "matching episode outcome J is lower than under Balanced (physical side, Interface II). Hatched: ties "
      "(completion time: |Δ| < {} s, one decision step; other quantities: exactly equal), dropped from the exact "
      "two-sided sign test whose p is printed under each bar. The grey frame is the number of contexts compared.",
      Num(tie_band, 3));
}

}  // namespace

Figure Table1Figure(const ReportData& d) {
  const Table1& t = d.table1;
  const std::vector<Group> groups = Groups(t);
  int n_max = 1, n_bars = 0;
  for (const Group& g : groups) {
    for (const Bar& b : g.bars) n_max = std::max(n_max, b.c->n_contexts);
    n_bars += static_cast<int>(g.bars.size());
  }
  const double W = 760, H = 420;
  const double left = 70, right = W - 20, top = 100, bottom = H - 96;
  Figure f;
  f.id = "fig-table1";
  f.file = "fig_table1.svg";
  f.title = fmt::format("Table I: contexts improved relative to Balanced ({} contexts)", t.contexts.size());
  f.caption = Table1Caption(t);
  Writer w(W, H, f.id, f.title, f.caption);
  w.Raw(
      "<defs><pattern id=\"fig-table1-hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#ffffff\"/><line x1=\"0\" y1=\"0\" "
      "x2=\"0\" y2=\"6\" stroke=\"#777777\" stroke-width=\"2.5\"/></pattern></defs>\n");
  Title(w, 12, 22, f.title);
  BarLegend(w, left);
  std::vector<double> ticks;
  if (n_max <= 12)
    for (int i = 0; i <= n_max; ++i) ticks.push_back(i);
  else
    ticks = svg::NiceTicks(0, n_max, 6);
  const LinearScale y{0.0, std::max<double>(n_max, ticks.back()), bottom, top};
  Axis(w, true, y, ticks, left, right, "contexts (count)");
  // Slots: one per bar, one empty slot between groups.
  const double slots = n_bars + static_cast<double>(groups.size()) - 1 + 1.0;
  DrawGroups(w, groups, y, left, (right - left) / slots, bottom);
  w.Text(left, H - 12,
         "reward side = Interface I (β → Θ); physical outcome = Interface II (Θ → J); lower is better for every "
         "quantity",
         {{"font-size", "11"}, {"fill", kMuted}});
  f.svg = w.Finish();
  return f;
}

}  // namespace tracer::analysis::fig

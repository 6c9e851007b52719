// (c) Per-context rollout-mean costs: three panels (C̄_M, C̄_S, C̄_E), one
// bar per condition in every context.

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "analysis/common/figure_kit.h"

namespace tracer::analysis::fig {

namespace {

using svg::LinearScale;
using svg::Writer;

struct Layout {
  double left = 78, panel_h = 150, gap = 52, top0 = 74;
  double group_w = 60;
};

// One panel: the axis of `quantity` and a group of bars per context.
void CostPanel(Writer& w, const ReportData& d, const Layout& l, double top, const std::string& q,
               const std::string& label) {
  const Table1& t = d.table1;
  const std::vector<std::string>& conds = d.conditions;
  double lo = 0, hi = 0;
  for (const auto& ctx : t.contexts)
    for (const auto& k : conds)
      if (const CellMeans* c = FindCell(t.cells, ctx, k); c && Finite(QuantityValue(*c, q))) {
        lo = std::min(lo, QuantityValue(*c, q));
        hi = std::max(hi, QuantityValue(*c, q));
      }
  if (hi == lo) hi = lo + 1.0;
  const auto [a, b] = svg::NiceRange(lo, hi, 4);
  const LinearScale y{a, b, top + l.panel_h, top};
  const double right = l.left + l.group_w * static_cast<double>(t.contexts.size());
  w.Open("g", {{"class", "panel"}, {"data-cost", q}});
  Axis(w, true, y, svg::NiceTicks(a, b, 4), l.left, right, label);
  for (std::size_t ci = 0; ci < t.contexts.size(); ++ci) {
    const std::string& ctx = t.contexts[ci];
    const double gx = l.left + l.group_w * static_cast<double>(ci) + 11;
    const double bw = (l.group_w - 22) / static_cast<double>(std::max<std::size_t>(conds.size(), 1));
    for (std::size_t ki = 0; ki < conds.size(); ++ki) {
      const double bx = gx + bw * static_cast<double>(ki);
      const CellMeans* c = FindCell(t.cells, ctx, conds[ki]);
      if (!c || !Finite(QuantityValue(*c, q))) {
        w.Text(bx + bw / 2, y(0) - 3, "×", {{"text-anchor", "middle"}, {"fill", "#a00000"}, {"class", "missing"}});
        continue;
      }
      const double v = QuantityValue(*c, q);
      w.Element("rect",
                {{"x", bx + 0.5}, {"y", std::min(y(v), y(0))}, {"width", std::max(bw - 1.0, 1.0)},
                 {"height", std::max(std::abs(y(0) - y(v)), 0.5)}, {"fill", d.palette.Colour(conds[ki])},
                 {"class", "bar"}, {"data-context", ctx}, {"data-condition", conds[ki]}},
                fmt::format("{} / {}: {} = {:.4f} (n = {})", ctx, conds[ki], SvgLabel(q), v, c->n_episodes));
    }
    w.Text(gx + (l.group_w - 22) / 2, top + l.panel_h + 15, ctx, {{"text-anchor", "middle"}, {"font-size", "11"}});
  }
  w.Close();
}

}  // namespace

Figure CostBarsFigure(const ReportData& d) {
  const std::vector<std::string>& conds = d.conditions;
  Layout l;
  const double n_ctx = static_cast<double>(std::max<std::size_t>(d.table1.contexts.size(), 1));
  // Fill at least 760 px; bars never thinner than 13 px.
  l.group_w = std::max({60.0, 13.0 * static_cast<double>(conds.size()) + 22.0, (760.0 - l.left - 20) / n_ctx});
  const double W = std::max(760.0, l.left + l.group_w * n_ctx + 20);
  const double H = l.top0 + 3 * (l.panel_h + l.gap) + 10;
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
  Legend(w, l.left, 50, conds, d.palette, Swatch::kBox);
  const std::vector<std::pair<std::string, std::string>> costs = {
      {"cbar_m", "C̄_{M} (motion)"}, {"cbar_s", "C̄_{S} (stability)"}, {"cbar_e", "C̄_{E} (energy)"}};
  for (std::size_t pi = 0; pi < costs.size(); ++pi)
    CostPanel(w, d, l, l.top0 + static_cast<double>(pi) * (l.panel_h + l.gap), costs[pi].first, costs[pi].second);
  f.svg = w.Finish();
  return f;
}

}  // namespace tracer::analysis::fig

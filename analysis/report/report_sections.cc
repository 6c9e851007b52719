// The value sections of the report page: PCA, per-context cells,
// trajectories and capability.

#include <fmt/core.h>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "analysis/common/html_kit.h"
#include "analysis/common/svg.h"
#include "analysis/common/text.h"
#include "analysis/compare/compare.h"

namespace tracer::analysis::html {

namespace {

using svg::Escape;

std::string PcaColumn(const PcaReport& p) {
  return fmt::format("{:.2f} % / {:.2f} % / {:.2f} % (PC1 95 % CI {})", 100 * p.explained_ratio(0),
                     100 * p.explained_ratio(1), 100 * p.explained_ratio(2), FormatPercentInterval(p.pc1_share_ci95));
}
std::string LoadingColumn(const PcaReport& p) { return fmt::format("[{:.3f}, {:.3f}, {:.3f}]", p.pc1(0), p.pc1(1), p.pc1(2)); }

void PcaTable(std::string& o, const PcaAnalysis& a) {
  const PcaReport& p = a.pooled;
  const std::string centred_head =
      a.centred ? fmt::format("centred per context ({} contexts)", a.centred->contexts.size()) : "centred per context";
  const std::string centred_var = a.centred ? PcaColumn(*a.centred) : "—";
  const std::string centred_pc1 = a.centred ? LoadingColumn(*a.centred) : "—";
  o += fmt::format("<table>\n<tr><th></th><th>this run, pooled (the paper's)</th><th>this run, {}</th>"
                   "<th class=\"paper\">paper</th></tr>\n",
                   centred_head);
  o += fmt::format("<tr><td>explained variance PC1 / PC2 / PC3</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                   "<td class=\"paper\">96.09 % / 3.68 % / 0.23 %</td></tr>\n",
                   PcaColumn(p), centred_var);
  o += fmt::format("<tr><td>PC1 loading on [v̂<sub>x</sub>, ω̂<sub>z</sub>, ĥ<sub>body</sub>]</td><td class=\"num\">"
                   "{}</td><td class=\"num\">{}</td><td class=\"paper\">[0.688, −0.336, −0.643]</td></tr>\n",
                   LoadingColumn(p), centred_pc1);
  o += fmt::format("<tr><td>cos(M, S), cos(M, E), cos(S, E)</td><td class=\"num\" colspan=\"2\">{:.3f}, {:.3f}, "
                   "{:.3f} (differences within a context: the same in both)</td>"
                   "<td class=\"paper\">0.790, −0.950, −0.940</td></tr>\n</table>\n",
                   p.cos_m_s, p.cos_m_e, p.cos_s_e);
}

}  // namespace

void PcaSection(std::string& o, const ReportData& d, const std::vector<Figure>& figs) {
  o += "<section id=\"pca\">\n<h2>Strategy authority: PCA of mean normalised actions (paper IV-E)</h2>\n";
  if (d.pca) {
    PcaTable(o, *d.pca);
    o += fmt::format("<p>{} (context, condition) points over {}. Sign rule: each component is flipped so that its "
                     "v̂<sub>x</sub> entry is positive (PC1 points towards faster walking). Pooled is the paper's "
                     "PCA, about the grand mean. Centred per context subtracts each context's mean over the four "
                     "anchors first (contexts where all four completed), so a context that slows every condition "
                     "alike does not count as variation the objectives induce.</p>\n",
                     d.pca->pooled.n_points, "Balanced, Motion, Stability and Energy");
    if (!d.pca->centred)
      o += "<p class=\"note\">Centred per context: not computed: " + Escape(d.pca->centred_note) + "</p>\n";
  } else {
    o += "<p class=\"note\">The PCA could not be computed: " + Escape(d.pca_note) + "</p>\n";
  }
  if (const Figure* f = FindFigure(figs, "fig-pca")) FigureHtml(o, *f);
  if (const Figure* f = FindFigure(figs, "fig-pca-centred")) FigureHtml(o, *f);
  o += "</section>\n";
}

namespace {

// (context, condition, quantity) of every cell a Table I count added up.
std::set<std::tuple<std::string, std::string, std::string>> Marked(const Table1& t) {
  std::set<std::tuple<std::string, std::string, std::string>> out;
  for (const ObjectiveRow& r : t.rows) {
    for (const std::string& ctx : r.reward_side.better_contexts) out.emplace(ctx, r.objective, r.cost);
    for (const Comparison& c : r.physical)
      for (const std::string& ctx : c.better_contexts) out.emplace(ctx, r.objective, c.quantity);
  }
  return out;
}

std::string CellRow(const std::string& ctx, const std::string& k, const CellMeans& c,
                    const std::set<std::tuple<std::string, std::string, std::string>>& marked,
                    const ConditionPalette& palette) {
  std::string row = fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td>", Escape(ctx),
                                Swatch(k, palette), c.n_episodes, Escape(OutcomeSummary(c)));
  for (const Quantity& q : Quantities()) {
    const double v = c.*(q.member);
    const bool better = marked.count({ctx, k, std::string(q.name)}) > 0;
    row += fmt::format("<td class=\"num{}\">{}</td>", better ? " better" : "", FixedOrDash(v, q.decimals));
  }
  for (int i = 0; i < 3; ++i) row += "<td class=\"num\">" + FixedOrDash(c.mean_action(i), 3) + "</td>";
  return row + "</tr>\n";
}

}  // namespace

void CostsSection(std::string& o, const ReportData& d, const std::vector<Figure>& figs) {
  const Table1& t = d.table1;
  o += "<section id=\"costs\">\n<h2>Per-context values</h2>\n";
  if (const Figure* f = FindFigure(figs, "fig-costs")) FigureHtml(o, *f);
  o += "<p>Every value behind every count. C̄ (reward side) are means over completed episodes; the physical "
       "outcomes (completion time, RMS attitude, slip, energy) means over the episodes that reached the goal (— when none did). "
       "▼ marks an objective-conditioned cell that a Table I count adds up: its own cost, or its Table I outcome, "
       "lower than Balanced's in a compared context.</p>\n";
  o += "<div class=\"wide\"><table>\n<tr><th>context</th><th>condition</th><th>n</th><th>outcomes</th>";
  static const std::map<std::string, std::string> kUnits = {{"completion_time_s", " [s]"}, {"roll_rms_rad", " [rad]"},
                                                            {"pitch_rms_rad", " [rad]"}, {"attitude_rms_rad", " [rad]"},
                                                            {"slip_m", " [m]"},         {"energy_J", " [J]"}};
  for (const Quantity& q : Quantities()) {
    const auto u = kUnits.find(std::string(q.name));
    o += "<th>" + QuantityHtml(std::string(q.name)) + (u == kUnits.end() ? "" : u->second) + "</th>";
  }
  o += "<th>v̄<sub>x</sub> [m/s]</th><th>ω̄<sub>z</sub> [rad/s]</th><th>h̄<sub>body</sub> [m]</th></tr>\n";
  const auto marked = Marked(t);
  for (const std::string& ctx : t.contexts)
    for (const std::string& k : d.conditions)
      if (const CellMeans* c = FindStoredCell(t.cells, ctx, k)) o += CellRow(ctx, k, *c, marked, d.palette);
  o += "</table></div>\n</section>\n";
}

void TrajectoriesSection(std::string& o, const std::vector<Figure>& figs) {
  o += "<section id=\"trajectories\">\n<h2>Trajectories</h2>\n<p>One plot per context: the base path of every "
       "condition over the context's terrain height map (x forward at the start, metres, equal scale on both "
       "axes).</p>\n<div class=\"grid\">\n";
  for (const Figure& f : figs)
    if (f.id.rfind("fig-trajectory-", 0) == 0) FigureHtml(o, f);
  o += "</div>\n</section>\n";
}

namespace {

void DifficultyTable(std::string& o, const CapabilityReport& r) {
  o += "<table>\n<tr><th>context</th><th>family</th><th>parameter</th><th>difficulty</th><th>note</th></tr>\n";
  for (const std::string& ctx : r.contexts) {
    const ContextDifficulty& d = r.difficulty.at(ctx);
    o += fmt::format("<tr><td>{}</td><td>{}</td><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td></tr>\n",
                     Escape(ctx), Escape(d.family), Escape(d.parameter),
                     std::isfinite(d.difficulty) ? fmt::format("{}", d.difficulty) : "—", Escape(d.note));
  }
  o += "</table>\n";
}

void FamilyTable(std::string& o, const CapabilityFamily& f, const ConditionPalette& palette) {
  o += fmt::format("<h3>{} (<code>{}</code> [{}])</h3>\n<table>\n<tr><th>difficulty</th><th>condition</th>"
                   "<th>contexts</th><th>reached the goal</th><th>success rate</th><th>95 % CI</th><th>C̄<sub>M</sub></th>"
                   "<th>C̄<sub>S</sub></th><th>C̄<sub>E</sub></th></tr>\n",
                   Escape(f.family), Escape(f.parameter), Escape(f.unit));
  for (const CapabilityCurve& c : f.curves)
    for (const CapabilityPoint& p : c.points)
      o += fmt::format("<tr><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}/{}</td>"
                       "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                       "<td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                       p.difficulty, Swatch(c.condition, palette), p.contexts.size(), p.n_goal, p.n_stored,
                       FixedOrDash(p.success_rate, 3), FormatBounds(p.success_ci95), FixedOrDash(p.cbar_m, 4), FixedOrDash(p.cbar_s, 4),
                       FixedOrDash(p.cbar_e, 4));
  o += "</table>\n";
}

}  // namespace

void StrategySection(std::string& o, const StrategyAuthority& s) {
  o += "<section id=\"strategy\">\n<h2>Strategy authority over every component of Θ</h2>\n";
  o += fmt::format("<p>PCA of the {} (context, anchor) mean actions, each component normalised to [−1, 1] over "
                   "the gait action space (<code>docs/training.md</code>). Explained variance:",
                   s.n_points);
  for (int i = 0; i < s.explained_ratio.size(); ++i)
    o += fmt::format(" PC{} {:.1f} %{}{}", i + 1, 100 * s.explained_ratio(i),
                     i == 0 ? " (95 % CI over contexts " + FormatPercentInterval(s.pc1_share_ci95) + ")" : "",
                     i + 1 < s.explained_ratio.size() ? "," : ".");
  o += " Each d<sub>i</sub> entry: the mean over contexts, its 95 % cluster-bootstrap interval and the Holm-adjusted "
       "Wilcoxon p over the table's tests.</p>\n<table><tr><th></th>";
  for (const std::string& c : s.components) o += "<th>" + Escape(c) + "</th>";
  o += "</tr>\n<tr><td>PC1 loading</td>";
  for (int i = 0; i < s.pc1.size(); ++i) o += fmt::format("<td>{:+.3f}</td>", s.pc1(i));
  o += "</tr>\n";
  for (Role role : kObjectiveAnchors) {
    const std::string k = ObjectiveOf(role);
    o += "<tr><td>d<sub>" + k + "</sub> (vs Balanced)</td>";
    const Eigen::VectorXd& d = s.directions.at(k);
    const auto stats = s.direction_stats.find(k);
    for (int i = 0; i < d.size(); ++i) {
      o += fmt::format("<td>{:+.3f}", d(i));
      if (stats != s.direction_stats.end() && static_cast<std::size_t>(i) < stats->second.size()) {
        const PairedComparison& c = stats->second[static_cast<std::size_t>(i)];
        o += fmt::format("<br><small>[{:+.3f}, {:+.3f}], p<sub>Holm</sub> {}</small>", c.ci95[0], c.ci95[1],
                         FormatP(c.holm_p));
      }
      o += "</td>";
    }
    o += "</tr>\n";
  }
  o += fmt::format("</table>\n<p>cos(M, S) = {:.3f}, cos(M, E) = {:.3f}, cos(S, E) = {:.3f}.</p>\n", s.cos_m_s,
                   s.cos_m_e, s.cos_s_e);
  o += "<p>Mean commanded value per condition (share of decisions within 2 % of a bound):</p>\n<table><tr>"
       "<th>condition</th><th>decisions</th>";
  for (const std::string& c : s.components) o += "<th>" + Escape(c) + "</th>";
  o += "</tr>\n";
  for (const auto& u : s.use) {
    o += "<tr><td>" + Escape(u.condition) + "</td><td>" + std::to_string(u.n_decisions) + "</td>";
    for (std::size_t i = 0; i < u.mean.size(); ++i)
      o += fmt::format("<td>{:.3f} ({:.0f} %)</td>", u.mean[i], 100 * u.at_bound[i]);
    o += "</tr>\n";
  }
  o += "</table>\n</section>\n";
}

void ReplaysSection(std::string& o, const ReportData& d) {
  if (d.replays.empty() && d.replays_note.empty()) return;
  o += "<section id=\"replays\">\n<h2>Replays</h2>\n";
  if (d.replays.empty()) {
    o += "<p class=\"note\">No replay pages: " + Escape(d.replays_note) + "</p>\n</section>\n";
    return;
  }
  o += "<p>Each condition's episode in one context, re-simulated from the database's seed and checked against its "
       "stored decisions, in 3-D with Θ and the costs against time (<code>docs/replay.md</code>).</p>\n<ul>\n";
  for (const ReplayLink& l : d.replays)
    if (l.missing.empty())
      o += fmt::format("<li><a href=\"{}\">{} on {}</a> (episode {}, {})</li>\n", Escape(l.page.generic_string()),
                       Escape(l.condition), Escape(l.context), l.episode_id, Escape(l.outcome));
    else
      o += fmt::format("<li>{} on {} (episode {}, {}): <span class=\"note\">no replay: {}</span></li>\n",
                       Escape(l.condition), Escape(l.context), l.episode_id, Escape(l.outcome), Escape(l.missing));
  o += "</ul>\n</section>\n";
}

void DiagnoseSection(std::string& o, const Diagnosis& d) {
  o += "<section id=\"diagnose\">\n<h2>Where a preference is lost (paper V-D)</h2>\n";
  o += fmt::format("<p>{} (context, condition) pairs examined against Balanced: the outcome followed the "
                   "condition's preference τ in {}, was lost in {}. Each lost one is attributed to the first "
                   "interface whose rule holds (<code>docs/analysis.md</code>, “Where a preference is lost”).</p>\n",
                   d.examined, d.preserved, d.entries.size());
  if (d.entries.empty()) {
    o += "</section>\n";
    return;
  }
  o += "<table><tr><th>context</th><th>condition</th><th>interface</th><th>Ω<sub>τ</sub></th><th>Θ shift</th>"
       "<th>at bound</th><th>tracking error (m/s)</th><th>response error</th><th>NMPC failures</th><th>reason</th></tr>\n";
  for (const DiagnosisEntry& e : d.entries) {
    const DiagnosisEvidence& v = e.evidence;
    o += fmt::format("<tr><td>{}</td><td>{}</td><td><b>{}</b></td><td>{:.3f}</td><td>{:.3f}</td><td>{:.0f} %</td>"
                     "<td>{:.3f}</td><td>{}</td><td>{:.1f} %</td><td>{}</td></tr>\n",
                     Escape(e.context), Escape(e.objective), Escape(e.interface), v.omega, v.theta_shift,
                     100 * v.at_bound_share, v.tracking_error_mps,
                     v.response_error ? fmt::format("{:.3f}", *v.response_error) : std::string("—"),
                     100 * v.solver_failure_share, Escape(e.reason));
  }
  o += "</table>\n</section>\n";
}

void InteractionSection(std::string& o, const InteractionReport& r) {
  auto num = [](double v, int d) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, d) : std::string("—"); };
  o += "<section id=\"interaction\">\n<h2>Interaction: how well the response is predicted</h2>\n";
  o += "<p>Mean normalised prediction error per decision (RMS over the six response components of (r̂ − r)/σ; "
       "<code>docs/interaction.md</code>).</p>\n<table><tr><th>context</th>";
  for (const std::string& c : r.conditions) o += "<th>" + Escape(c) + "</th>";
  o += "</tr>\n";
  for (const InteractionContextRow& row : r.contexts) {
    o += "<tr><td>" + Escape(row.context) + "</td>";
    for (const std::string& c : r.conditions)
      o += "<td>" + num(row.mean_error.count(c) ? row.mean_error.at(c) : std::nan(""), 4) + "</td>";
    o += "</tr>\n";
  }
  o += "<tr><th>all decisions</th>";
  for (const std::string& c : r.conditions) o += "<th>" + num(r.mean_error.at(c), 4) + "</th>";
  o += "</tr></table>\n";
  if (!r.against.empty()) {
    const BaselineComparison& c = r.against.front();
    o += fmt::format("<p>{} lower than {} in {}/{} contexts (sign test p {}); mean difference of the context means "
                     "{} (95 % cluster-bootstrap CI over contexts), Wilcoxon p {}.</p>\n",
                     Escape(r.conditions[0]), Escape(c.baseline), c.lower, c.lower + c.higher + c.ties,
                     num(c.sign_p, 4), Escape(FormatInterval(c.first_minus_baseline)),
                     FormatP(c.first_minus_baseline.wilcoxon_p));
  }
  if (r.boundaries > 0) {
    std::string svg = RenderBoundaryFigure(r);
    svg.erase(0, svg.find("<svg"));  // inline: no XML declaration
    o += "<figure>" + svg + "<figcaption>Mean error against the time since the base crossed a patch boundary (" +
         std::to_string(r.boundaries) + " crossings).</figcaption></figure>\n";
  }
  if (!r.probes.empty()) {
    o += "<p>Linear probe of z (condition " + Escape(r.probe_condition) +
         ", leave one context out), R²:</p>\n<table><tr><th>property</th><th>unit</th><th>R²</th></tr>\n";
    for (const ProbeResult& p : r.probes)
      o += "<tr><td>" + Escape(p.property) + "</td><td>" + Escape(p.unit) + "</td><td>" + num(p.r2, 3) +
           "</td></tr>\n";
    o += "</table>\n";
  }
  o += "</section>\n";
}

void CapabilitySection(std::string& o, const CapabilityReport& r, const Figure* fig) {
  o += "<section id=\"capability\">\n<h2>Capability: outcomes against difficulty, per terrain family</h2>\n";
  o += "<p>Each context's terrain family and difficulty, read from its stored spec (the rule: "
       "<code>docs/analysis.md</code>). Success rate: the share of stored episodes that reached the goal; C̄: "
       "means over completed episodes; contexts at one difficulty are pooled.</p>\n";
  DifficultyTable(o, r);
  if (!r.IsSweep())
    o += "<p class=\"note\">No terrain family has two or more difficulty values: this experiment is not a "
         "capability sweep.</p>\n";
  if (fig) FigureHtml(o, *fig);
  for (const CapabilityFamily& f : r.families) FamilyTable(o, f, r.palette);
  o += "</section>\n";
}

}  // namespace tracer::analysis::html

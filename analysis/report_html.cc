// RenderReportHtml: the self-contained page, one function per section.

#include <fmt/core.h>

#include <cmath>
#include <set>

#include "analysis/report.h"
#include "analysis/svg.h"
#include "analysis/text.h"

namespace tracer::analysis {

namespace {

using svg::Escape;

// The paper's numbers (Section IV-C to IV-E, Table I), shown next to ours.
struct PaperRow {
  const char* objective;
  const char* reward;
  const char* argmin;
  const char* p;
  std::vector<std::pair<const char*, const char*>> physical;  // quantity → "k/9 (ties)"
};
const std::vector<PaperRow> kPaper = {
    {"motion", "9/9", "7/9", "0.0039", {{"completion_time_s", "2/9"}}},
    {"stability", "5/9", "1/9", "—", {{"pitch_rms_rad", "1/9"}, {"roll_rms_rad", "4/9"}}},  // p not given
    {"energy", "8/9", "8/9", "0.0391", {{"energy_J", "3/9"}}}};

const PaperRow* Paper(const std::string& objective) {
  for (const PaperRow& r : kPaper)
    if (objective == r.objective) return &r;
  return nullptr;
}

std::string QuantityHtml(const std::string& q) {
  const std::string label = QuantityLabel(q, "<sub>", "</sub>");
  return label == q ? Escape(q) : label;  // an unknown name is text, not markup
}

std::string Swatch(const std::string& k, const std::vector<std::string>& all) {
  return fmt::format("<span class=\"sw\" style=\"background:{}\"></span>{}", ConditionColour(k, all), Escape(k));
}

constexpr const char* kCss = R"CSS(
:root { color-scheme: light; }
body { font-family: "DejaVu Sans", Verdana, "Helvetica Neue", Arial, sans-serif; color: #222; background: #fff;
       max-width: 1120px; margin: 0 auto; padding: 16px 24px 48px; line-height: 1.45; font-size: 15px; }
h1 { font-size: 1.6em; margin: 0.4em 0 0.2em; }
h2 { font-size: 1.25em; margin-top: 1.8em; border-bottom: 2px solid #ddd; padding-bottom: 4px; }
h3 { font-size: 1.05em; margin: 1.2em 0 0.4em; }
table { border-collapse: collapse; margin: 0.6em 0 1em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; }
td { white-space: nowrap; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
table.meta td:first-child { color: #555; }
.paper { color: #555; font-style: italic; }
.better { font-weight: bold; }
.better::after { content: " \25BC"; color: #0072B2; font-size: 0.8em; }
.sw { display: inline-block; width: 0.8em; height: 0.8em; margin-right: 0.35em; vertical-align: baseline;
      border: 1px solid #888; }
figure { margin: 1em 0 1.6em; }
figure svg { max-width: 100%; height: auto; display: block; background: #fff; }
figcaption { font-size: 0.88em; color: #444; max-width: 860px; margin-top: 4px; }
.grid { display: flex; flex-wrap: wrap; gap: 8px 24px; }
.grid figure { flex: 0 1 540px; margin: 0.4em 0 1em; }
code, pre { font-family: "DejaVu Sans Mono", monospace; font-size: 0.9em; background: #f6f6f6; }
pre { padding: 8px 10px; overflow-x: auto; }
.note { color: #8a4b00; }
nav a { margin-right: 1em; }
)CSS";

void FigureHtml(std::string& out, const Figure& f) {
  out += fmt::format("<figure id=\"{}-box\">\n{}<figcaption><b>{}.</b> {}</figcaption>\n</figure>\n", f.id, f.svg,
                     svg::RichHtml(f.title), svg::RichHtml(f.caption));
}

const Figure* Find(const std::vector<Figure>& figs, const std::string& id) {
  for (const Figure& f : figs)
    if (f.id == id) return &f;
  return nullptr;
}

void MetaRow(std::string& o, const char* k, const std::string& v) {
  o += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", k, v);
}

void HeaderSection(std::string& o, const ReportData& d, const std::string& database_label) {
  const Table1& t = d.table1;
  o += fmt::format("<header>\n<h1>TRACER report: experiment “{}”</h1>\n", Escape(d.meta.name));
  o += "<table class=\"meta\">\n";
  MetaRow(o, "database", "<code>" + Escape(database_label) + "</code>");
  MetaRow(o, "experiment", fmt::format("id {} (<code>{}</code>)", d.meta.id, Escape(SelectorArguments(d.meta))));
  MetaRow(o, "spec", "<code>" + Escape(d.meta.spec_file) + "</code>, SHA-256 <code>" +
                         Escape(d.meta.spec_hash.substr(0, 16)) + "…</code>, seed " + std::to_string(d.meta.seed));
  MetaRow(o, "tracer", Escape(d.meta.tracer_version) + " (commit <code>" + Escape(d.meta.git_commit) + "</code>), run " +
                           Escape(d.meta.created_utc));
  std::string conds;
  for (const auto& k : d.conditions) conds += (conds.empty() ? "" : ", ") + Swatch(k, d.conditions);
  MetaRow(o, "conditions", conds);
  std::string ctxs;
  for (const auto& c : t.contexts) ctxs += (ctxs.empty() ? "" : ", ") + Escape(c);
  MetaRow(o, "contexts", fmt::format("{} ({})", t.contexts.size(), ctxs));
  MetaRow(o, "episodes", fmt::format("{} completed, {} failed or timed out (left out of every number)",
                                     d.meta.episodes_done, d.meta.episodes - d.meta.episodes_done));
  o += "</table>\n";
  o += "<p>Everything on this page is computed from the result database with the SQL in <code>analysis/sql/</code> "
       "(see <a href=\"#reproduce\">Reproduce</a>); <code>docs/reproducing.md</code> explains how to read it and "
       "compares it with the paper. Lower is better for every cost and outcome. The page is self-contained: it "
       "loads nothing from the network.</p>\n";
  o += "<nav><a href=\"#table1\">Table I</a><a href=\"#interface1\">Interface I</a><a href=\"#pca\">PCA</a>"
       "<a href=\"#costs\">Per-context costs</a><a href=\"#trajectories\">Trajectories</a>"
       "<a href=\"#reproduce\">Reproduce</a></nav>\n</header>\n";
  if (!t.missing.empty()) {
    o += "<p class=\"note\">Cells without a completed episode (left out of every count):";
    for (const auto& m : t.missing) o += " <code>" + Escape(m) + "</code>";
    o += "</p>\n";
  }
}

double CompletionTieBand(const Table1& t) {
  return t.rows.empty() || t.rows[0].physical.empty() ? 0.2 : t.rows[0].physical[0].tie_band;
}

// The paper's physical-outcome cell of one objective.
std::string PaperPhysical(const PaperRow& pr) {
  std::string paper;
  for (std::size_t i = 0; i < pr.physical.size(); ++i)
    paper += (i ? "<br>" : "") + std::string(pr.physical[i].second) + " " + QuantityHtml(pr.physical[i].first) +
             (std::string_view(pr.physical[i].first) == "completion_time_s" ? " (7 ties)" : "");
  return paper;
}

void Table1Section(std::string& o, const ReportData& d, const std::vector<Figure>& figs) {
  const Table1& t = d.table1;
  o += "<section id=\"table1\">\n<h2>Table I: reward-side vs physical-outcome improvement (Interface II, Θ → J)</h2>\n";
  o += fmt::format("<p>Entries count contexts, out of those compared, where the objective-conditioned policy does "
                   "better than Balanced. Completion times within {} s (one decision step) are ties.</p>\n",
                   svg::Num(CompletionTieBand(t), 3));
  o += "<table>\n<tr><th rowspan=\"2\">objective</th><th colspan=\"2\">this run</th>"
       "<th colspan=\"2\" class=\"paper\">paper (9 held-out contexts)</th></tr>\n"
       "<tr><th>reward-side improvement</th><th>physical-outcome improvement</th>"
       "<th class=\"paper\">reward side</th><th class=\"paper\">physical outcome</th></tr>\n";
  for (const ObjectiveRow& r : t.rows) {
    std::string phys;
    for (const Comparison& c : r.physical) {
      phys += fmt::format("{}{} {}", phys.empty() ? "" : "<br>", Fraction(c), QuantityHtml(c.quantity));
      if (c.ties > 0) phys += fmt::format(" ({} ties)", c.ties);
    }
    const PaperRow* pr = Paper(r.objective);
    o += fmt::format("<tr><td>{}</td><td class=\"num\">{} {}</td><td>{}</td><td class=\"paper num\">{}</td>"
                     "<td class=\"paper\">{}</td></tr>\n",
                     Swatch(r.objective, d.conditions), Fraction(r.reward_side), QuantityHtml(r.cost), phys,
                     pr ? pr->reward : "", pr ? PaperPhysical(*pr) : "");
  }
  o += "</table>\n";
  if (const Figure* f = Find(figs, "fig-table1")) FigureHtml(o, *f);
  o += "</section>\n";
}

std::string PaperInterface1(const PaperRow* pr) {
  if (!pr) return "";
  if (std::string_view(pr->p) == "—") return fmt::format("{}, {}", pr->reward, pr->argmin);
  return fmt::format("{}, p = {}, {}", pr->reward, pr->p, pr->argmin);
}

void Interface1Section(std::string& o, const ReportData& d) {
  const Table1& t = d.table1;
  o += "<section id=\"interface1\">\n<h2>Interface I (β → Θ): objective conditioning vs Balanced</h2>\n";
  o += "<table>\n<tr><th>objective</th><th>C̄<sub>i</sub>(β<sup>(i)</sup>) &lt; C̄<sub>i</sub>(β<sub>bal</sub>)</th>"
       "<th>ties</th><th>exact two-sided sign test p</th><th>β<sup>(i)</sup> gives the lowest C̄<sub>i</sub> of the "
       "four anchors</th><th class=\"paper\">paper: count, p, lowest</th></tr>\n";
  for (const ObjectiveRow& r : t.rows)
    o += fmt::format(
        "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}/{}</td><td class=\"paper\">{}</td></tr>\n",
        Swatch(r.objective, d.conditions), Fraction(r.reward_side), r.reward_side.ties, FormatP(r.reward_side.p_value),
        r.argmin_count, r.argmin_n, PaperInterface1(Paper(r.objective)));
  o += "</table>\n<h3>Balanced vs Fixed</h3>\n<table>\n<tr><th>cost</th><th>Balanced &lt; Fixed</th><th>ties</th>"
       "<th>sign test p</th></tr>\n";
  for (const Comparison& c : t.balanced_vs_fixed)
    o += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                     QuantityHtml(c.quantity), Fraction(c), c.ties, FormatP(c.p_value));
  o += "</table>\n<p class=\"paper\">Paper: “Balanced also does not consistently outperform the Fixed "
       "baseline.”</p>\n</section>\n";
}

void PcaSection(std::string& o, const ReportData& d, const std::vector<Figure>& figs) {
  o += "<section id=\"pca\">\n<h2>Strategy authority: PCA of mean normalised actions (paper IV-E)</h2>\n";
  if (d.pca) {
    const PcaReport& p = *d.pca;
    o += "<table>\n<tr><th></th><th>this run</th><th class=\"paper\">paper</th></tr>\n";
    o += fmt::format("<tr><td>explained variance PC1 / PC2 / PC3</td><td class=\"num\">{:.2f} % / {:.2f} % / {:.2f} "
                     "%</td><td class=\"paper\">96.09 % / 3.68 % / 0.23 %</td></tr>\n",
                     100 * p.explained_ratio(0), 100 * p.explained_ratio(1), 100 * p.explained_ratio(2));
    o += fmt::format("<tr><td>PC1 loading on [v̂<sub>x</sub>, ω̂<sub>z</sub>, ĥ<sub>body</sub>]</td><td class=\"num\">"
                     "[{:.3f}, {:.3f}, {:.3f}]</td><td class=\"paper\">[0.688, −0.336, −0.643]</td></tr>\n",
                     p.pc1(0), p.pc1(1), p.pc1(2));
    o += fmt::format("<tr><td>cos(M, S), cos(M, E), cos(S, E)</td><td class=\"num\">{:.3f}, {:.3f}, {:.3f}</td>"
                     "<td class=\"paper\">0.790, −0.950, −0.940</td></tr>\n</table>\n",
                     p.cos_m_s, p.cos_m_e, p.cos_s_e);
    o += fmt::format("<p>{} (context, condition) points over {}. Sign rule: each component is flipped so that its "
                     "v̂<sub>x</sub> entry is positive (PC1 points towards faster walking).</p>\n",
                     p.n_points, "Balanced, Motion, Stability and Energy");
  } else {
    o += "<p class=\"note\">The PCA could not be computed: " + Escape(d.pca_note) + "</p>\n";
  }
  if (const Figure* f = Find(figs, "fig-pca")) FigureHtml(o, *f);
  o += "</section>\n";
}

// Which quantities each objective-conditioned condition is judged on, with
// their tie bands: the cells the per-context table marks.
struct Marks {
  std::map<std::string, std::set<std::string>> judged;  // condition → quantities
  std::map<std::string, double> band;                   // quantity → tie band

  explicit Marks(const Table1& t) {
    for (const ObjectiveRow& r : t.rows) {
      judged[r.objective].insert(r.cost);
      for (const Comparison& c : r.physical) {
        judged[r.objective].insert(c.quantity);
        band.emplace(c.quantity, c.tie_band);
      }
    }
  }
  bool Better(const std::string& k, const std::string& q, double v, const CellMeans* bal) const {
    if (!bal || !judged.count(k) || !judged.at(k).count(q)) return false;
    const double diff = v - QuantityValue(*bal, q);
    const auto it = band.find(q);
    return diff < 0 && !(std::abs(diff) < (it == band.end() ? 0.0 : it->second));
  }
};

std::string CellRow(const std::string& ctx, const std::string& k, const CellMeans& c, const CellMeans* bal,
                    const Marks& marks, const std::vector<std::string>& all) {
  auto cell = [&](const std::string& q, int decimals) {
    const double v = QuantityValue(c, q);
    if (!std::isfinite(v)) return std::string("<td class=\"num\">—</td>");
    return fmt::format("<td class=\"num{}\">{:.{}f}</td>", marks.Better(k, q, v, bal) ? " better" : "", v, decimals);
  };
  return fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td>{}{}{}{}{}{}{}<td class=\"num\">{:.3f}</td>"
                     "<td class=\"num\">{:.3f}</td><td class=\"num\">{:.3f}</td></tr>\n",
                     Escape(ctx), Swatch(k, all), c.n_episodes, cell("cbar_m", 4), cell("cbar_s", 4),
                     cell("cbar_e", 4), cell("completion_time_s", 2), cell("roll_rms_rad", 4),
                     cell("pitch_rms_rad", 4), cell("energy_J", 1), c.mean_action(0), c.mean_action(1),
                     c.mean_action(2));
}

void CostsSection(std::string& o, const ReportData& d, const std::vector<Figure>& figs) {
  const Table1& t = d.table1;
  o += "<section id=\"costs\">\n<h2>Per-context values</h2>\n";
  if (const Figure* f = Find(figs, "fig-costs")) FigureHtml(o, *f);
  o += fmt::format(
      "<p>Every value behind every count. ▼ marks an objective-conditioned cell whose own cost, or Table I outcome, "
      "is lower than Balanced's in the same context (completion time: by at least {} s): these are exactly the "
      "contexts the counts above add up.</p>\n",
      svg::Num(CompletionTieBand(t), 3));
  o += "<table>\n<tr><th>context</th><th>condition</th><th>n</th><th>C̄<sub>M</sub></th><th>C̄<sub>S</sub></th>"
       "<th>C̄<sub>E</sub></th><th>time [s]</th><th>roll RMS [rad]</th><th>pitch RMS [rad]</th><th>energy [J]</th>"
       "<th>v̄<sub>x</sub> [m/s]</th><th>ω̄<sub>z</sub> [rad/s]</th><th>h̄<sub>body</sub> [m]</th></tr>\n";
  const Marks marks(t);
  for (const std::string& ctx : t.contexts) {
    const CellMeans* bal = FindCell(t.cells, ctx, "balanced");
    for (const std::string& k : d.conditions)
      if (const CellMeans* c = FindCell(t.cells, ctx, k)) o += CellRow(ctx, k, *c, bal, marks, d.conditions);
  }
  o += "</table>\n</section>\n";
}

void TrajectoriesSection(std::string& o, const std::vector<Figure>& figs) {
  o += "<section id=\"trajectories\">\n<h2>Trajectories</h2>\n<p>One plot per context: the base path of every "
       "condition over the context's terrain height map (x forward at the start, metres, equal scale on both "
       "axes).</p>\n<div class=\"grid\">\n";
  for (const Figure& f : figs)
    if (f.id.rfind("fig-trajectory-", 0) == 0) FigureHtml(o, f);
  o += "</div>\n</section>\n";
}

// The commands behind the page. The database path and every sqlite3 dot
// command are POSIX single-quoted shell words, so a command pastes safely
// whatever the path holds; the page shows them HTML-escaped.
std::vector<std::string> ReproduceCommands(const ReportData& d, const std::string& database_label) {
  const std::string db = ShellQuote(database_label);
  const std::string param = ShellQuote(fmt::format(".param set :experiment_id {}", d.meta.id));
  auto sql = [&](const char* options, const char* file) {
    return fmt::format("sqlite3 -readonly {}{} {} {}", options, db, param,
                       ShellQuote(std::string(".read analysis/sql/") + file));
  };
  return {fmt::format("sqlite3 -readonly -column -header {} {}", db, ShellQuote(".read analysis/sql/experiments.sql")),
          sql("", "table1_counts.sql"),
          sql("-csv -header ", "context_condition_means.sql"),
          sql("", "trajectories.sql"),
          fmt::format("tracer report table1 --db {} {}", db, SelectorArguments(d.meta)),
          fmt::format("tracer report pca --db {} {}", db, SelectorArguments(d.meta))};
}

void ReproduceSection(std::string& o, const ReportData& d, const std::string& database_label) {
  o += "<section id=\"reproduce\">\n<h2>Reproduce</h2>\n<p>The numbers above come from these queries, which run "
       "unchanged in the sqlite3 shell (from the repository root):</p>\n<pre>";
  const std::vector<std::string> commands = ReproduceCommands(d, database_label);
  for (std::size_t i = 0; i < commands.size(); ++i) o += (i ? "\n" : "") + Escape(commands[i]);
  o += "</pre>\n";
  o += "<ul>\n<li><code>experiments.sql</code>: every experiment in the database with its id and spec hash</li>\n"
       "<li><code>episode_means.sql</code>: C̄<sub>M</sub>, C̄<sub>S</sub>, C̄<sub>E</sub> and J per episode "
       "</li>\n<li><code>context_condition_means.sql</code>: the per-context cells (means over repeats), "
       "<code>cells.csv</code></li>\n<li><code>table1_counts.sql</code>: the Table I counts</li>\n"
       "<li><code>trajectories.sql</code>: the base paths</li>\n</ul>\n<p>Files next to this page: "
       "<code>table1.md</code>, <code>table1.csv</code>, <code>table1.json</code>, <code>cells.csv</code>, "
       "<code>pca.md</code>, <code>pca.json</code> and one <code>.svg</code> per figure.</p>\n</section>\n";
}

}  // namespace

std::string RenderReportHtml(const ReportData& d, const std::vector<Figure>& figs, const std::string& database_label) {
  std::string o;
  o += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  o += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  o += fmt::format("<title>TRACER report: {}</title>\n<style>{}</style>\n</head>\n<body>\n", Escape(d.meta.name), kCss);
  HeaderSection(o, d, database_label);
  Table1Section(o, d, figs);
  Interface1Section(o, d);
  PcaSection(o, d, figs);
  CostsSection(o, d, figs);
  TrajectoriesSection(o, figs);
  ReproduceSection(o, d, database_label);
  o += fmt::format("<footer><p class=\"paper\">Generated by tracer {} from {}.</p></footer>\n</body>\n</html>\n",
                   Escape(d.meta.tracer_version), Escape(database_label));
  return o;
}

}  // namespace tracer::analysis

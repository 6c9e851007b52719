// RenderReportHtml and RenderCapabilityHtml: the self-contained pages, one
// function per section (the value sections are in report_sections.cc).

#include <fmt/core.h>

#include "analysis/common/html_kit.h"
#include "analysis/report/report.h"
#include "analysis/common/svg.h"
#include "analysis/common/text.h"

namespace tracer::analysis {

namespace {

using html::FigureHtml;
using html::FindFigure;
using html::QuantityHtml;
using html::Swatch;
using svg::Escape;

// The paper's numbers (Section IV-C to IV-E, Table I), shown next to ours.
struct PaperRow {
  Role anchor;
  const char* reward;
  const char* argmin;
  const char* p;
  std::vector<std::pair<const char*, const char*>> physical;  // quantity → "k/9 (ties)"
};
const std::vector<PaperRow> kPaper = {
    {Role::kMotion, "9/9", "7/9", "0.0039", {{"completion_time_s", "2/9"}}},
    {Role::kStability, "5/9", "1/9", "—", {{"pitch_rms_rad", "1/9"}, {"roll_rms_rad", "4/9"}}},  // p not given
    {Role::kEnergy, "8/9", "8/9", "0.0391", {{"energy_J", "3/9"}}}};

const PaperRow* Paper(const std::string& objective) {
  for (const PaperRow& r : kPaper)
    if (objective == ObjectiveOf(r.anchor)) return &r;
  return nullptr;
}

void MetaRow(std::string& o, const char* k, const std::string& v) {
  o += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", k, v);
}

void MetaTable(std::string& o, const ReportData& d, const std::string& database_label) {
  o += "<table class=\"meta\">\n";
  MetaRow(o, "database", "<code>" + Escape(database_label) + "</code>");
  MetaRow(o, "experiment", fmt::format("id {} (<code>{}</code>)", d.meta.id, Escape(SelectorArguments(d.meta))));
  MetaRow(o, "spec", "<code>" + Escape(d.meta.spec_file) + "</code>, SHA-256 <code>" +
                         Escape(d.meta.spec_hash.substr(0, 16)) + "…</code>, seed " + std::to_string(d.meta.seed));
  MetaRow(o, "tracer", Escape(d.meta.tracer_version) + " (commit <code>" + Escape(d.meta.git_commit) + "</code>), run " +
                           Escape(d.meta.created_utc));
  std::string conds;
  for (const auto& k : d.conditions) conds += (conds.empty() ? "" : ", ") + Swatch(k, d.palette);
  MetaRow(o, "conditions", conds);
  std::string ctxs;
  for (const auto& c : d.table1.contexts) ctxs += (ctxs.empty() ? "" : ", ") + Escape(c);
  MetaRow(o, "contexts", fmt::format("{} ({})", d.table1.contexts.size(), ctxs));
  MetaRow(o, "episodes", fmt::format("{} completed, {} failed or timed out (in no mean; a physical comparison "
                                     "excludes their context)",
                                     d.meta.episodes_done, d.meta.episodes - d.meta.episodes_done));
  o += "</table>\n";
}

void HeaderSection(std::string& o, const ReportData& d, const std::string& database_label) {
  o += fmt::format("<header>\n<h1>TRACER report: experiment “{}”</h1>\n", Escape(d.meta.name));
  MetaTable(o, d, database_label);
  o += "<p>Everything on this page is computed from the result database with the SQL in <code>analysis/*/sql/</code> "
       "(see <a href=\"#reproduce\">Reproduce</a>); <code>docs/reproducing.md</code> explains how to read it and "
       "compares it with the paper, <code>docs/analysis.md</code> defines every number. Lower is better for every "
       "cost and outcome. The page is self-contained: it loads nothing from the network.</p>\n";
  const bool table1 = d.table1_note.empty();  // the outcome and Interface I sections need it
  o += std::string("<nav><a href=\"#table1\">Table I</a>") +
       (table1 ? "<a href=\"#outcomes\">Every outcome</a><a href=\"#interface1\">Interface I</a>" : "") +
       "<a href=\"#pca\">PCA</a><a href=\"#costs\">Per-context values</a><a href=\"#capability\">Capability</a>" +
       std::string(d.interaction ? "<a href=\"#interaction\">Interaction</a>" : "") +
       std::string(d.strategy ? " <a href=\"#strategy\">Strategy authority</a>" : "") +
       std::string(d.diagnosis ? "<a href=\"#diagnose\">Where a preference is lost</a>" : "") +
       "<a href=\"#trajectories\">Trajectories</a><a href=\"#reproduce\">Reproduce</a></nav>\n</header>\n";
  if (!d.table1.missing.empty()) {
    o += "<p class=\"note\">Cells without a completed episode (left out of every count):";
    for (const auto& m : d.table1.missing) o += " <code>" + Escape(m) + "</code>";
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

// "<small>Δ −0.03 [−0.04, −0.02], p<sub>Holm</sub> 0.04</small>": a comparison's
// mean difference, interval and Holm-adjusted Wilcoxon p.
std::string IntervalHtml(const PairedComparison& s) {
  return "<small>Δ " + Escape(FormatInterval(s)) + ", p<sub>Holm</sub> " + FormatP(s.holm_p) + "</small>";
}

// "3/4 completion time (1 tie)<br>excluded: …" for each physical comparison.
std::string PhysicalHtml(const ObjectiveRow& r) {
  std::string phys;
  for (const Comparison& c : r.physical) {
    phys += fmt::format("{}{} {}", phys.empty() ? "" : "<br>", Fraction(c), QuantityHtml(c.quantity));
    if (c.ties > 0) phys += fmt::format(" ({} ties)", c.ties);
    phys += " " + IntervalHtml(c.stats);
    if (c.excluded > 0) phys += " <span class=\"note\">(" + Escape(ExclusionNote(c)) + ")</span>";
  }
  return phys;
}

void Table1Section(std::string& o, const ReportData& d, const std::vector<Figure>& figs) {
  const Table1& t = d.table1;
  o += "<section id=\"table1\">\n<h2>Table I: reward-side vs physical-outcome improvement (Interface II, Θ → J)</h2>\n";
  if (!d.table1_note.empty()) {
    o += "<p class=\"note\">No Table I: " + Escape(d.table1_note) + "</p>\n</section>\n";
    return;
  }
  o += fmt::format("<p>Entries count contexts, out of those compared, where the objective-conditioned policy does "
                   "better than Balanced. The reward side compares every context where both have completed "
                   "episodes; a physical outcome only contexts where every episode of both reached the goal (a "
                   "fall, timeout or failed episode on either side excludes the context, counted separately). "
                   "Completion times within {} s (one decision step) are ties.</p>\n",
                   svg::Num(CompletionTieBand(t), 3));
  o += "<table>\n<tr><th rowspan=\"2\">objective</th><th colspan=\"2\">this run</th>"
       "<th colspan=\"2\" class=\"paper\">paper (9 held-out contexts)</th></tr>\n"
       "<tr><th>reward-side improvement</th><th>physical-outcome improvement</th>"
       "<th class=\"paper\">reward side</th><th class=\"paper\">physical outcome</th></tr>\n";
  for (const ObjectiveRow& r : t.rows) {
    const PaperRow* pr = Paper(r.objective);
    o += fmt::format("<tr><td>{}</td><td class=\"num\">{}{}</td><td>{}</td><td class=\"paper num\">{}</td>"
                     "<td class=\"paper\">{}</td></tr>\n",
                     Swatch(r.condition, d.palette),
                     Fraction(r.reward_side) + " " + QuantityHtml(r.cost) + "<br>" + IntervalHtml(r.reward_side.stats), "",
                     PhysicalHtml(r),
                     pr ? pr->reward : "", pr ? PaperPhysical(*pr) : "");
  }
  o += "</table>\n<p>Δ: candidate − Balanced averaged over contexts (repeats averaged within a context first) with "
       "its 95 % cluster-bootstrap interval; p<sub>Holm</sub>: the two-sided Wilcoxon signed-rank p, Holm-adjusted "
       "over the table's tests.</p>\n<table>\n<tr><th>condition</th><th>reference</th><th>goals (95 % CI)</th>"
       "<th>reference goals</th><th>only condition / only reference</th><th>McNemar p</th></tr>\n";
  for (const GoalComparison& g : t.goals)
    o += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{} / {}</td>"
                     "<td class=\"num\">{}</td></tr>\n",
                     Swatch(g.candidate.condition, d.palette), Swatch(g.reference.condition, d.palette),
                     Escape(FormatGoalRate(g.candidate)), Escape(FormatGoalRate(g.reference)), g.only_candidate,
                     g.only_reference, FormatP(g.mcnemar_p));
  o += "</table>\n";
  if (const Figure* f = FindFigure(figs, "fig-table1")) FigureHtml(o, *f);
  o += "</section>\n";
}

// Every objective against Balanced on every default quantity: Table I's
// comparison beyond the paper's choice of outcomes (attitude, slip).
void OutcomesSection(std::string& o, const ReportData& d) {
  if (!d.outcomes) return;
  o += "<section id=\"outcomes\">\n<h2>Every outcome vs Balanced</h2>\n<p>The comparison behind Table I on more "
       "quantities: attitude RMS (tilt from level) and slip see Stability where roll and pitch RMS alone do not. "
       "Same rules as Table I (<code>tracer report compare</code> gives it for any conditions).</p>\n";
  o += "<table>\n<tr><th>condition</th><th>quantity</th><th>lower than Balanced</th><th>higher</th><th>ties</th>"
       "<th>compared</th><th>excluded (fall, timeout, failed)</th><th>sign test p</th><th>mean Δ [95 % CI]</th>"
       "<th>Wilcoxon p</th><th>Holm p</th></tr>\n";
  for (const Comparison& c : d.outcomes->rows)
    o += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                     "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                     "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                     "<td class=\"num\">{}</td></tr>\n",
                     Swatch(c.candidate, d.palette), QuantityHtml(c.quantity), c.better, c.worse, c.ties,
                     c.n_contexts,
                     c.excluded == 0 ? std::string("0")
                                     : fmt::format("{} ({}, {}, {})", c.excluded, c.excluded_fall, c.excluded_timeout,
                                                   c.excluded_failed),
                     FormatP(c.p_value), Escape(FormatInterval(c.stats)), FormatP(c.stats.wilcoxon_p),
                     FormatP(c.stats.holm_p));
  o += "</table>\n</section>\n";
}

std::string PaperInterface1(const PaperRow* pr) {
  if (!pr) return "";
  if (std::string_view(pr->p) == "—") return fmt::format("{}, {}", pr->reward, pr->argmin);
  return fmt::format("{}, p = {}, {}", pr->reward, pr->p, pr->argmin);
}

void Interface1Section(std::string& o, const ReportData& d) {
  const Table1& t = d.table1;
  if (!d.table1_note.empty()) return;
  o += "<section id=\"interface1\">\n<h2>Interface I (β → Θ): objective conditioning vs Balanced</h2>\n";
  o += "<table>\n<tr><th>objective</th><th>C̄<sub>i</sub>(β<sup>(i)</sup>) &lt; C̄<sub>i</sub>(β<sub>bal</sub>)</th>"
       "<th>ties</th><th>exact two-sided sign test p</th><th>β<sup>(i)</sup> gives the lowest C̄<sub>i</sub> of the "
       "four anchors</th><th>mean Δ [95 % CI], Holm p</th><th class=\"paper\">paper: count, p, lowest</th></tr>\n";
  for (const ObjectiveRow& r : t.rows)
    o += fmt::format(
        "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}/{}</td><td class=\"num\">{}</td><td class=\"paper\">{}</td></tr>\n",
        Swatch(r.condition, d.palette), Fraction(r.reward_side), r.reward_side.ties, FormatP(r.reward_side.p_value),
        r.argmin_count, r.argmin_n, IntervalHtml(r.reward_side.stats), PaperInterface1(Paper(r.objective)));
  o += "</table>\n<h3>Balanced vs Fixed</h3>\n<table>\n<tr><th>cost</th><th>Balanced &lt; Fixed</th><th>ties</th>"
       "<th>sign test p</th><th>mean Δ [95 % CI], Holm p</th></tr>\n";
  for (const Comparison& c : t.balanced_vs_fixed)
    o += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                     "<td class=\"num\">{}</td></tr>\n",
                     QuantityHtml(c.quantity), Fraction(c), c.ties, FormatP(c.p_value), IntervalHtml(c.stats));
  o += "</table>\n<p class=\"paper\">Paper: “Balanced also does not consistently outperform the Fixed "
       "baseline.”</p>\n</section>\n";
}

// The commands behind the page. The database path and every sqlite3 dot
// command are POSIX single-quoted shell words, so a command pastes safely
// whatever the path holds; the page shows them HTML-escaped.
std::vector<std::string> ReproduceCommands(const ReportData& d, const std::string& database_label) {
  const std::string db = ShellQuote(database_label);
  const std::string param = ShellQuote(fmt::format(".param set :experiment_id {}", d.meta.id));
  auto sql = [&](const char* options, const char* file) {
    return fmt::format("sqlite3 -readonly {}{} {} {}", options, db, param, ShellQuote(std::string(".read ") + file));
  };
  auto tracer = [&](const char* command) {
    return fmt::format("tracer report {} --db {} {}", command, db, SelectorArguments(d.meta));
  };
  const bool table1 = d.table1_note.empty();
  std::vector<std::string> out = {
      fmt::format("sqlite3 -readonly -column -header {} {}", db, ShellQuote(".read analysis/common/sql/experiments.sql"))};
  if (table1) out.push_back(sql("", "analysis/table1/sql/table1_counts.sql"));
  out.push_back(sql("-csv -header ", "analysis/common/sql/context_condition_means.sql"));
  out.push_back(sql("", "analysis/report/sql/trajectories.sql"));
  if (table1) {
    out.push_back(tracer("table1"));
    out.push_back(tracer("pca"));
    std::string anchors;
    for (const ObjectiveRow& r : d.table1.rows) anchors += (anchors.empty() ? "" : ",") + r.condition;
    out.push_back(tracer("compare") + " --candidates " + ShellQuote(anchors) + " --reference " +
                  ShellQuote(d.table1.balanced));
  }
  out.push_back(tracer("capability"));
  return out;
}

void ReproduceSection(std::string& o, const ReportData& d, const std::string& database_label) {
  o += "<section id=\"reproduce\">\n<h2>Reproduce</h2>\n<p>The numbers above come from these queries, which run "
       "unchanged in the sqlite3 shell (from the repository root):</p>\n<pre>";
  const std::vector<std::string> commands = ReproduceCommands(d, database_label);
  for (std::size_t i = 0; i < commands.size(); ++i) o += (i ? "\n" : "") + Escape(commands[i]);
  o += "</pre>\n";
  o += "<ul>\n<li><code>experiments.sql</code>: every experiment in the database with its id and spec hash</li>\n"
       "<li><code>episode_means.sql</code>: C̄<sub>M</sub>, C̄<sub>S</sub>, C̄<sub>E</sub> and J per episode "
       "</li>\n<li><code>context_condition_means.sql</code>: the per-context cells (means over repeats, episode "
       "counts by outcome), <code>cells.csv</code></li>\n<li><code>table1_counts.sql</code>: the Table I counts, "
       "with the excluded contexts</li>\n<li><code>trajectories.sql</code>: the base paths</li>\n"
       "<li><code>contexts.sql</code>: every context's stored spec, from which the capability section reads its "
       "family and difficulty</li>\n</ul>\n<p>Files next to this page: <code>table1.md</code>, "
       "<code>table1.csv</code>, <code>table1.json</code>, <code>cells.csv</code>, <code>compare.md</code>, "
       "<code>pca.md</code>, <code>pca.json</code>, <code>capability.md</code>, <code>capability.json</code> and one "
       "<code>.svg</code> per figure.</p>\n</section>\n";
}

}  // namespace

std::string RenderReportHtml(const ReportData& d, const std::vector<Figure>& figs, const std::string& database_label) {
  std::string o = html::PageStart("TRACER report: " + d.meta.name);
  HeaderSection(o, d, database_label);
  Table1Section(o, d, figs);
  OutcomesSection(o, d);
  Interface1Section(o, d);
  html::PcaSection(o, d, figs);
  html::CostsSection(o, d, figs);
  html::CapabilitySection(o, d.capability, FindFigure(figs, "fig-capability"));
  if (d.interaction) html::InteractionSection(o, *d.interaction);
  if (d.strategy) html::StrategySection(o, *d.strategy);
  if (d.diagnosis) html::DiagnoseSection(o, *d.diagnosis);
  html::ReplaysSection(o, d);
  html::TrajectoriesSection(o, figs);
  ReproduceSection(o, d, database_label);
  return o + html::PageEnd(d.meta.tracer_version, database_label);
}

std::string RenderCapabilityHtml(const CapabilityReport& r, const std::string& database_label) {
  std::string o = html::PageStart("TRACER capability: " + r.experiment.name);
  o += fmt::format("<header>\n<h1>TRACER capability: experiment “{}”</h1>\n<p>Database <code>{}</code>, experiment "
                   "id {}, spec SHA-256 <code>{}…</code>.</p>\n</header>\n",
                   Escape(r.experiment.name), Escape(database_label), r.experiment.id,
                   Escape(r.experiment.spec_hash.substr(0, 16)));
  const Figure fig = BuildCapabilityFigure(r);
  html::CapabilitySection(o, r, r.families.empty() ? nullptr : &fig);
  return o + html::PageEnd(r.experiment.tracer_version, database_label);
}

}  // namespace tracer::analysis

#include "analysis/report.h"

#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "analysis/sql_sources.h"
#include "analysis/svg.h"
#include "core/common/error.h"
#include "core/common/json_params.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

namespace {

using svg::Escape;

double AsDouble(const SqlValue& v) {
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  if (std::holds_alternative<std::int64_t>(v)) return static_cast<double>(std::get<std::int64_t>(v));
  return std::numeric_limits<double>::quiet_NaN();
}

std::int64_t AsInt(const SqlValue& v) {
  if (std::holds_alternative<std::int64_t>(v)) return std::get<std::int64_t>(v);
  if (std::holds_alternative<double>(v)) return static_cast<std::int64_t>(std::get<double>(v));
  return 0;
}

std::string AsText(const SqlValue& v) {
  if (std::holds_alternative<std::string>(v)) return std::get<std::string>(v);
  if (std::holds_alternative<std::int64_t>(v)) return std::to_string(std::get<std::int64_t>(v));
  if (std::holds_alternative<double>(v)) return fmt::format("{}", std::get<double>(v));
  return "";
}

void LoadTerrains(ResultStore& store, ReportData& d) {
  const QueryResult r = store.Query(
      "SELECT c.name, c.spec_json FROM context c JOIN experiment x USING (experiment_id) WHERE x.name = :e "
      "ORDER BY c.context_id",
      {{":e", d.meta.name}});
  for (const auto& row : r.rows) {
    const std::string name = AsText(row[0]);
    if (d.terrains.count(name) || d.terrain_notes.count(name)) continue;  // same name in an older experiment
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(AsText(row[1]));
    } catch (const nlohmann::json::exception& e) {
      d.terrain_notes[name] = std::string("context.spec_json is not JSON: ") + e.what();
      continue;
    }
    // The stored JSON is the effective context (defaults merged): the same
    // visitor that parsed the spec rebuilds the same TerrainContext.
    std::vector<ValidationIssue> issues;
    TerrainContext ctx;
    JsonParamReader reader(&j, "context.spec_json", "", &issues);
    ctx.VisitParams(reader);
    reader.ReportUnknownKeys();
    if (!issues.empty()) {
      d.terrain_notes[name] = issues.front().ToString();
      continue;
    }
    if (ctx.name.empty()) ctx.name = name;
    try {
      d.terrains.emplace(name, TerrainMap::FromContext(ctx));
      d.context_specs.emplace(name, ctx);
    } catch (const InputError& e) {
      d.terrain_notes[name] = e.what();
    }
  }
}

void LoadTask(ResultStore& store, ReportData& d) {
  const QueryResult r = store.Query(
      "SELECT p.name, p.value_json FROM param p JOIN experiment x USING (experiment_id) "
      "WHERE x.name = :e AND p.scope = 'task' ORDER BY x.experiment_id",
      {{":e", d.meta.name}});
  double distance = 3.0, bearing = 0.0;
  for (const auto& row : r.rows) {
    const std::string n = AsText(row[0]);
    double v = 0;
    try {
      v = nlohmann::json::parse(AsText(row[1])).get<double>();
    } catch (const nlohmann::json::exception&) {
      continue;
    }
    if (n == "goal_distance_m") distance = v;
    if (n == "goal_bearing_rad") bearing = v;
    if (n == "success_radius_m") d.task.success_radius_m = v;
  }
  d.task.p_W_goal_m = d.task.p_W_start_m + distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
}

// ---- HTML ------------------------------------------------------------------------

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

std::string P4(double p) { return p >= 0.0001 ? fmt::format("{:.4f}", p) : fmt::format("{:.1e}", p); }

std::string Swatch(const std::string& k, const std::vector<std::string>& all) {
  return fmt::format("<span class=\"sw\" style=\"background:{}\"></span>{}", ConditionColour(k, all), Escape(k));
}

double Field(const CellMeans& c, const std::string& q) {
  if (q == "cbar_m") return c.cbar_m;
  if (q == "cbar_s") return c.cbar_s;
  if (q == "cbar_e") return c.cbar_e;
  if (q == "completion_time_s") return c.completion_time_s;
  if (q == "roll_rms_rad") return c.roll_rms_rad;
  if (q == "pitch_rms_rad") return c.pitch_rms_rad;
  return c.energy_J;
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

}  // namespace

ReportData LoadReportData(ResultStore& store, const std::string& experiment) {
  ReportData d;
  d.table1 = ComputeTable1(store, experiment);
  d.meta.name = d.table1.experiment;
  {
    const QueryResult r = store.Query(
        "SELECT spec_file, spec_hash, git_commit, tracer_version, created_utc, seed FROM experiment WHERE name = :e "
        "ORDER BY experiment_id DESC LIMIT 1",
        {{":e", d.meta.name}});
    if (!r.rows.empty()) {
      const auto& row = r.rows[0];
      d.meta.spec_file = AsText(row[0]);
      d.meta.spec_hash = AsText(row[1]);
      d.meta.git_commit = AsText(row[2]);
      d.meta.tracer_version = AsText(row[3]);
      d.meta.created_utc = AsText(row[4]);
      d.meta.seed = AsInt(row[5]);
    }
    const QueryResult n = store.Query(
        "SELECT coalesce(sum(status = 'done'), 0), coalesce(sum(status <> 'done'), 0) FROM v_episode "
        "WHERE experiment = :e",
        {{":e", d.meta.name}});
    d.meta.episodes_done = AsInt(n.rows[0][0]);
    d.meta.episodes_not_done = AsInt(n.rows[0][1]);
  }
  {
    const QueryResult r = store.Query(
        "SELECT k.name FROM condition k JOIN experiment x USING (experiment_id) WHERE x.name = :e "
        "ORDER BY x.experiment_id, k.condition_id",
        {{":e", d.meta.name}});
    std::set<std::string> seen;
    for (const auto& row : r.rows)
      if (seen.insert(AsText(row[0])).second) d.conditions.push_back(AsText(row[0]));
  }
  try {
    d.pca = ComputePca(d.table1);
  } catch (const InputError& e) {
    d.pca_note = e.what();
  }
  {
    const QueryResult r = store.Query(std::string(sql::kTrajectories), {{":experiment", d.meta.name}});
    Trajectory* cur = nullptr;
    for (const auto& row : r.rows) {
      const std::int64_t id = AsInt(row[2]);
      if (!cur || cur->episode_id != id) {
        auto& list = d.trajectories[AsText(row[0])];
        list.push_back({});
        cur = &list.back();
        cur->context = AsText(row[0]);
        cur->condition = AsText(row[1]);
        cur->episode_id = id;
        cur->repeat_index = static_cast<int>(AsInt(row[3]));
        cur->outcome = AsText(row[4]);
      }
      cur->t_s.push_back(AsDouble(row[6]));
      cur->p_W_base_m.emplace_back(AsDouble(row[7]), AsDouble(row[8]));
    }
  }
  LoadTerrains(store, d);
  LoadTask(store, d);
  return d;
}

std::string RenderCellsCsv(const Table1& t) {
  std::string out =
      "context,condition,n_episodes,cbar_m,cbar_s,cbar_e,completion_time_s,roll_rms_rad,pitch_rms_rad,energy_J,"
      "mean_v_x_mps,mean_omega_z_radps,mean_body_height_m\n";
  auto quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); };
  for (const std::string& ctx : t.contexts) {
    const auto it = t.cells.find(ctx);
    if (it == t.cells.end()) continue;
    for (const auto& [k, c] : it->second)
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", quote(ctx), quote(k), c.n_episodes, num(c.cbar_m),
                         num(c.cbar_s), num(c.cbar_e), num(c.completion_time_s), num(c.roll_rms_rad),
                         num(c.pitch_rms_rad), num(c.energy_J), num(c.mean_action(0)), num(c.mean_action(1)),
                         num(c.mean_action(2)));
  }
  return out;
}

std::string RenderReportHtml(const ReportData& d, const std::vector<Figure>& figs, const std::string& database_label) {
  const Table1& t = d.table1;
  std::string o;
  o += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  o += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  o += fmt::format("<title>TRACER report: {}</title>\n<style>{}</style>\n</head>\n<body>\n", Escape(d.meta.name), kCss);
  o += fmt::format("<header>\n<h1>TRACER report: experiment “{}”</h1>\n", Escape(d.meta.name));
  o += "<table class=\"meta\">\n";
  auto meta = [&](const char* k, const std::string& v) {
    o += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", k, v);
  };
  meta("database", "<code>" + Escape(database_label) + "</code>");
  meta("spec", "<code>" + Escape(d.meta.spec_file) + "</code>, SHA-256 <code>" + Escape(d.meta.spec_hash.substr(0, 16)) +
                   "…</code>, seed " + std::to_string(d.meta.seed));
  meta("tracer", Escape(d.meta.tracer_version) + " (commit <code>" + Escape(d.meta.git_commit) + "</code>), run " +
                     Escape(d.meta.created_utc));
  std::string conds;
  for (const auto& k : d.conditions) conds += (conds.empty() ? "" : ", ") + Swatch(k, d.conditions);
  meta("conditions", conds);
  std::string ctxs;
  for (const auto& c : t.contexts) ctxs += (ctxs.empty() ? "" : ", ") + Escape(c);
  meta("contexts", fmt::format("{} ({})", t.contexts.size(), ctxs));
  meta("episodes", fmt::format("{} completed, {} failed or timed out (left out of every number)",
                               d.meta.episodes_done, d.meta.episodes_not_done));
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

  // Table I.
  const double tie_band = t.rows.empty() || t.rows[0].physical.empty() ? 0.2 : t.rows[0].physical[0].tie_band;
  o += "<section id=\"table1\">\n<h2>Table I: reward-side vs physical-outcome improvement (Interface II, Θ → J)</h2>\n";
  o += fmt::format("<p>Entries count contexts, out of those compared, where the objective-conditioned policy does "
                   "better than Balanced. Completion times within {} s (one decision step) are ties.</p>\n",
                   svg::Num(tie_band, 3));
  o += "<table>\n<tr><th rowspan=\"2\">objective</th><th colspan=\"2\">this run</th>"
       "<th colspan=\"2\" class=\"paper\">paper (9 held-out contexts)</th></tr>\n"
       "<tr><th>reward-side improvement</th><th>physical-outcome improvement</th>"
       "<th class=\"paper\">reward side</th><th class=\"paper\">physical outcome</th></tr>\n";
  for (const ObjectiveRow& r : t.rows) {
    std::string phys, paper_reward, paper;
    for (const Comparison& c : r.physical) {
      phys += fmt::format("{}{} {}", phys.empty() ? "" : "<br>", Fraction(c), QuantityHtml(c.quantity));
      if (c.ties > 0) phys += fmt::format(" ({} ties)", c.ties);
    }
    if (const PaperRow* pr = Paper(r.objective)) {
      paper_reward = pr->reward;
      for (std::size_t i = 0; i < pr->physical.size(); ++i)
        paper += (i ? "<br>" : "") + std::string(pr->physical[i].second) + " " + QuantityHtml(pr->physical[i].first) +
                 (std::string_view(pr->physical[i].first) == "completion_time_s" ? " (7 ties)" : "");
    }
    o += fmt::format("<tr><td>{}</td><td class=\"num\">{} {}</td><td>{}</td><td class=\"paper num\">{}</td>"
                     "<td class=\"paper\">{}</td></tr>\n",
                     Swatch(r.objective, d.conditions), Fraction(r.reward_side), QuantityHtml(r.cost), phys, paper_reward,
                     paper);
  }
  o += "</table>\n";
  if (const Figure* f = Find(figs, "fig-table1")) FigureHtml(o, *f);
  o += "</section>\n";

  // Interface I.
  o += "<section id=\"interface1\">\n<h2>Interface I (β → Θ): objective conditioning vs Balanced</h2>\n";
  o += "<table>\n<tr><th>objective</th><th>C̄<sub>i</sub>(β<sup>(i)</sup>) &lt; C̄<sub>i</sub>(β<sub>bal</sub>)</th>"
       "<th>ties</th><th>exact two-sided sign test p</th><th>β<sup>(i)</sup> gives the lowest C̄<sub>i</sub> of the "
       "four anchors</th><th class=\"paper\">paper: count, p, lowest</th></tr>\n";
  for (const ObjectiveRow& r : t.rows) {
    const PaperRow* pr = Paper(r.objective);
    o += fmt::format(
        "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}/{}</td><td class=\"paper\">{}</td></tr>\n",
        Swatch(r.objective, d.conditions), Fraction(r.reward_side), r.reward_side.ties, P4(r.reward_side.p_value),
        r.argmin_count, r.argmin_n,
        !pr ? std::string()
            : std::string_view(pr->p) == "—" ? fmt::format("{}, {}", pr->reward, pr->argmin)
                                              : fmt::format("{}, p = {}, {}", pr->reward, pr->p, pr->argmin));
  }
  o += "</table>\n<h3>Balanced vs Fixed</h3>\n<table>\n<tr><th>cost</th><th>Balanced &lt; Fixed</th><th>ties</th>"
       "<th>sign test p</th></tr>\n";
  for (const Comparison& c : t.balanced_vs_fixed)
    o += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                     QuantityHtml(c.quantity), Fraction(c), c.ties, P4(c.p_value));
  o += "</table>\n<p class=\"paper\">Paper: “Balanced also does not consistently outperform the Fixed "
       "baseline.”</p>\n</section>\n";

  // PCA.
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

  // Per-context values.
  o += "<section id=\"costs\">\n<h2>Per-context values</h2>\n";
  if (const Figure* f = Find(figs, "fig-costs")) FigureHtml(o, *f);
  o += fmt::format(
      "<p>Every value behind every count. ▼ marks an objective-conditioned cell whose own cost, or Table I outcome, "
      "is lower than Balanced's in the same context (completion time: by at least {} s): these are exactly the "
      "contexts the counts above add up.</p>\n",
      svg::Num(tie_band, 3));
  o += "<table>\n<tr><th>context</th><th>condition</th><th>n</th><th>C̄<sub>M</sub></th><th>C̄<sub>S</sub></th>"
       "<th>C̄<sub>E</sub></th><th>time [s]</th><th>roll RMS [rad]</th><th>pitch RMS [rad]</th><th>energy [J]</th>"
       "<th>v̄<sub>x</sub> [m/s]</th><th>ω̄<sub>z</sub> [rad/s]</th><th>h̄<sub>body</sub> [m]</th></tr>\n";
  std::map<std::string, std::set<std::string>> marked;  // condition → quantities it is judged on
  for (const ObjectiveRow& r : t.rows) {
    marked[r.objective].insert(r.cost);
    for (const Comparison& c : r.physical) marked[r.objective].insert(c.quantity);
  }
  auto band = [&](const std::string& q) {
    for (const ObjectiveRow& r : t.rows)
      for (const Comparison& c : r.physical)
        if (c.quantity == q) return c.tie_band;
    return 0.0;
  };
  for (const std::string& ctx : t.contexts) {
    const auto it = t.cells.find(ctx);
    if (it == t.cells.end()) continue;
    const CellMeans* bal = it->second.count("balanced") ? &it->second.at("balanced") : nullptr;
    for (const std::string& k : d.conditions) {
      const auto jt = it->second.find(k);
      if (jt == it->second.end()) continue;
      const CellMeans& c = jt->second;
      auto cell = [&](const std::string& q, int decimals) {
        const double v = Field(c, q);
        if (!std::isfinite(v)) return std::string("<td class=\"num\">—</td>");
        bool better = false;
        if (bal && marked.count(k) && marked.at(k).count(q)) {
          const double diff = v - Field(*bal, q);
          better = diff < 0 && !(std::abs(diff) < band(q));
        }
        return fmt::format("<td class=\"num{}\">{:.{}f}</td>", better ? " better" : "", v, decimals);
      };
      o += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td>{}{}{}{}{}{}{}<td class=\"num\">{:.3f}</td>"
                       "<td class=\"num\">{:.3f}</td><td class=\"num\">{:.3f}</td></tr>\n",
                       Escape(ctx), Swatch(k, d.conditions), c.n_episodes, cell("cbar_m", 4), cell("cbar_s", 4),
                       cell("cbar_e", 4), cell("completion_time_s", 2), cell("roll_rms_rad", 4),
                       cell("pitch_rms_rad", 4), cell("energy_J", 1), c.mean_action(0), c.mean_action(1),
                       c.mean_action(2));
    }
  }
  o += "</table>\n</section>\n";

  // Trajectories.
  o += "<section id=\"trajectories\">\n<h2>Trajectories</h2>\n<p>One plot per context: the base path of every "
       "condition over the context's terrain height map (x forward at the start, metres, equal scale on both "
       "axes).</p>\n<div class=\"grid\">\n";
  for (const Figure& f : figs)
    if (f.id.rfind("fig-trajectory-", 0) == 0) FigureHtml(o, f);
  o += "</div>\n</section>\n";

  // Reproduce.
  const std::string db = Escape(database_label), name = Escape(d.meta.name);
  o += "<section id=\"reproduce\">\n<h2>Reproduce</h2>\n<p>The numbers above come from these queries, which run "
       "unchanged in the sqlite3 shell (from the repository root):</p>\n";
  o += fmt::format(
      "<pre>sqlite3 -readonly {0} \".param set :experiment '{1}'\" \".read analysis/sql/table1_counts.sql\"\n"
      "sqlite3 -readonly -csv -header {0} \".param set :experiment '{1}'\" \".read "
      "analysis/sql/context_condition_means.sql\"\n"
      "sqlite3 -readonly {0} \".param set :experiment '{1}'\" \".read analysis/sql/trajectories.sql\"\n"
      "tracer report table1 --db {0} --experiment '{1}'\ntracer report pca --db {0} --experiment '{1}'</pre>\n",
      db, name);
  o += "<ul>\n<li><code>episode_means.sql</code>: C̄<sub>M</sub>, C̄<sub>S</sub>, C̄<sub>E</sub> and J per episode "
       "</li>\n<li><code>context_condition_means.sql</code>: the per-context cells (means over repeats), "
       "<code>cells.csv</code></li>\n<li><code>table1_counts.sql</code>: the Table I counts</li>\n"
       "<li><code>trajectories.sql</code>: the base paths</li>\n</ul>\n<p>Files next to this page: "
       "<code>table1.md</code>, <code>table1.csv</code>, <code>table1.json</code>, <code>cells.csv</code>, "
       "<code>pca.md</code>, <code>pca.json</code> and one <code>.svg</code> per figure.</p>\n</section>\n";
  o += fmt::format("<footer><p class=\"paper\">Generated by tracer {} from {}.</p></footer>\n</body>\n</html>\n",
                   Escape(d.meta.tracer_version), db);
  return o;
}

std::vector<std::filesystem::path> WriteReport(const ReportData& data, const std::filesystem::path& out_dir,
                                               const std::string& database_label) {
  std::filesystem::create_directories(out_dir);
  std::vector<std::filesystem::path> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const auto path = out_dir / name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw InputError("cannot write " + path.string());
    written.push_back(path);
  };
  const std::vector<Figure> figs = BuildFigures(data);
  put("report.html", RenderReportHtml(data, figs, database_label));
  put("table1.md", RenderTable1Markdown(data.table1));
  put("table1.csv", RenderTable1Csv(data.table1));
  put("table1.json", RenderTable1Json(data.table1) + "\n");
  put("cells.csv", RenderCellsCsv(data.table1));
  if (data.pca) {
    put("pca.md", RenderPcaMarkdown(*data.pca));
    put("pca.json", RenderPcaJson(*data.pca) + "\n");
  }
  for (const Figure& f : figs) put(f.file, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + f.svg);
  return written;
}

std::filesystem::path DefaultReportDir(const std::string& experiment) {
  return std::filesystem::path("results") / ("report_" + svg::SafeId(experiment));
}

}  // namespace tracer::analysis

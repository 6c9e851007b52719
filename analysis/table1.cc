#include "analysis/table1.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "analysis/sql_sources.h"
#include "analysis/stats.h"
#include "core/common/error.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

namespace {

double AsDouble(const SqlValue& v) {
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  if (std::holds_alternative<std::int64_t>(v)) return static_cast<double>(std::get<std::int64_t>(v));
  return std::numeric_limits<double>::quiet_NaN();
}

double Field(const CellMeans& c, const std::string& q) {
  if (q == "cbar_m") return c.cbar_m;
  if (q == "cbar_s") return c.cbar_s;
  if (q == "cbar_e") return c.cbar_e;
  if (q == "completion_time_s") return c.completion_time_s;
  if (q == "roll_rms_rad") return c.roll_rms_rad;
  if (q == "pitch_rms_rad") return c.pitch_rms_rad;
  if (q == "energy_J") return c.energy_J;
  throw InputError("unknown Table I quantity '" + q + "'");
}

}  // namespace

std::string QuantityLabel(const std::string& q, const std::string& subscript_open, const std::string& subscript_close) {
  if (q == "completion_time_s") return "completion time";
  if (q == "pitch_rms_rad") return "pitch RMS";
  if (q == "roll_rms_rad") return "roll RMS";
  if (q == "energy_J") return "episode energy";
  if (q == "cbar_m") return "C̄" + subscript_open + "M" + subscript_close;
  if (q == "cbar_s") return "C̄" + subscript_open + "S" + subscript_close;
  if (q == "cbar_e") return "C̄" + subscript_open + "E" + subscript_close;
  return q;
}

std::string Fraction(const Comparison& c) { return fmt::format("{}/{}", c.better, c.n_contexts); }

std::string ResolveExperiment(ResultStore& store, const std::string& experiment) {
  if (experiment.empty()) {
    const QueryResult r = store.Query("SELECT name FROM experiment ORDER BY experiment_id DESC LIMIT 1");
    if (r.rows.empty()) throw InputError("the database holds no experiment");
    return std::get<std::string>(r.rows[0][0]);
  }
  const QueryResult r = store.Query("SELECT count(*) FROM experiment WHERE name = :name", {{":name", experiment}});
  if (std::get<std::int64_t>(r.rows[0][0]) == 0) throw InputError("no experiment named '" + experiment + "'");
  return experiment;
}

std::map<std::string, std::map<std::string, CellMeans>> LoadCellMeans(ResultStore& store,
                                                                       const std::string& experiment) {
  const QueryResult r = store.Query(std::string(sql::kContextConditionMeans), {{":experiment", experiment}});
  std::map<std::string, std::map<std::string, CellMeans>> cells;
  for (const auto& row : r.rows) {
    CellMeans c;
    c.n_episodes = static_cast<int>(std::get<std::int64_t>(row[2]));
    c.cbar_m = AsDouble(row[3]);
    c.cbar_s = AsDouble(row[4]);
    c.cbar_e = AsDouble(row[5]);
    c.completion_time_s = AsDouble(row[6]);
    c.roll_rms_rad = AsDouble(row[7]);
    c.pitch_rms_rad = AsDouble(row[8]);
    c.energy_J = AsDouble(row[9]);
    c.mean_action = {AsDouble(row[10]), AsDouble(row[11]), AsDouble(row[12])};
    cells[std::get<std::string>(row[0])][std::get<std::string>(row[1])] = c;
  }
  return cells;
}

Comparison Compare(const Table1& t, const std::string& candidate, const std::string& reference,
                   const std::string& quantity, double tie_band) {
  Comparison c;
  c.candidate = candidate;
  c.reference = reference;
  c.quantity = quantity;
  c.tie_band = tie_band;
  for (const std::string& ctx : t.contexts) {
    const auto& row = t.cells.at(ctx);
    if (!row.count(candidate) || !row.count(reference)) continue;
    const double d = Field(row.at(candidate), quantity) - Field(row.at(reference), quantity);
    ++c.n_contexts;
    if (d == 0.0 || std::abs(d) < tie_band) {
      ++c.ties;
    } else if (d < 0.0) {
      ++c.better;
      c.better_contexts.push_back(ctx);
    } else {
      ++c.worse;
    }
  }
  c.p_value = SignTestTwoSided(c.better, c.better + c.worse);
  return c;
}

Table1 ComputeTable1(ResultStore& store, const std::string& experiment_in) {
  Table1 t;
  t.experiment = ResolveExperiment(store, experiment_in);
  t.cells = LoadCellMeans(store, t.experiment);
  {
    const QueryResult ctx = store.Query(
        "SELECT c.name FROM context c JOIN experiment x USING (experiment_id) WHERE x.name = :e ORDER BY c.context_id",
        {{":e", t.experiment}});
    for (const auto& row : ctx.rows) t.contexts.push_back(std::get<std::string>(row[0]));
    const QueryResult cond = store.Query(
        "SELECT k.name FROM condition k JOIN experiment x USING (experiment_id) WHERE x.name = :e",
        {{":e", t.experiment}});
    std::set<std::string> names;
    for (const auto& row : cond.rows) names.insert(std::get<std::string>(row[0]));
    for (const auto& need : kAnchorConditions)
      if (!names.count(need))
        throw InputError("experiment '" + t.experiment + "' has no condition named '" + need +
                         "' (Table I needs fixed, balanced, motion, stability, energy)");
    for (const auto& ctx_name : t.contexts)
      for (const auto& k : names)
        if (!t.cells[ctx_name].count(k)) t.missing.push_back(ctx_name + "/" + k);
  }
  // A tie in completion time is a difference under one decision step.
  double dt_decision = 0.2;
  {
    const QueryResult r = store.Query(
        "SELECT p.value_json FROM param p JOIN experiment x USING (experiment_id) "
        "WHERE x.name = :e AND p.scope = 'timing' AND p.name = 'dt_decision_s'",
        {{":e", t.experiment}});
    if (!r.rows.empty()) dt_decision = std::stod(std::get<std::string>(r.rows[0][0]));
  }
  struct Spec { const char* objective; const char* cost; std::vector<std::pair<const char*, double>> physical; };
  const std::vector<Spec> specs = {
      {"motion", "cbar_m", {{"completion_time_s", dt_decision}}},
      {"stability", "cbar_s", {{"pitch_rms_rad", 0.0}, {"roll_rms_rad", 0.0}}},
      {"energy", "cbar_e", {{"energy_J", 0.0}}}};
  for (const Spec& s : specs) {
    ObjectiveRow row;
    row.objective = s.objective;
    row.cost = s.cost;
    row.reward_side = Compare(t, s.objective, "balanced", s.cost, 0.0);
    for (const auto& [q, band] : s.physical) row.physical.push_back(Compare(t, s.objective, "balanced", q, band));
    for (const std::string& ctx : t.contexts) {
      const auto& cells = t.cells.at(ctx);
      bool complete = true;
      for (const auto& a : kAnchorConditions) complete = complete && cells.count(a);
      if (!complete) continue;
      ++row.argmin_n;
      std::string best;
      double best_v = std::numeric_limits<double>::infinity();
      for (const auto& a : kAnchorConditions) {
        const double v = Field(cells.at(a), s.cost);
        if (v < best_v) {
          best_v = v;
          best = a;
        }
      }
      if (best == s.objective) ++row.argmin_count;
    }
    t.rows.push_back(row);
  }
  for (const char* cost : {"cbar_m", "cbar_s", "cbar_e"})
    t.balanced_vs_fixed.push_back(Compare(t, "balanced", kFixedCondition, cost, 0.0));
  return t;
}

std::string RenderTable1Markdown(const Table1& t) {
  std::string out = fmt::format("# Table I — experiment '{}', {} contexts\n\n", t.experiment, t.contexts.size());
  out += "## Interface I (β → Θ): objective conditioning vs Balanced\n\n";
  out += "| objective | C̄_i(β^(i)) < C̄_i(β_bal) | ties | sign test p | β^(i) is argmin of the four anchors |\n";
  out += "|---|---|---|---|---|\n";
  for (const auto& r : t.rows)
    out += fmt::format("| {} | {} | {} | {:.4f} | {}/{} |\n", r.objective, Fraction(r.reward_side), r.reward_side.ties,
                       r.reward_side.p_value, r.argmin_count, r.argmin_n);
  out += "\nBalanced vs Fixed (Balanced lower):\n\n| cost | Balanced < Fixed | ties | sign test p |\n|---|---|---|---|\n";
  for (const auto& c : t.balanced_vs_fixed)
    out += fmt::format("| {} | {} | {} | {:.4f} |\n", QuantityLabel(c.quantity), Fraction(c), c.ties, c.p_value);
  out += "\n## Interface II (Θ → J): reward-side vs physical-outcome improvement relative to Balanced\n\n";
  out += "| objective | reward-side improvement | physical-outcome improvement |\n|---|---|---|\n";
  for (const auto& r : t.rows) {
    std::string phys;
    for (const auto& c : r.physical) {
      if (!phys.empty()) phys += "; ";
      phys += fmt::format("{} {}", Fraction(c), QuantityLabel(c.quantity));
      if (c.ties > 0) phys += fmt::format(" ({} ties)", c.ties);
    }
    out += fmt::format("| {} | {} | {} |\n", r.objective, Fraction(r.reward_side), phys);
  }
  out += fmt::format("\nCompletion-time ties: |difference| < {} s (one decision step). Other outcomes tie only when "
                     "equal.\n",
                     t.rows.empty() || t.rows[0].physical.empty() ? 0.2 : t.rows[0].physical[0].tie_band);
  out += "\n## Per context\n\n| context | condition | n | C̄_M | C̄_S | C̄_E | time s | roll RMS rad | pitch RMS rad | "
         "energy J | v_x | ω_z | h_body |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& ctx : t.contexts) {
    if (!t.cells.count(ctx)) continue;
    for (const auto& [k, c] : t.cells.at(ctx))
      out += fmt::format("| {} | {} | {} | {:.4f} | {:.4f} | {:.4f} | {:.2f} | {:.4f} | {:.4f} | {:.1f} | {:.3f} | "
                         "{:.3f} | {:.3f} |\n",
                         ctx, k, c.n_episodes, c.cbar_m, c.cbar_s, c.cbar_e, c.completion_time_s, c.roll_rms_rad,
                         c.pitch_rms_rad, c.energy_J, c.mean_action(0), c.mean_action(1), c.mean_action(2));
  }
  if (!t.missing.empty()) {
    out += "\nCells without a completed episode (left out of every count):";
    for (const auto& m : t.missing) out += " " + m;
    out += "\n";
  }
  return out;
}

std::string RenderTable1Csv(const Table1& t) {
  std::string out = "section,objective,quantity,better,worse,ties,n_contexts,p_value,argmin_count,argmin_n\n";
  for (const auto& r : t.rows) {
    out += fmt::format("reward,{},{},{},{},{},{},{},{},{}\n", r.objective, r.cost, r.reward_side.better,
                       r.reward_side.worse, r.reward_side.ties, r.reward_side.n_contexts, r.reward_side.p_value,
                       r.argmin_count, r.argmin_n);
    for (const auto& c : r.physical)
      out += fmt::format("physical,{},{},{},{},{},{},{},,\n", r.objective, c.quantity, c.better, c.worse, c.ties,
                         c.n_contexts, c.p_value);
  }
  for (const auto& c : t.balanced_vs_fixed)
    out += fmt::format("balanced_vs_fixed,,{},{},{},{},{},{},,\n", c.quantity, c.better, c.worse, c.ties,
                       c.n_contexts, c.p_value);
  return out;
}

namespace {
nlohmann::json ToJson(const Comparison& c) {
  return {{"candidate", c.candidate}, {"reference", c.reference}, {"quantity", c.quantity},
          {"tie_band", c.tie_band},   {"better", c.better},       {"worse", c.worse},
          {"ties", c.ties},           {"n_contexts", c.n_contexts}, {"p_value", c.p_value},
          {"better_contexts", c.better_contexts}};
}
}  // namespace

std::string RenderTable1Json(const Table1& t) {
  nlohmann::json j;
  j["experiment"] = t.experiment;
  j["contexts"] = t.contexts;
  for (const auto& r : t.rows) {
    nlohmann::json row = {{"objective", r.objective}, {"cost", r.cost}, {"reward_side", ToJson(r.reward_side)},
                          {"argmin_count", r.argmin_count}, {"argmin_n", r.argmin_n}};
    for (const auto& c : r.physical) row["physical"].push_back(ToJson(c));
    j["rows"].push_back(row);
  }
  for (const auto& c : t.balanced_vs_fixed) j["balanced_vs_fixed"].push_back(ToJson(c));
  for (const auto& [ctx, row] : t.cells)
    for (const auto& [k, c] : row)
      j["cells"].push_back({{"context", ctx}, {"condition", k}, {"n_episodes", c.n_episodes}, {"cbar_m", c.cbar_m},
                            {"cbar_s", c.cbar_s}, {"cbar_e", c.cbar_e}, {"completion_time_s", c.completion_time_s},
                            {"roll_rms_rad", c.roll_rms_rad}, {"pitch_rms_rad", c.pitch_rms_rad},
                            {"energy_J", c.energy_J},
                            {"mean_action", {c.mean_action(0), c.mean_action(1), c.mean_action(2)}}});
  j["missing"] = t.missing;
  return j.dump(2);
}

Eigen::Vector3d NormalizeAction(const Eigen::Vector3d& a, const ActionBounds& b) {
  return (2.0 * (a - b.lower).array() / (b.upper - b.lower).array() - 1.0).matrix();
}

PcaReport ComputePca(const Table1& t, const ActionBounds& bounds) {
  PcaReport p;
  p.conditions = kAnchorConditions;
  std::vector<Eigen::Vector3d> rows;
  for (const auto& ctx : t.contexts) {
    if (!t.cells.count(ctx)) continue;
    for (const auto& k : p.conditions) {
      auto it = t.cells.at(ctx).find(k);
      if (it == t.cells.at(ctx).end()) continue;
      const Eigen::Vector3d a = NormalizeAction(it->second.mean_action, bounds);
      rows.push_back(a);
      p.points.push_back({ctx, k, a, Eigen::Vector3d::Zero()});
    }
  }
  p.n_points = static_cast<int>(rows.size());
  if (rows.size() < 2) throw InputError("PCA needs at least two (context, condition) mean actions");
  Eigen::MatrixXd data(rows.size(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) data.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  const PcaResult r = Pca(data);
  p.explained_ratio = r.explained_ratio;
  p.components = r.components;
  p.pc1 = r.components.col(0);
  p.mean = r.mean;
  for (auto& pt : p.points) pt.scores = r.components.transpose() * (pt.action - r.mean);

  for (const char* k : {"motion", "stability", "energy"}) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& ctx : t.contexts) {
      if (!t.cells.count(ctx)) continue;
      const auto& row = t.cells.at(ctx);
      if (!row.count(k) || !row.count("balanced")) continue;
      sum += NormalizeAction(row.at(k).mean_action, bounds) - NormalizeAction(row.at("balanced").mean_action, bounds);
      ++n;
    }
    p.directions[k] = n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
  }
  p.cos_m_s = Cosine(p.directions["motion"], p.directions["stability"]);
  p.cos_m_e = Cosine(p.directions["motion"], p.directions["energy"]);
  p.cos_s_e = Cosine(p.directions["stability"], p.directions["energy"]);
  return p;
}

std::string RenderPcaMarkdown(const PcaReport& p) {
  std::string out = "# PCA of mean normalised actions [v_x, ω_z, h_body] (paper IV-E)\n\n";
  out += fmt::format("{} (context, condition) points over conditions balanced, motion, stability, energy.\n\n",
                     p.n_points);
  out += fmt::format("| | PC1 | PC2 | PC3 |\n|---|---|---|---|\n| explained variance | {:.2f} % | {:.2f} % | {:.2f} % |\n",
                     100 * p.explained_ratio(0), 100 * p.explained_ratio(1), 100 * p.explained_ratio(2));
  out += fmt::format("\nPC1 loading: [{:.3f}, {:.3f}, {:.3f}] (sign: v_x component positive)\n\n", p.pc1(0), p.pc1(1),
                     p.pc1(2));
  out += fmt::format("Objective-induced directions (vs Balanced): cos(M, S) = {:.3f}, cos(M, E) = {:.3f}, cos(S, E) = "
                     "{:.3f}\n",
                     p.cos_m_s, p.cos_m_e, p.cos_s_e);
  return out;
}

std::string RenderPcaJson(const PcaReport& p) {
  nlohmann::json j;
  j["conditions"] = p.conditions;
  j["n_points"] = p.n_points;
  j["explained_ratio"] = {p.explained_ratio(0), p.explained_ratio(1), p.explained_ratio(2)};
  j["pc1"] = {p.pc1(0), p.pc1(1), p.pc1(2)};
  j["cos"] = {{"motion_stability", p.cos_m_s}, {"motion_energy", p.cos_m_e}, {"stability_energy", p.cos_s_e}};
  for (const auto& [k, d] : p.directions) j["directions"][k] = {d(0), d(1), d(2)};
  for (const auto& pt : p.points)
    j["points"].push_back({{"context", pt.context}, {"condition", pt.condition},
                           {"action", {pt.action(0), pt.action(1), pt.action(2)}},
                           {"scores", {pt.scores(0), pt.scores(1), pt.scores(2)}}});
  return j.dump(2);
}

}  // namespace tracer::analysis

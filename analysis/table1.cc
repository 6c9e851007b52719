#include "analysis/table1.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "analysis/stats.h"
#include "core/common/error.h"

namespace tracer::analysis {

std::string Fraction(const Comparison& c) { return fmt::format("{}/{}", c.better, c.n_contexts); }

Comparison Compare(const Study& study, const std::string& candidate, const std::string& reference,
                   const std::string& quantity) {
  Comparison c;
  c.candidate = candidate;
  c.reference = reference;
  c.quantity = quantity;
  c.tie_band = FindQuantity(quantity).ties_within_decision_step ? study.dt_decision_s : 0.0;
  for (const std::string& ctx : study.contexts) {
    const CellMeans* a = FindCell(study.cells, ctx, candidate);
    const CellMeans* b = FindCell(study.cells, ctx, reference);
    if (!a || !b) continue;
    const double d = QuantityValue(*a, quantity) - QuantityValue(*b, quantity);
    ++c.n_contexts;
    if (d == 0.0 || std::abs(d) < c.tie_band) {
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

namespace {

// The Table I conditions must all be there; every (context, condition)
// without a completed episode is listed (conditions in name order).
void CheckConditions(const Study& s, Table1& t) {
  const std::set<std::string> names(s.conditions.begin(), s.conditions.end());
  for (const auto& need : kAnchorConditions)
    if (!names.count(need))
      throw InputError("experiment '" + s.experiment.name + "' has no condition named '" + need +
                       "' (Table I needs fixed, balanced, motion, stability, energy)");
  for (const auto& ctx : s.contexts)
    for (const auto& k : names)
      if (!FindCell(s.cells, ctx, k)) t.missing.push_back(ctx + "/" + k);
}

// Contexts where β^(i) gives the lowest C̄_i of the four anchors, over the
// contexts where all four have a cell.
void CountArgmin(const Study& s, ObjectiveRow& row) {
  for (const std::string& ctx : s.contexts) {
    bool complete = true;
    for (const auto& a : kAnchorConditions) complete = complete && FindCell(s.cells, ctx, a);
    if (!complete) continue;
    ++row.argmin_n;
    std::string best;
    double best_v = std::numeric_limits<double>::infinity();
    for (const auto& a : kAnchorConditions) {
      const double v = QuantityValue(*FindCell(s.cells, ctx, a), row.cost);
      if (v < best_v) {
        best_v = v;
        best = a;
      }
    }
    if (best == row.objective) ++row.argmin_count;
  }
}

}  // namespace

Table1 ComputeTable1(ResultStore& store, const ExperimentSelector& selector) {
  return ComputeTable1(LoadStudy(store, SelectExperiment(store, selector)));
}

Table1 ComputeTable1(const Study& s) {
  Table1 t;
  t.experiment = s.experiment.name;
  t.experiment_id = s.experiment.id;
  t.contexts = s.contexts;
  t.cells = s.cells;
  CheckConditions(s, t);
  struct Spec { const char* objective; const char* cost; std::vector<const char*> physical; };
  const std::vector<Spec> specs = {{"motion", "cbar_m", {"completion_time_s"}},
                                   {"stability", "cbar_s", {"pitch_rms_rad", "roll_rms_rad"}},
                                   {"energy", "cbar_e", {"energy_J"}}};
  for (const Spec& spec : specs) {
    ObjectiveRow row;
    row.objective = spec.objective;
    row.cost = spec.cost;
    row.reward_side = Compare(s, spec.objective, "balanced", spec.cost);
    for (const char* q : spec.physical) row.physical.push_back(Compare(s, spec.objective, "balanced", q));
    CountArgmin(s, row);
    t.rows.push_back(row);
  }
  for (const char* cost : {"cbar_m", "cbar_s", "cbar_e"})
    t.balanced_vs_fixed.push_back(Compare(s, "balanced", kFixedCondition, cost));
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

}  // namespace tracer::analysis

#include "analysis/table1/table1.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "analysis/common/stats.h"
#include "analysis/common/text.h"
#include "core/common/error.h"

namespace tracer::analysis {

namespace {

constexpr const char* kTable1Roles = "Table I compares the roles fixed, balanced, anchor:motion, anchor:stability "
                                     "and anchor:energy";

// Contexts where β^(i) gives the lowest C̄_i of the four anchors, over the
// contexts where all four have a cell.
void CountArgmin(const Study& s, const std::string& anchor, ObjectiveRow& row) {
  std::vector<std::string> anchors;
  for (Role r : kAnchorRoles) anchors.push_back(s.RequireRole(r, kTable1Roles));
  for (const std::string& ctx : s.contexts) {
    bool complete = true;
    for (const auto& a : anchors) complete = complete && FindCell(s.cells, ctx, a);
    if (!complete) continue;
    ++row.argmin_n;
    std::string best;
    double best_v = std::numeric_limits<double>::infinity();
    for (const auto& a : anchors) {
      const double v = QuantityValue(*FindCell(s.cells, ctx, a), row.cost);
      if (v < best_v) {
        best_v = v;
        best = a;
      }
    }
    if (best == anchor) ++row.argmin_count;
  }
}

}  // namespace

Table1 ComputeTable1(ResultStore& store, const ExperimentSelector& selector) {
  return ComputeTable1(LoadStudy(store, SelectExperiment(store, selector)));
}

Table1 Table1Cells(const Study& s) {
  Table1 t;
  t.experiment = s.experiment.name;
  t.experiment_id = s.experiment.id;
  t.contexts = s.contexts;
  t.cells = s.cells;
  const std::set<std::string> names(s.conditions.begin(), s.conditions.end());
  for (const auto& ctx : s.contexts)
    for (const auto& k : names)
      if (!FindCell(s.cells, ctx, k)) t.missing.push_back(ctx + "/" + k);
  return t;
}

Table1 ComputeTable1(const Study& s) {
  const std::string& fixed = s.RequireRole(Role::kFixed, kTable1Roles);
  const std::string& balanced = s.RequireRole(Role::kBalanced, kTable1Roles);
  Table1 t = Table1Cells(s);
  t.fixed = fixed;
  t.balanced = balanced;
  if (const auto b = s.theta_bounds.find(balanced); b != s.theta_bounds.end()) t.theta_bounds = b->second;
  // Per objective (Table I's rows): its cost and its physical outcomes.
  struct Spec { Role anchor; const char* cost; std::vector<const char*> physical; };
  const std::vector<Spec> specs = {{Role::kMotion, "cbar_m", {"completion_time_s"}},
                                   {Role::kStability, "cbar_s", {"pitch_rms_rad", "roll_rms_rad"}},
                                   {Role::kEnergy, "cbar_e", {"energy_J"}}};
  for (const Spec& spec : specs) {
    const std::string& anchor = s.RequireRole(spec.anchor, kTable1Roles);
    ObjectiveRow row;
    row.objective = ObjectiveOf(spec.anchor);
    row.condition = anchor;
    row.cost = spec.cost;
    row.reward_side = Compare(s, anchor, balanced, spec.cost);
    for (const char* q : spec.physical) row.physical.push_back(Compare(s, anchor, balanced, q));
    CountArgmin(s, anchor, row);
    t.rows.push_back(row);
  }
  for (const char* cost : {"cbar_m", "cbar_s", "cbar_e"}) t.balanced_vs_fixed.push_back(Compare(s, balanced, fixed, cost));
  // Holm over every Wilcoxon test of the table: one family.
  std::vector<Comparison*> family;
  for (ObjectiveRow& r : t.rows) {
    family.push_back(&r.reward_side);
    for (Comparison& c : r.physical) family.push_back(&c);
  }
  for (Comparison& c : t.balanced_vs_fixed) family.push_back(&c);
  AdjustHolm(family);
  for (const ObjectiveRow& r : t.rows) t.goals.push_back(CompareGoals(s, r.condition, balanced));
  t.goals.push_back(CompareGoals(s, balanced, fixed));
  // The baselines a policy must beat (a steered constant command, ...): the
  // conditions without a role. Their tests are a family of their own per
  // baseline, so adding a baseline leaves the paper's table unchanged.
  for (const std::string& b : s.conditions) {
    if (s.RoleOf(b) != Role::kNone) continue;
    BaselineRow row;
    row.condition = b;
    row.goals.push_back(CompareGoals(s, balanced, b));
    for (const ObjectiveRow& r : t.rows) {
      row.goals.push_back(CompareGoals(s, r.condition, b));
      row.costs.push_back(Compare(s, r.condition, b, r.cost));
    }
    std::vector<Comparison*> own;
    for (Comparison& c : row.costs) own.push_back(&c);
    AdjustHolm(own);
    t.baselines.push_back(std::move(row));
  }
  return t;
}

namespace {

std::string PhysicalSummary(const ObjectiveRow& r) {
  std::string phys;
  for (const auto& c : r.physical) {
    if (!phys.empty()) phys += "; ";
    phys += fmt::format("{} {}", Fraction(c), QuantityLabel(c.quantity));
    if (c.ties > 0) phys += fmt::format(" ({} ties)", c.ties);
    if (c.excluded > 0) phys += " [" + ExclusionNote(c) + "]";
  }
  return phys;
}

void PerContextMarkdown(const Table1& t, std::string& out) {
  out += "\n## Per context\n\nReward side (C̄) over completed episodes; physical outcomes over the episodes that "
         "reached the goal (— when none did).\n\n| context | condition | n | outcomes |";
  std::string rule = "|---|---|---|---|";
  for (const Quantity& q : Quantities()) {
    out += " " + QuantityLabel(std::string(q.name)) + " |";
    rule += "---|";
  }
  out += " v_x | ω_z | h_body |\n" + rule + "---|---|---|\n";
  for (const auto& ctx : t.contexts) {
    if (!t.cells.count(ctx)) continue;
    for (const auto& [k, c] : t.cells.at(ctx)) {
      out += fmt::format("| {} | {} | {} | {} |", ctx, k, c.n_episodes, OutcomeSummary(c));
      for (const Quantity& q : Quantities()) out += " " + FixedOrDash(c.*(q.member), q.decimals) + " |";
      out += fmt::format(" {} | {} | {} |\n", FixedOrDash(c.mean_action(0), 3), FixedOrDash(c.mean_action(1), 3),
                         FixedOrDash(c.mean_action(2), 3));
    }
  }
}

nlohmann::json CellJson(const std::string& ctx, const std::string& k, const CellMeans& c) {
  nlohmann::json j = {{"context", ctx},        {"condition", k},          {"n_episodes", c.n_episodes},
                      {"n_goal", c.n_goal},    {"n_fall", c.n_fall},      {"n_timeout", c.n_timeout},
                      {"n_failed", c.n_failed}};
  for (const Quantity& q : Quantities()) j[std::string(q.name)] = c.*(q.member);
  j["mean_action"] = {c.mean_action(0), c.mean_action(1), c.mean_action(2)};
  return j;
}

}  // namespace

std::string RenderTable1Markdown(const Table1& t) {
  std::string out = fmt::format("# Table I — experiment '{}' (id {}), {} contexts\n\n", t.experiment,
                                t.experiment_id, t.contexts.size());
  out += "## Interface I (β → Θ): objective conditioning vs Balanced\n\n";
  out += "| objective | C̄_i(β^(i)) < C̄_i(β_bal) | ties | sign test p | mean Δ [95 % CI] | Wilcoxon p | Holm p | "
         "d_z | β^(i) is argmin of the four anchors |\n";
  out += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : t.rows)
    out += fmt::format("| {} | {} | {} | {:.4f} | {} | {} | {}/{} |\n", r.objective, Fraction(r.reward_side),
                       r.reward_side.ties, r.reward_side.p_value, FormatInterval(r.reward_side.stats),
                       FormatTests(r.reward_side.stats), r.argmin_count, r.argmin_n);
  out += "\nBalanced vs Fixed (Balanced lower):\n\n| cost | Balanced < Fixed | ties | sign test p | mean Δ [95 % CI] | "
         "Wilcoxon p | Holm p | d_z |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : t.balanced_vs_fixed)
    out += fmt::format("| {} | {} | {} | {:.4f} | {} | {} |\n", QuantityLabel(c.quantity), Fraction(c), c.ties,
                       c.p_value, FormatInterval(c.stats), FormatTests(c.stats));
  out += "\nMean Δ: candidate − reference, averaged over contexts (repeats are averaged within a context first), "
         "with its 95 % cluster-bootstrap interval over contexts; Wilcoxon: two-sided signed-rank p; Holm: adjusted "
         "over the table's ten tests; d_z: mean Δ / SD of the differences.\n";
  out += "\n## Goal rates\n\n| condition | reference | goals | reference goals | discordant pairs "
         "(only condition / only reference) | McNemar p |\n|---|---|---|---|---|---|\n";
  out += GoalRateRows(t.goals);
  if (!t.baselines.empty()) {
    out += "\n## Against the baselines (conditions without a role)\n\nGoal rates of Balanced and the anchors "
           "against each baseline, and each objective's anchor on its own cost (anchor lower; Holm over the three "
           "tests of each baseline).\n\n| condition | reference | goals | reference goals | discordant pairs "
           "(only condition / only reference) | McNemar p |\n|---|---|---|---|---|---|\n";
    for (const BaselineRow& b : t.baselines) out += GoalRateRows(b.goals);
    out += "\n| baseline | objective | C̄_i(β^(i)) < baseline's | ties | sign test p | mean Δ [95 % CI] | Wilcoxon p | "
           "Holm p | d_z |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const BaselineRow& b : t.baselines)
      for (std::size_t i = 0; i < b.costs.size(); ++i)
        out += fmt::format("| {} | {} | {} | {} | {:.4f} | {} | {} |\n", b.condition, t.rows[i].objective,
                           Fraction(b.costs[i]), b.costs[i].ties, b.costs[i].p_value, FormatInterval(b.costs[i].stats),
                           FormatTests(b.costs[i].stats));
  }
  out += "\n## Interface II (Θ → J): reward-side vs physical-outcome improvement relative to Balanced\n\n";
  out += "| objective | reward-side improvement | physical-outcome improvement | failure-aware physical |\n"
         "|---|---|---|---|\n";
  for (const auto& r : t.rows) {
    std::string aware;
    for (const auto& c : r.physical)
      aware += (aware.empty() ? "" : "; ") + FailureAwareFraction(c) + " " + QuantityLabel(c.quantity);
    out += fmt::format("| {} | {} | {} | {} |\n", r.objective, Fraction(r.reward_side), PhysicalSummary(r), aware);
  }
  out += "\nPhysical mean Δ [95 % CI] (candidate − Balanced, contexts where both reached the goal): ";
  std::string phys;
  for (const auto& r : t.rows)
    for (const auto& c : r.physical)
      phys += (phys.empty() ? "" : "; ") + fmt::format("{} {} {} (Wilcoxon p {:.4f}, Holm p {:.4f})", r.objective,
                                                        QuantityLabel(c.quantity), FormatInterval(c.stats),
                                                        c.stats.wilcoxon_p, c.stats.holm_p);
  out += phys + ". Failure-aware: a context where the anchor did not reach the goal counts as not improved.\n";
  out += fmt::format("\nCompletion-time ties: |difference| < {} s (one decision step). Other outcomes tie only when "
                     "equal. The reward side counts every context where both have completed episodes; physical "
                     "outcomes count only contexts where every episode of both reached the goal (a fall, timeout or "
                     "failed episode on either side excludes the context).\n",
                     t.rows.empty() || t.rows[0].physical.empty() ? 0.2 : t.rows[0].physical[0].tie_band);
  PerContextMarkdown(t, out);
  if (!t.missing.empty()) {
    out += "\nCells without a completed episode (left out of every count):";
    for (const auto& m : t.missing) out += " " + m;
    out += "\n";
  }
  return out;
}

std::string RenderTable1Csv(const Table1& t) {
  std::string out =
      "section,objective,quantity,better,worse,ties,n_contexts,p_value,argmin_count,argmin_n,excluded\n";
  for (const auto& r : t.rows) {
    out += fmt::format("reward,{},{},{},{},{},{},{},{},{},0\n", r.objective, r.cost, r.reward_side.better,
                       r.reward_side.worse, r.reward_side.ties, r.reward_side.n_contexts, r.reward_side.p_value,
                       r.argmin_count, r.argmin_n);
    for (const auto& c : r.physical)
      out += fmt::format("physical,{},{},{},{},{},{},{},,,{}\n", r.objective, c.quantity, c.better, c.worse, c.ties,
                         c.n_contexts, c.p_value, c.excluded);
  }
  for (const auto& c : t.balanced_vs_fixed)
    out += fmt::format("balanced_vs_fixed,,{},{},{},{},{},{},,,0\n", c.quantity, c.better, c.worse, c.ties,
                       c.n_contexts, c.p_value);
  for (const BaselineRow& b : t.baselines)
    for (std::size_t i = 0; i < b.costs.size(); ++i) {
      const Comparison& c = b.costs[i];
      out += fmt::format("vs_baseline:{},{},{},{},{},{},{},{},,,0\n", b.condition, t.rows[i].objective, c.quantity,
                         c.better, c.worse, c.ties, c.n_contexts, c.p_value);
    }
  return out;
}

std::string RenderTable1Json(const Table1& t) {
  nlohmann::json j;
  j["experiment"] = t.experiment;
  j["experiment_id"] = t.experiment_id;
  j["contexts"] = t.contexts;
  for (const auto& r : t.rows) {
    nlohmann::json row = {{"objective", r.objective}, {"cost", r.cost}, {"reward_side", ComparisonJson(r.reward_side)},
                          {"argmin_count", r.argmin_count}, {"argmin_n", r.argmin_n}};
    for (const auto& c : r.physical) row["physical"].push_back(ComparisonJson(c));
    j["rows"].push_back(row);
  }
  for (const auto& c : t.balanced_vs_fixed) j["balanced_vs_fixed"].push_back(ComparisonJson(c));
  j["goals"] = nlohmann::json::array();
  for (const auto& g : t.goals) j["goals"].push_back(GoalComparisonJson(g));
  j["baselines"] = nlohmann::json::array();
  for (const BaselineRow& b : t.baselines) {
    nlohmann::json row = {{"condition", b.condition}, {"goals", nlohmann::json::array()}, {"costs", nlohmann::json::array()}};
    for (const auto& g : b.goals) row["goals"].push_back(GoalComparisonJson(g));
    for (const auto& c : b.costs) row["costs"].push_back(ComparisonJson(c));
    j["baselines"].push_back(row);
  }
  for (const auto& [ctx, row] : t.cells)
    for (const auto& [k, c] : row) j["cells"].push_back(CellJson(ctx, k, c));
  j["missing"] = t.missing;
  return j.dump(2);
}

}  // namespace tracer::analysis

#include "analysis/calibration/calibration.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "analysis/common/rows.h"
#include "analysis/common/text.h"
#include "analysis/compare/compare.h"
#include "analysis/sql_sources.h"
#include "core/calibration/fit.h"
#include "core/calibration/outcome.h"
#include "core/common/error.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

namespace {

double Mean(const std::map<std::string, double>& m) {
  double s = 0;
  for (const auto& [k, v] : m) s += v;
  return m.empty() ? std::nan("") : s / static_cast<double>(m.size());
}

std::vector<double> Values(const std::map<std::string, double>& m) {
  std::vector<double> out;
  for (const auto& [k, v] : m) out.push_back(v);
  return out;
}

bool SameEta(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 1e-9;
}

// Paired regret difference candidate − reference over the contexts in both.
CalibrationReport::RegretComparison CompareRegret(const std::string& candidate,
                                                  const std::map<std::string, double>& mine,
                                                  const std::string& reference,
                                                  const std::map<std::string, double>& theirs) {
  CalibrationReport::RegretComparison c{candidate, reference, {}, {}};
  for (const auto& [context, v] : mine)
    if (const auto it = theirs.find(context); it != theirs.end()) c.differences.push_back(v - it->second);
  c.stats = ComparePaired(c.differences, 0.0);
  return c;
}

}  // namespace

calibration::PhysicalOutcome PhysicalOutcomeOf(const CellMeans& c) {
  return {c.AllReachedGoal(), c.completion_time_s, c.attitude_rms_rad, c.energy_J};
}

std::string FormatTriple(const std::array<double, 3>& w) {
  return fmt::format("({:.2f}, {:.2f}, {:.2f})", w[0], w[1], w[2]);
}

CalibrationReport ComputeCalibrationReport(ResultStore& store, const Study& study,
                                           const std::filesystem::path& oracle_db) {
  const calibration::CalibrationTable sweep = calibration::LoadCalibrationTable(oracle_db);
  CalibrationReport r;
  r.experiment = study.experiment;
  r.oracle_experiment = sweep.experiment;
  r.contexts = study.contexts;
  const std::string& balanced =
      study.RequireRole(Role::kBalanced, "the calibration report compares every condition's outcomes with it");
  std::map<std::string, std::size_t> in_sweep;
  for (std::size_t c = 0; c < sweep.contexts.size(); ++c) in_sweep[sweep.contexts[c]] = c;
  for (const std::string& c : study.contexts) r.oracle_contexts += in_sweep.count(c);
  if (r.oracle_contexts == 0)
    throw InputError(oracle_db.string() + ": the sweep shares no context (with a goal-reaching episode) with experiment '" +
                     study.experiment.name + "'");

  // Per condition, in spec order: its Objective plugin, η and the mean β per context.
  std::vector<CalibrationReport::Condition> conditions;
  for (const QueryRows::Row row :
       RunQuery(store, sql::k_calibration_conditions_sql, {{":experiment_id", study.experiment.id}})) {
    if (conditions.empty() || conditions.back().name != row.Text("name")) {
      CalibrationReport::Condition k;
      k.name = row.Text("name");
      k.objective_plugin = row.Text("objective_plugin");
      k.eta = {row.Double("eta_m"), row.Double("eta_s"), row.Double("eta_e")};
      conditions.push_back(std::move(k));
    }
    if (const std::optional<std::string> context = row.OptText("context"))
      conditions.back().beta[*context] = {row.Double("beta_m"), row.Double("beta_s"), row.Double("beta_e")};
  }
  for (CalibrationReport::Condition& k : conditions) {
    std::array<std::vector<double>, 3> vs_balanced;  // time, attitude, energy: mine − Balanced's
    for (const std::string& context : study.contexts) {
      // A context or cell without a stored episode (a run with --contexts,
      // or one still in progress) has nothing to compare.
      const auto cells = study.cells.find(context);
      if (cells == study.cells.end()) continue;
      const auto& row_cells = cells->second;
      const auto mine = row_cells.find(k.name);
      if (mine == row_cells.end()) continue;
      k.goals += mine->second.n_goal;
      k.episodes += mine->second.n_stored();
      const auto bal = row_cells.find(balanced);
      if (k.name != balanced && bal != row_cells.end() && mine->second.AllReachedGoal() &&
          bal->second.AllReachedGoal()) {
        ++k.compared;
        k.time_lower += mine->second.completion_time_s < bal->second.completion_time_s;
        k.attitude_lower += mine->second.attitude_rms_rad < bal->second.attitude_rms_rad;
        k.energy_lower += mine->second.energy_J < bal->second.energy_J;
        vs_balanced[0].push_back(mine->second.completion_time_s - bal->second.completion_time_s);
        vs_balanced[1].push_back(mine->second.attitude_rms_rad - bal->second.attitude_rms_rad);
        vs_balanced[2].push_back(mine->second.energy_J - bal->second.energy_J);
      }
      const auto s = in_sweep.find(context);
      if (s == in_sweep.end()) continue;
      const std::size_t c = s->second;
      const calibration::NormalisedOutcome j = calibration::Normalise(PhysicalOutcomeOf(mine->second), sweep.reference[c]);
      k.regret[context] = calibration::Omega(k.eta, j) - calibration::Omega(k.eta, sweep.outcome[c][sweep.Oracle(c, k.eta)]);
    }
    k.mean_regret = Mean(k.regret);
    k.regret_ci95 = BootstrapMeanCi95(Values(k.regret));
    k.goal_ci95 = k.episodes > 0 ? ClopperPearson95(k.goals, k.episodes)
                                 : std::array<double, 2>{std::nan(""), std::nan("")};
    // Sign-test ties as the counts above: only exact equality.
    if (k.name != balanced)
      for (const std::vector<double>& d : vs_balanced) k.physical_vs_balanced.push_back(ComparePaired(d, 0.0));
    r.conditions.push_back(std::move(k));
  }
  for (const CalibrationReport::Condition& k : r.conditions) {
    const bool seen = std::any_of(r.beta_equals_eta.begin(), r.beta_equals_eta.end(),
                                  [&](const auto& p) { return SameEta(p.eta, k.eta); });
    if (seen) continue;
    CalibrationReport::SweepPick p;
    p.eta = k.eta;
    const std::size_t b = calibration::AnchorPick(sweep, k.eta);
    p.candidate = sweep.candidates[b].name;
    std::map<std::string, double> regret;
    for (const std::string& context : study.contexts)
      if (const auto s = in_sweep.find(context); s != in_sweep.end()) regret[context] = sweep.Regret(s->second, b, k.eta);
    p.mean_regret = Mean(regret);
    p.regret = std::move(regret);
    r.beta_equals_eta.push_back(p);
  }
  // Each condition whose β is not fixed against every reference with its η.
  for (const CalibrationReport::Condition& k : r.conditions) {
    if (k.objective_plugin == "anchor") continue;
    for (const CalibrationReport::Condition& other : r.conditions)
      if (&other != &k && SameEta(other.eta, k.eta))
        r.regret_comparisons.push_back(CompareRegret(k.name, k.regret, other.name, other.regret));
    for (const CalibrationReport::SweepPick& p : r.beta_equals_eta)
      if (SameEta(p.eta, k.eta))
        r.regret_comparisons.push_back(CompareRegret(k.name, k.regret, "β = η (" + p.candidate + ")", p.regret));
  }
  std::vector<PairedComparison*> family;
  for (CalibrationReport::RegretComparison& c : r.regret_comparisons) family.push_back(&c.stats);
  for (CalibrationReport::Condition& k : r.conditions)
    for (PairedComparison& c : k.physical_vs_balanced) family.push_back(&c);
  ApplyHolm(family);
  return r;
}

std::string RenderCalibrationMarkdown(const CalibrationReport& r) {
  std::string o = "# Objective calibration: " + r.experiment.name + "\n\n";
  o += fmt::format(
      "Physical outcome against Balanced per context (episodes that reached the goal; lower is better for all "
      "three), and the regret against the per-context oracle of the sweep `{}` ({} of the {} contexts; "
      "docs/calibration.md).\n\n",
      r.oracle_experiment, r.oracle_contexts, r.contexts.size());
  o += "| condition | Objective | η | goals (95 % CI) | compared | time lower | attitude lower | energy lower | mean "
       "regret | regret 95 % CI |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& k : r.conditions)
    o += fmt::format("| {} | {} | {} | {}/{} {} | {} | {} | {} | {} | {:.4f} | {} |\n", k.name, k.objective_plugin,
                     FormatTriple(k.eta), k.goals, k.episodes, FormatBounds(k.goal_ci95), k.compared,
                     k.time_lower, k.attitude_lower, k.energy_lower, k.mean_regret,
                     FormatBounds(k.regret_ci95));
  o += "\nβ = η read off the sweep (the candidate nearest to η):\n\n| η | candidate | mean regret |\n|---|---|---|\n";
  for (const auto& p : r.beta_equals_eta)
    o += fmt::format("| {} | {} | {:.4f} |\n", FormatTriple(p.eta), p.candidate, p.mean_regret);
  o += "\nRegret against each reference with the same η (difference candidate − reference over the contexts both "
       "have; negative: the candidate's regret is lower), 95 % cluster-bootstrap interval over contexts; Holm over "
       "every Wilcoxon test of this report:\n\n| candidate | reference | contexts | mean difference [95 % CI] | "
       "lower / higher | sign p | wilcoxon p | holm p | effect size |\n|---|---|---|---|---|---|---|---|---|\n";
  // PairedComparison counts d > 0 as `better` (inference.h); here d > 0 is
  // a higher regret, so "lower" is its `worse`.
  for (const auto& c : r.regret_comparisons)
    o += fmt::format("| {} | {} | {} | {} | {} / {} | {} | {} | {} | {} |\n", c.candidate, c.reference, c.stats.n,
                     FormatInterval(c.stats), c.stats.worse, c.stats.better, FormatP(c.stats.sign_p),
                     FormatP(c.stats.wilcoxon_p), FormatP(c.stats.holm_p), FixedOrDash(c.stats.effect_size, 2));
  o += "\nPhysical outcome against Balanced over the compared contexts (difference condition − Balanced; negative: "
       "lower):\n\n| condition | quantity | mean difference [95 % CI] | lower / higher | sign p | wilcoxon p | holm p "
       "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& k : r.conditions)
    for (std::size_t q = 0; q < k.physical_vs_balanced.size(); ++q) {
      const PairedComparison& c = k.physical_vs_balanced[q];
      o += fmt::format("| {} | {} | {} | {} / {} | {} | {} | {} |\n", k.name, CalibrationReport::kPhysical[q],
                       FormatInterval(c), c.worse, c.better, FormatP(c.sign_p), FormatP(c.wilcoxon_p),
                       FormatP(c.holm_p));
    }
  // One row per context, one column per condition.
  auto per_context = [&](const std::string& title, auto cell) {
    o += "\n" + title + ":\n\n| context |";
    for (const auto& k : r.conditions) o += " " + k.name + " |";
    o += "\n|---|";
    for (std::size_t i = 0; i < r.conditions.size(); ++i) o += "---|";
    o += "\n";
    for (const std::string& c : r.contexts) {
      o += "| " + c + " |";
      for (const auto& k : r.conditions) o += " " + cell(k, c) + " |";
      o += "\n";
    }
  };
  per_context("Regret per context (— where the sweep has no goal-reaching episode there)",
              [](const CalibrationReport::Condition& k, const std::string& c) {
                const auto it = k.regret.find(c);
                return it == k.regret.end() ? std::string("—") : fmt::format("{:.3f}", it->second);
              });
  per_context("Chosen β per context (mean over decisions)", [](const CalibrationReport::Condition& k, const std::string& c) {
    const auto it = k.beta.find(c);
    return it == k.beta.end() ? std::string("—") : FormatTriple(it->second);
  });
  return o;
}

std::string RenderCalibrationJson(const CalibrationReport& r) {
  nlohmann::json conds = nlohmann::json::array();
  for (const auto& k : r.conditions) {
    nlohmann::json beta = nlohmann::json::object();
    for (const auto& [c, b] : k.beta) beta[c] = b;
    conds.push_back({{"condition", k.name}, {"objective_plugin", k.objective_plugin}, {"eta", k.eta},
                     {"goals", k.goals}, {"episodes", k.episodes}, {"compared", k.compared},
                     {"time_lower", k.time_lower}, {"attitude_lower", k.attitude_lower},
                     {"energy_lower", k.energy_lower}, {"mean_regret", k.mean_regret}, {"regret", k.regret},
                     {"regret_ci95", k.regret_ci95}, {"goal_rate_ci95", k.goal_ci95}, {"beta", beta}});
    for (std::size_t q = 0; q < k.physical_vs_balanced.size(); ++q)
      conds.back()["vs_balanced"][CalibrationReport::kPhysical[q]] = PairedComparisonJson(k.physical_vs_balanced[q]);
  }
  nlohmann::json regret_rows = nlohmann::json::array();
  for (const auto& c : r.regret_comparisons) {
    nlohmann::json row = PairedComparisonJson(c.stats);
    row["candidate"] = c.candidate;
    row["reference"] = c.reference;
    row["differences"] = c.differences;
    regret_rows.push_back(std::move(row));
  }
  nlohmann::json picks = nlohmann::json::array();
  for (const auto& p : r.beta_equals_eta)
    picks.push_back({{"eta", p.eta}, {"candidate", p.candidate}, {"mean_regret", p.mean_regret}});
  return nlohmann::json({{"experiment", r.experiment.name},
                         {"oracle_experiment", r.oracle_experiment},
                         {"oracle_contexts", r.oracle_contexts},
                         {"conditions", conds},
                         {"beta_equals_eta", picks},
                         {"regret_comparisons", regret_rows}})
      .dump(1);
}

}  // namespace tracer::analysis

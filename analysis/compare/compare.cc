#include "analysis/compare/compare.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "analysis/common/stats.h"
#include "analysis/common/text.h"
#include "core/common/error.h"

namespace tracer::analysis {

namespace {

// Physical quantities: true when the pair can be compared; else counts the
// context as excluded with its reasons.
bool BothReachedGoal(const CellMeans& a, const CellMeans& b, const std::string& ctx, Comparison& c) {
  if (a.AllReachedGoal() && b.AllReachedGoal()) return true;
  ++c.excluded;
  if (!a.AllReachedGoal()) ++c.candidate_failed;
  c.excluded_contexts.push_back(ctx);
  if (a.n_fall + b.n_fall > 0) ++c.excluded_fall;
  if (a.n_timeout + b.n_timeout > 0) ++c.excluded_timeout;
  if (a.n_failed + b.n_failed > 0) ++c.excluded_failed;
  return false;
}

void Count(double d, const std::string& ctx, Comparison& c) {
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

}  // namespace

std::string Fraction(const Comparison& c) { return fmt::format("{}/{}", c.better, c.n_contexts); }
std::string FailureAwareFraction(const Comparison& c) {
  return fmt::format("{}/{}", c.better, c.n_contexts + c.candidate_failed);
}

std::string ExclusionNote(const Comparison& c) {
  if (c.excluded == 0) return "";
  return fmt::format("excluded: {} context{} (fall {}, timeout {}, failed {})", c.excluded, c.excluded == 1 ? "" : "s",
                     c.excluded_fall, c.excluded_timeout, c.excluded_failed);
}

Comparison Compare(const Study& study, const std::string& candidate, const std::string& reference,
                   const std::string& quantity) {
  const Quantity& q = FindQuantity(quantity);
  Comparison c;
  c.candidate = candidate;
  c.reference = reference;
  c.quantity = quantity;
  c.tie_band = q.ties_within_decision_step ? study.dt_decision_s : 0.0;
  for (const std::string& ctx : study.contexts) {
    const CellMeans* a = FindStoredCell(study.cells, ctx, candidate);
    const CellMeans* b = FindStoredCell(study.cells, ctx, reference);
    if (!a || !b) continue;  // nothing stored on a side: a missing cell, listed as such
    if (q.side == Quantity::Side::kPhysical) {
      if (!BothReachedGoal(*a, *b, ctx, c)) continue;
    } else if (a->n_episodes == 0 || b->n_episodes == 0) {
      continue;
    }
    const double d = a->*(q.member) - b->*(q.member);
    Count(d, ctx, c);
    c.differences.push_back(d);
  }
  c.p_value = SignTestTwoSided(c.better, c.better + c.worse);
  c.stats = ComparePaired(c.differences, c.tie_band);
  return c;
}

void AdjustHolm(const std::vector<Comparison*>& family) {
  std::vector<PairedComparison*> rows;
  for (Comparison* c : family) rows.push_back(&c->stats);
  ApplyHolm(rows);
}

CompareReport ComputeComparisons(const Study& study, const CompareRequest& request) {
  auto check = [&](const std::string& k) {
    if (std::find(study.conditions.begin(), study.conditions.end(), k) != study.conditions.end()) return;
    std::string have;
    for (const std::string& c : study.conditions) have += (have.empty() ? "" : ", ") + c;
    throw InputError(fmt::format("experiment '{}' has no condition named '{}' (it has: {})", study.experiment.name, k,
                                 have));
  };
  if (request.candidates.empty()) throw InputError("compare needs at least one candidate condition");
  check(request.reference);
  const std::vector<std::string>& quantities =
      request.quantities.empty() ? kDefaultCompareQuantities : request.quantities;
  for (const std::string& q : quantities) FindQuantity(q);
  CompareReport r;
  r.experiment = study.experiment;
  r.contexts = study.contexts;
  r.dt_decision_s = study.dt_decision_s;
  for (const std::string& k : request.candidates) {
    check(k);
    if (k == request.reference) throw InputError("candidate '" + k + "' is also the reference");
    for (const std::string& q : quantities) r.rows.push_back(Compare(study, k, request.reference, q));
  }
  std::vector<Comparison*> family;
  for (Comparison& c : r.rows) family.push_back(&c);
  AdjustHolm(family);
  for (const std::string& k : request.candidates) r.goals.push_back(CompareGoals(study, k, request.reference));
  return r;
}

std::string RenderCompareMarkdown(const CompareReport& r) {
  std::string out = fmt::format("# Comparisons — experiment '{}' (id {}), {} contexts\n\n", r.experiment.name,
                                r.experiment.id, r.contexts.size());
  out += "Lower is better. Reward-side costs (C̄) compare every context where both conditions have completed "
         "episodes; physical outcomes only contexts where every episode of both reached the goal (the others are "
         "excluded and counted). Completion times within " +
         fmt::format("{} s (one decision step) are ties.\n\n", r.dt_decision_s);
  out += "Mean Δ is candidate − reference averaged over the compared contexts (negative: the candidate's is "
         "lower), with its 95 % cluster-bootstrap interval over contexts (10 000 resamples, fixed seed); Wilcoxon p "
         "is the two-sided signed-rank test, Holm p its adjustment over every row of this table, d_z the mean "
         "difference in standard deviations of the differences.\n\n";
  if (r.join) {
    out += fmt::format("Across two experiments: candidates from '{}', the reference from '{}', over the {} contexts they "
                       "share by content (a context's stored spec without its name); repeats paired by index.\n\n",
                       r.join->first, r.join->second, r.join->matched.size());
    out += "| context | in the second experiment |\n|---|---|\n";
    for (const auto& [a, b] : r.join->matched) out += fmt::format("| {} | {} |\n", a, b);
    auto list = [](const std::vector<std::string>& v) {
      std::string s;
      for (const std::string& c : v) s += (s.empty() ? "" : ", ") + c;
      return s.empty() ? std::string("none") : s;
    };
    out += fmt::format("\nWithout a match: in '{}' {}; in '{}' {}.\n\n", r.join->first, list(r.join->only_first),
                       r.join->second, list(r.join->only_second));
  }
  out += "| candidate | reference | quantity | better | worse | ties | n | excluded | sign test p | mean Δ [95 % CI] "
         "| Wilcoxon p | Holm p | d_z |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : r.rows)
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.4f} | {} | {} |\n", c.candidate, c.reference,
                       QuantityLabel(c.quantity), c.better, c.worse, c.ties, c.n_contexts,
                       c.excluded == 0 ? std::string("0")
                                       : fmt::format("{} (fall {}, timeout {}, failed {})", c.excluded,
                                                     c.excluded_fall, c.excluded_timeout, c.excluded_failed),
                       c.p_value, FormatInterval(c.stats), FormatTests(c.stats));
  out += "\nGoal rates (Clopper–Pearson 95 % intervals; McNemar's exact test over the episodes paired by context and "
         "repeat):\n\n| candidate | reference | candidate goals | reference goals | discordant (only candidate / only "
         "reference) | McNemar p |\n|---|---|---|---|---|---|\n";
  out += GoalRateRows(r.goals);
  return out;
}

std::string RenderCompareCsv(const CompareReport& r) {
  std::string out =
      "candidate,reference,quantity,better,worse,ties,n_contexts,excluded,excluded_fall,excluded_timeout,"
      "excluded_failed,p_value\n";
  for (const Comparison& c : r.rows)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(c.candidate), CsvField(c.reference), c.quantity,
                       c.better, c.worse, c.ties, c.n_contexts, c.excluded, c.excluded_fall, c.excluded_timeout,
                       c.excluded_failed, c.p_value);
  return out;
}

namespace {
// A JSON number, or null for NaN and infinities (JSON has neither).
nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

GoalRate GoalRateOf(const Study& study, const std::string& condition) {
  GoalRate g;
  g.condition = condition;
  if (const auto it = study.reached.find(condition); it != study.reached.end())
    for (const auto& [key, reached] : it->second) {
      ++g.episodes;
      g.goals += reached ? 1 : 0;
    }
  g.rate = g.episodes > 0 ? static_cast<double>(g.goals) / g.episodes : std::nan("");
  g.ci95 = g.episodes > 0 ? ClopperPearson95(g.goals, g.episodes) : std::array<double, 2>{std::nan(""), std::nan("")};
  return g;
}

GoalComparison CompareGoals(const Study& study, const std::string& candidate, const std::string& reference) {
  GoalComparison g;
  g.candidate = GoalRateOf(study, candidate);
  g.reference = GoalRateOf(study, reference);
  const auto a = study.reached.find(candidate), b = study.reached.find(reference);
  if (a == study.reached.end() || b == study.reached.end()) return g;
  for (const auto& [key, reached] : a->second) {
    const auto other = b->second.find(key);
    if (other == b->second.end()) continue;
    ++g.pairs;
    if (reached && !other->second) ++g.only_candidate;
    if (!reached && other->second) ++g.only_reference;
  }
  g.mcnemar_p = McNemarExactP(g.only_candidate, g.only_reference);
  return g;
}

nlohmann::json GoalRateJson(const GoalRate& g) {
  return {{"condition", g.condition}, {"goals", g.goals}, {"episodes", g.episodes}, {"goal_rate", Number(g.rate)},
          {"goal_rate_ci95", {Number(g.ci95[0]), Number(g.ci95[1])}}};
}

nlohmann::json GoalComparisonJson(const GoalComparison& g) {
  return {{"candidate", GoalRateJson(g.candidate)}, {"reference", GoalRateJson(g.reference)},
          {"pairs", g.pairs},
          {"only_candidate", g.only_candidate},
          {"only_reference", g.only_reference},
          {"mcnemar_p", g.mcnemar_p}};
}

std::string GoalRateRows(const std::vector<GoalComparison>& goals) {
  std::string out;
  for (const GoalComparison& g : goals)
    out += fmt::format("| {} | {} | {} | {} | {} / {} | {:.4f} |\n", g.candidate.condition, g.reference.condition,
                       FormatGoalRate(g.candidate), FormatGoalRate(g.reference), g.only_candidate, g.only_reference,
                       g.mcnemar_p);
  return out;
}

std::string FormatGoalRate(const GoalRate& g) {
  if (g.episodes == 0) return "—";
  return fmt::format("{}/{} ({:.0f} %, 95 % CI [{:.0f}, {:.0f}] %)", g.goals, g.episodes, 100.0 * g.rate,
                     100.0 * g.ci95[0], 100.0 * g.ci95[1]);
}

std::string FormatInterval(const PairedComparison& s) {
  if (s.n == 0) return "—";
  return fmt::format("{:.4g} [{:.4g}, {:.4g}]", s.mean_difference, s.ci95[0], s.ci95[1]);
}

std::string FormatTests(const PairedComparison& s) {
  if (s.n == 0) return "— | — | —";
  return fmt::format("{:.4f} | {:.4f} | {}", s.wilcoxon_p, s.holm_p,
                     std::isnan(s.effect_size) ? std::string("—") : fmt::format("{:.2f}", s.effect_size));
}

nlohmann::json PairedComparisonJson(const PairedComparison& s) {
  return {{"n_contexts", s.n},
          {"mean_difference", Number(s.mean_difference)},
          {"ci95", {Number(s.ci95[0]), Number(s.ci95[1])}},
          {"sign_p", s.sign_p},
          {"wilcoxon_p", s.wilcoxon_p},
          {"holm_p", s.holm_p},
          {"effect_size", Number(s.effect_size)}};
}

nlohmann::json ComparisonJson(const Comparison& c) {
  return {{"mean_difference", Number(c.stats.mean_difference)},
          {"ci95", {Number(c.stats.ci95[0]), Number(c.stats.ci95[1])}},
          {"sign_p", c.p_value},              {"wilcoxon_p", c.stats.wilcoxon_p},
          {"holm_p", c.stats.holm_p},         {"effect_size", Number(c.stats.effect_size)},
          {"differences", c.differences},
          {"candidate", c.candidate},         {"reference", c.reference},
          {"quantity", c.quantity},           {"tie_band", c.tie_band},
          {"better", c.better},               {"worse", c.worse},
          {"ties", c.ties},                   {"n_contexts", c.n_contexts},
          {"p_value", c.p_value},             {"better_contexts", c.better_contexts},
          {"excluded", c.excluded},           {"excluded_fall", c.excluded_fall},
          {"excluded_timeout", c.excluded_timeout}, {"excluded_failed", c.excluded_failed},
          {"excluded_contexts", c.excluded_contexts}, {"candidate_failed", c.candidate_failed}};
}

std::string RenderCompareJson(const CompareReport& r) {
  nlohmann::json j;
  j["experiment"] = {{"id", r.experiment.id}, {"name", r.experiment.name}, {"spec_hash", r.experiment.spec_hash}};
  j["contexts"] = r.contexts;
  j["comparisons"] = nlohmann::json::array();
  for (const Comparison& c : r.rows) j["comparisons"].push_back(ComparisonJson(c));
  j["goals"] = nlohmann::json::array();
  for (const GoalComparison& g : r.goals) j["goals"].push_back(GoalComparisonJson(g));
  if (r.join) {
    j["join"] = {{"first", r.join->first}, {"second", r.join->second}, {"only_first", r.join->only_first},
                 {"only_second", r.join->only_second}, {"matched", nlohmann::json::array()}};
    for (const auto& [a, b] : r.join->matched) j["join"]["matched"].push_back({{"first", a}, {"second", b}});
  }
  return j.dump(2);
}

}  // namespace tracer::analysis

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
    Count(a->*(q.member) - b->*(q.member), ctx, c);
  }
  c.p_value = SignTestTwoSided(c.better, c.better + c.worse);
  return c;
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
  return r;
}

std::string RenderCompareMarkdown(const CompareReport& r) {
  std::string out = fmt::format("# Comparisons — experiment '{}' (id {}), {} contexts\n\n", r.experiment.name,
                                r.experiment.id, r.contexts.size());
  out += "Lower is better. Reward-side costs (C̄) compare every context where both conditions have completed "
         "episodes; physical outcomes only contexts where every episode of both reached the goal (the others are "
         "excluded and counted). Completion times within " +
         fmt::format("{} s (one decision step) are ties.\n\n", r.dt_decision_s);
  out += "| candidate | reference | quantity | better | worse | ties | n | excluded | sign test p |\n"
         "|---|---|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : r.rows)
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.4f} |\n", c.candidate, c.reference,
                       QuantityLabel(c.quantity), c.better, c.worse, c.ties, c.n_contexts,
                       c.excluded == 0 ? std::string("0")
                                       : fmt::format("{} (fall {}, timeout {}, failed {})", c.excluded,
                                                     c.excluded_fall, c.excluded_timeout, c.excluded_failed),
                       c.p_value);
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

nlohmann::json ComparisonJson(const Comparison& c) {
  return {{"candidate", c.candidate},         {"reference", c.reference},
          {"quantity", c.quantity},           {"tie_band", c.tie_band},
          {"better", c.better},               {"worse", c.worse},
          {"ties", c.ties},                   {"n_contexts", c.n_contexts},
          {"p_value", c.p_value},             {"better_contexts", c.better_contexts},
          {"excluded", c.excluded},           {"excluded_fall", c.excluded_fall},
          {"excluded_timeout", c.excluded_timeout}, {"excluded_failed", c.excluded_failed},
          {"excluded_contexts", c.excluded_contexts}};
}

std::string RenderCompareJson(const CompareReport& r) {
  nlohmann::json j;
  j["experiment"] = {{"id", r.experiment.id}, {"name", r.experiment.name}, {"spec_hash", r.experiment.spec_hash}};
  j["contexts"] = r.contexts;
  j["comparisons"] = nlohmann::json::array();
  for (const Comparison& c : r.rows) j["comparisons"].push_back(ComparisonJson(c));
  return j.dump(2);
}

}  // namespace tracer::analysis

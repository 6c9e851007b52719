#include "analysis/capability/capability.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "analysis/common/inference.h"
#include "analysis/common/text.h"

namespace tracer::analysis {

namespace {

bool HasDifficulty(const ContextDifficulty& d) {
  return d.family != "mixed" && d.family != "unknown" && d.family != "flat" && std::isfinite(d.difficulty);
}

// Pools the cells of `contexts` (all at one difficulty) for one condition.
CapabilityPoint Pool(const Study& s, const std::string& condition, double difficulty,
                     const std::vector<std::string>& contexts) {
  CapabilityPoint p;
  p.difficulty = difficulty;
  p.contexts = contexts;
  double sum_m = 0, sum_s = 0, sum_e = 0;
  for (const std::string& ctx : contexts) {
    const CellMeans* c = FindStoredCell(s.cells, ctx, condition);
    if (!c) continue;
    p.n_stored += c->n_stored();
    p.n_goal += c->n_goal;
    if (c->n_episodes == 0) continue;
    p.n_done += c->n_episodes;
    sum_m += c->n_episodes * c->cbar_m;
    sum_s += c->n_episodes * c->cbar_s;
    sum_e += c->n_episodes * c->cbar_e;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.success_rate = p.n_stored > 0 ? static_cast<double>(p.n_goal) / p.n_stored : nan;
  p.success_ci95 = p.n_stored > 0 ? ClopperPearson95(p.n_goal, p.n_stored) : std::array<double, 2>{nan, nan};
  p.cbar_m = p.n_done > 0 ? sum_m / p.n_done : nan;
  p.cbar_s = p.n_done > 0 ? sum_s / p.n_done : nan;
  p.cbar_e = p.n_done > 0 ? sum_e / p.n_done : nan;
  return p;
}

CapabilityFamily BuildFamily(const Study& s, const CapabilityReport& r, const ContextDifficulty& first) {
  CapabilityFamily f{first.family, first.parameter, first.unit, 0, {}};
  std::map<double, std::vector<std::string>> by_value;  // contexts at each difficulty, in context order
  for (const std::string& ctx : s.contexts) {
    const ContextDifficulty& d = r.difficulty.at(ctx);
    if (HasDifficulty(d) && d.family == f.family && d.parameter == f.parameter) by_value[d.difficulty].push_back(ctx);
  }
  f.n_difficulties = static_cast<int>(by_value.size());
  for (const std::string& k : s.conditions) {
    CapabilityCurve c{k, {}};
    for (const auto& [value, contexts] : by_value) {
      CapabilityPoint p = Pool(s, k, value, contexts);
      if (p.n_stored > 0) c.points.push_back(std::move(p));
    }
    if (!c.points.empty()) f.curves.push_back(std::move(c));
  }
  return f;
}

}  // namespace

bool CapabilityReport::IsSweep() const {
  return std::any_of(families.begin(), families.end(), [](const CapabilityFamily& f) { return f.n_difficulties >= 2; });
}

CapabilityReport ComputeCapability(const Study& s) {
  CapabilityReport r;
  r.experiment = s.experiment;
  r.conditions = s.conditions;
  r.palette = ConditionPalette(s);
  r.contexts = s.contexts;
  for (const std::string& ctx : s.contexts) {
    const auto it = s.context_json.find(ctx);
    r.difficulty[ctx] = DeriveDifficultyFromJson(ctx, it == s.context_json.end() ? "{}" : it->second);
  }
  for (const std::string& ctx : s.contexts) {
    const ContextDifficulty& d = r.difficulty.at(ctx);
    if (!HasDifficulty(d)) continue;
    const bool seen = std::any_of(r.families.begin(), r.families.end(), [&](const CapabilityFamily& f) {
      return f.family == d.family && f.parameter == d.parameter;
    });
    if (!seen) r.families.push_back(BuildFamily(s, r, d));
  }
  return r;
}

namespace {

void ContextListMarkdown(const CapabilityReport& r, std::string& out) {
  out += "| context | family | parameter | difficulty | note |\n|---|---|---|---|---|\n";
  for (const std::string& ctx : r.contexts) {
    const ContextDifficulty& d = r.difficulty.at(ctx);
    out += fmt::format("| {} | {} | {} | {} | {} |\n", ctx, d.family, d.parameter,
                       std::isfinite(d.difficulty) ? fmt::format("{}", d.difficulty) : "—", d.note);
  }
}

}  // namespace

std::string RenderCapabilityMarkdown(const CapabilityReport& r) {
  std::string out = fmt::format("# Capability — experiment '{}' (id {}), {} contexts\n\n", r.experiment.name,
                                r.experiment.id, r.contexts.size());
  out += "Each context's terrain family and difficulty, from its stored spec (rule: docs/analysis.md):\n\n";
  ContextListMarkdown(r, out);
  if (!r.IsSweep())
    out += "\nNo family has two or more difficulty values: this experiment is not a capability sweep.\n";
  for (const CapabilityFamily& f : r.families) {
    out += fmt::format("\n## {} ({} [{}])\n\nSuccess: stored episodes that reached the goal (rate = goal / stored); "
                       "rate 95 % CI: Clopper–Pearson over the stored episodes; C̄: means over completed episodes.\n\n"
                       "| {} | condition | contexts | success | rate | rate 95 % CI | C̄_M | C̄_S | C̄_E |\n"
                       "|---|---|---|---|---|---|---|---|---|\n",
                       f.family, f.parameter, f.unit, f.parameter);
    for (const CapabilityCurve& c : f.curves)
      for (const CapabilityPoint& p : c.points)
        out += fmt::format("| {} | {} | {} | {}/{} | {} | {} | {} | {} | {} |\n", p.difficulty, c.condition,
                           p.contexts.size(), p.n_goal, p.n_stored, FixedOrDash(p.success_rate, 3),
                           FormatBounds(p.success_ci95), FixedOrDash(p.cbar_m, 4), FixedOrDash(p.cbar_s, 4),
                           FixedOrDash(p.cbar_e, 4));
  }
  return out;
}

std::string RenderCapabilityJson(const CapabilityReport& r) {
  nlohmann::json j;
  j["experiment"] = {{"id", r.experiment.id}, {"name", r.experiment.name}, {"spec_hash", r.experiment.spec_hash}};
  j["is_sweep"] = r.IsSweep();
  j["contexts"] = nlohmann::json::array();
  for (const std::string& ctx : r.contexts) {
    const ContextDifficulty& d = r.difficulty.at(ctx);
    j["contexts"].push_back({{"context", ctx}, {"family", d.family}, {"parameter", d.parameter}, {"unit", d.unit},
                             {"difficulty", d.difficulty}, {"note", d.note}});
  }
  j["families"] = nlohmann::json::array();
  for (const CapabilityFamily& f : r.families) {
    nlohmann::json fj = {{"family", f.family}, {"parameter", f.parameter}, {"unit", f.unit},
                         {"n_difficulties", f.n_difficulties}, {"curves", nlohmann::json::array()}};
    for (const CapabilityCurve& c : f.curves) {
      nlohmann::json cj = {{"condition", c.condition}, {"points", nlohmann::json::array()}};
      for (const CapabilityPoint& p : c.points)
        cj["points"].push_back({{"difficulty", p.difficulty}, {"contexts", p.contexts}, {"n_stored", p.n_stored},
                                {"n_done", p.n_done}, {"n_goal", p.n_goal}, {"success_rate", p.success_rate},
                                {"success_rate_ci95", p.success_ci95},
                                {"cbar_m", p.cbar_m}, {"cbar_s", p.cbar_s}, {"cbar_e", p.cbar_e}});
      fj["curves"].push_back(std::move(cj));
    }
    j["families"].push_back(std::move(fj));
  }
  return j.dump(2);
}

}  // namespace tracer::analysis

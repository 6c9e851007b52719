#include "analysis/strategy/seed_spread.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "analysis/common/experiment.h"
#include "analysis/pca/pca.h"
#include "analysis/strategy/strategy.h"
#include "analysis/table1/table1.h"
#include "core/common/error.h"

namespace tracer::analysis {

SeedRun ReadSeedRun(ResultStore& store, const std::string& label) {
  const ExperimentSummary experiment = SelectExperiment(store, {});
  const Table1 t = ComputeTable1(store, ExperimentSelector::Id(experiment.id));
  SeedRun r;
  r.label = label;
  r.experiment = experiment.name;
  for (const GoalComparison& g : t.goals) {
    // Each anchor against Balanced, then Balanced against Fixed: every
    // candidate but Fixed's is Balanced or an anchor, each once.
    if (g.candidate.condition == t.balanced || g.reference.condition == t.balanced) {
      r.anchor_goals += g.candidate.goals;
      r.anchor_episodes += g.candidate.episodes;
    }
  }
  for (const ObjectiveRow& row : t.rows) {
    r.interface1_better.push_back(row.reward_side.better);
    r.interface1_compared.push_back(row.reward_side.n_contexts);
  }
  const StrategyAuthority s = ComputeStrategyAuthority(store, LoadStudy(store, experiment));
  r.pc1_share = s.explained_ratio.size() > 0 ? s.explained_ratio(0) : std::nan("");
  r.pc1_share_3d = ComputePcaAnalysis(t).pooled.explained_ratio(0);
  return r;
}

namespace {
SeedFigure Figure(const std::string& name, std::vector<double> values) {
  SeedFigure f{name, std::move(values), 0, 0, 0, 0};
  const double n = static_cast<double>(f.values.size());
  if (f.values.empty()) return f;
  for (double v : f.values) f.mean += v / n;
  for (double v : f.values) f.sd += (v - f.mean) * (v - f.mean);
  f.sd = f.values.size() > 1 ? std::sqrt(f.sd / (n - 1)) : 0.0;
  f.min = *std::min_element(f.values.begin(), f.values.end());
  f.max = *std::max_element(f.values.begin(), f.values.end());
  return f;
}
}  // namespace

SeedSpread ComputeSeedSpread(std::vector<SeedRun> runs) {
  if (runs.empty()) throw InputError("the seed spread needs at least one run");
  SeedSpread s;
  s.runs = std::move(runs);
  auto collect = [&](auto value) {
    std::vector<double> v;
    for (const SeedRun& r : s.runs) v.push_back(value(r));
    return v;
  };
  s.figures.push_back(Figure("anchor goal rate", collect([](const SeedRun& r) {
                               return r.anchor_episodes > 0 ? static_cast<double>(r.anchor_goals) / r.anchor_episodes
                                                            : std::nan("");
                             })));
  const char* objectives[] = {"motion", "stability", "energy"};
  for (std::size_t k = 0; k < 3; ++k)
    s.figures.push_back(Figure(fmt::format("Interface I {}: C̄ lowered vs Balanced (contexts)", objectives[k]),
                               collect([k](const SeedRun& r) {
                                 return k < r.interface1_better.size() ? r.interface1_better[k] : std::nan("");
                               })));
  s.figures.push_back(Figure("PC1 share, every commanded component", collect([](const SeedRun& r) { return r.pc1_share; })));
  s.figures.push_back(Figure("PC1 share, [v_x, ω_z, h_body]", collect([](const SeedRun& r) { return r.pc1_share_3d; })));
  return s;
}

std::string RenderSeedSpreadMarkdown(const SeedSpread& s) {
  std::string out = fmt::format("# Across-seed spread ({} run{})\n\n| figure |", s.runs.size(),
                                s.runs.size() == 1 ? "" : "s");
  for (const SeedRun& r : s.runs) out += " " + r.label + " |";
  out += " mean | SD | min | max |\n|---|";
  for (std::size_t i = 0; i < s.runs.size() + 4; ++i) out += "---|";
  out += "\n";
  for (const SeedFigure& f : s.figures) {
    const int d = f.name.rfind("Interface", 0) == 0 ? 0 : 3;
    out += "| " + f.name + " |";
    for (double v : f.values) out += fmt::format(" {:.{}f} |", v, d);
    out += fmt::format(" {:.3f} | {:.3f} | {:.{}f} | {:.{}f} |\n", f.mean, f.sd, f.min, d, f.max, d);
  }
  out += "\nAnchor goals per run:";
  for (const SeedRun& r : s.runs) out += fmt::format(" {} {}/{};", r.label, r.anchor_goals, r.anchor_episodes);
  out.back() = '.';
  out += " SD: sample standard deviation across the runs (n − 1).\n";
  return out;
}

std::string RenderSeedSpreadJson(const SeedSpread& s) {
  nlohmann::json j;
  for (const SeedRun& r : s.runs)
    j["runs"].push_back({{"label", r.label},
                         {"experiment", r.experiment},
                         {"anchor_goals", r.anchor_goals},
                         {"anchor_episodes", r.anchor_episodes},
                         {"interface1_better", r.interface1_better},
                         {"interface1_compared", r.interface1_compared},
                         {"pc1_share", r.pc1_share},
                         {"pc1_share_3d", r.pc1_share_3d}});
  for (const SeedFigure& f : s.figures)
    j["figures"].push_back(
        {{"figure", f.name}, {"values", f.values}, {"mean", f.mean}, {"sd", f.sd}, {"min", f.min}, {"max", f.max}});
  return j.dump(2);
}

}  // namespace tracer::analysis

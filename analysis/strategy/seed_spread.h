#pragma once
// The across-seed spread of a policy's figures: one candidate trained with
// several ARS seeds, each run on the same contexts (one database per seed),
// and for every policy-level figure — the anchors' goal rate, each Interface
// I count, PC1's share of the executed actions — its value per seed and its
// mean, sample SD, minimum and maximum across seeds. Choosing among seeds is
// a choice like any other: made on a validation split's databases, reported
// on the test split's (docs/training.md, "Training seeds").

#include <string>
#include <vector>

namespace tracer {
class ResultStore;
}

namespace tracer::analysis {

struct SeedRun {
  std::string label;  ///< how the seed is named (its database file, by default)
  std::string experiment;
  int anchor_goals = 0, anchor_episodes = 0;     ///< Balanced and the three anchors
  std::vector<int> interface1_better;            ///< motion, stability, energy: C̄_i lowered vs Balanced
  std::vector<int> interface1_compared;
  double pc1_share = 0.0;                        ///< Strategy PCA over every commanded component
  double pc1_share_3d = 0.0;                     ///< the paper's PCA over [v_x, ω_z, h_body]
};

struct SeedFigure {
  std::string name;
  std::vector<double> values;  ///< one per seed, in the runs' order
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;  ///< sd: sample (n − 1); 0 for one seed
};

struct SeedSpread {
  std::vector<SeedRun> runs;
  std::vector<SeedFigure> figures;
};

/// Reads one run per store (the experiment the selector picks in each:
/// exactly one per database). Throws InputError as the single-experiment
/// reports do (no Table I conditions, no finished episode).
SeedRun ReadSeedRun(ResultStore& store, const std::string& label);
SeedSpread ComputeSeedSpread(std::vector<SeedRun> runs);

std::string RenderSeedSpreadMarkdown(const SeedSpread& s);
std::string RenderSeedSpreadJson(const SeedSpread& s);

}  // namespace tracer::analysis

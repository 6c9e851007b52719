#pragma once
// The best steered constant baseline: among the conditions of a sweep whose
// Strategy is `steered` (a constant v_x, h_body and gait with a heading
// P-term towards the goal), the one that reaches the goal most often, ties
// broken by the lowest mean Balanced cost — mean over contexts of the mean
// over a context's episodes of β_bal · C̄ = (C̄_M + C̄_S + C̄_E) / 3, the
// paper's rollout means. Run on a validation split (docs/study_protocol.md),
// the chosen command is what a learned Strategy has to beat, and the nominal
// a residual Strategy acts around (docs/training.md, "The residual Strategy").

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tracer {

struct SteeredCandidate {
  std::string condition;
  std::int64_t goals = 0, episodes = 0;
  double mean_balanced_cost = 0.0;
  nlohmann::json command;  ///< the constant components of Θ (ω_z is steered)
};

struct SteeredChoice {
  std::vector<SteeredCandidate> ranked;  ///< best first
  std::string experiment;
};

/// Ranks the steered conditions of the database's one experiment (or of
/// `experiment` when several are stored). Throws InputError naming the
/// database when there is none, or a condition's constant command cannot be
/// read from its stored Θ bounds.
SteeredChoice RankSteeredConditions(const std::filesystem::path& db, const std::string& experiment = "");

/// Writes ranked.front().command to `out` (atomically; refused when `out`
/// is the database or not a constant command file).
void WriteSteeredCommand(const SteeredChoice& choice, const std::filesystem::path& db, const std::filesystem::path& out);

}  // namespace tracer

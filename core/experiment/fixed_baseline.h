#pragma once
// The paper's Fixed baseline (IV-A): a constant command equal to the mean
// Balanced command over the training set. DeriveFixedCommand runs the
// trained policy with η = β_bal on the training spec's contexts (its task,
// Execution, Objective and Strategy plugins; the Strategy's `file` is the
// policy: the contract of a trainable Strategy, docs/training.md), takes the
// mean Θ over every decision of the episodes that finished, and writes it
// with its provenance for the `constant` Strategy's `file` parameter.

#include <cstdint>
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "core/experiment/runner.h"

namespace tracer {

class PluginRegistry;

struct FixedBaselineOptions {
  std::filesystem::path training_spec;
  std::filesystem::path policy;
  std::filesystem::path out;  ///< empty: fixed_command.json beside the policy
  std::filesystem::path db;   ///< the Balanced rollouts; empty: results/fixed_baseline.sqlite
  int jobs = 1;
  std::function<void(const RunProgress&)> on_progress;
};

struct FixedCommand {
  nlohmann::json file;  ///< what was written: v_x_mps, omega_z_radps, body_height_m, provenance
  std::filesystem::path out;
  std::int64_t n_decisions = 0;
};

/// The derived sweep (one Balanced condition) as an in-memory spec document.
nlohmann::json FixedBaselineSpec(const nlohmann::json& training_spec, const std::filesystem::path& policy);

/// Runs (or resumes) the Balanced rollouts and writes the Fixed command.
/// Throws InputError when the training spec is invalid or no episode finished.
FixedCommand DeriveFixedCommand(const FixedBaselineOptions& options, PluginRegistry& registry);

}  // namespace tracer

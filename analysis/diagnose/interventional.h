#pragma once
// The interventional diagnosis (docs/analysis.md, "Interventional
// diagnosis"): for every (context, condition) whose preference η is lost
// against the Balanced-role condition, counterfactual episodes on the same
// context, repeats and episode seeds, each replacing exactly one layer of
// the condition by a reference and keeping the others:
//   objective    the best β for η among {η, β_bal, β_M, β_S, β_E} (`anchor`)
//   interaction  the `history` plugin over the condition's own model file
//   strategy     the best steered constant command of a stated grid (`steered`)
//   execution    the `nmpc` with a longer horizon and a higher re-solve rate
// A swap recovers the preference when every episode reaches the goal and
// Ω_η(J / J_Balanced) < 1 (beyond a numerical tie, kOmegaTie): against the stored Balanced cell, and for the
// execution swap against Balanced run under the reference Execution too
// (a reference stronger than the study's own would otherwise recover
// losses it did not cause). The failing
// layer is the highest one whose swap alone recovers it; no swap: "none";
// a counterfactual episode that failed (a layer crashed, the wall-clock
// budget): "undecided". Counterfactual episodes are stored as their own
// experiment per context (named "<experiment>.diagnose.<context>") in a
// database of their own, so every attribution links to its episodes.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/common/experiment.h"

namespace tracer {
class PluginRegistry;
}

namespace tracer::analysis {

struct InterventionOptions {
  std::filesystem::path db;      ///< the study's database (read only)
  std::filesystem::path out_db;  ///< where the counterfactual episodes go
  ExperimentSelector selector;
  std::vector<std::string> conditions, contexts;  ///< cases to examine (empty: all)
  std::optional<std::filesystem::path> spec;      ///< the run's spec, when it moved
  int jobs = 1;
  bool dry_run = false;  ///< plan only: count the episodes, run nothing, write nothing
  /// Shard `task_index` of `task_count` (`tracer submit slurm --diagnose`):
  /// runs the trials with index % task_count == task_index of every
  /// counterfactual experiment into out_db and attributes nothing; the
  /// shards merged (`tracer merge --several-experiments`) and diagnosed
  /// again give the single-process result with no episode run.
  int task_index = 0, task_count = 1;
  /// The Strategy reference's grid: steered constant commands at these
  /// forward velocities × swing apexes (h_body 0.28 m, the Execution's
  /// nominal period and duty).
  std::vector<double> grid_v_x_mps = {0.2, 0.3, 0.4};
  std::vector<double> grid_swing_height_m = {0.07, 0.10};
  /// The Execution reference: the nmpc with these over the spec's nmpc parameters.
  int reference_horizon_stages = 16;
  double reference_mpc_rate_hz = 100.0;
};

/// Ω within this of 1 is a tie with Balanced: the preference is neither
/// kept nor recovered by it. The layers are deterministic given the seeds,
/// and the perturbation of a repeat depends on the context and repeat only,
/// so a counterfactual that rebuilds Balanced's configuration (β = β_bal
/// under Balanced's Strategy, Interaction and Execution) reproduces
/// Balanced exactly, or but for the last digit of β (the anchors' 1/3
/// against a spec's 0.3333333333333334): |Ω − 1| is 0 for the 220 such
/// outcomes of the validation fault study and 1e-12 to 1e-9 on the
/// heterogeneous test study, while the smallest other |Ω − 1| of the
/// validation fault study is 1.1e-6. A numerical tolerance between the
/// two, not a statistical margin.
inline constexpr double kOmegaTie = 1e-6;

/// Whether an outcome keeps η against Balanced: every episode reached the
/// goal and Ω_η(J / J_Balanced) < 1 − kOmegaTie.
inline bool BeatsBalanced(bool reached_goal, double omega) { return reached_goal && omega < 1.0 - kOmegaTie; }

/// One counterfactual condition of a swap: its episodes and outcome.
struct SwapCandidate {
  std::string condition;    ///< its name in the counterfactual experiment
  std::string description;  ///< e.g. "β = (0.7, 0.15, 0.15)"
  int n_episodes = 0, n_goal = 0, n_failed = 0;
  double omega = 0.0;       ///< Ω_η(J / J_Balanced); kFailedComponent when not every episode reached the goal
  bool recovered = false;
  std::vector<std::int64_t> episode_ids;
  std::string failure;      ///< the first failed episode's reason
};

struct Swap {
  std::string layer;      ///< objective | interaction | strategy | execution
  std::string reference;  ///< what replaced the layer, in words
  bool applicable = true;
  std::string not_applicable;  ///< why not (e.g. the condition runs the reference already)
  std::vector<SwapCandidate> candidates;
  bool recovered = false;  ///< some candidate recovered the preference
  bool undecided = false;  ///< some candidate's episode failed, or the reference Balanced is missing
  /// What the candidates' J is divided by: the stored Balanced cell, or (the
  /// execution swap) Balanced run under the reference Execution itself, so
  /// that what the stronger reference adds on its own does not count as a
  /// recovery.
  std::string judged_against = "Balanced as stored";
  std::vector<std::int64_t> reference_episode_ids;  ///< that Balanced's episodes, when run
};

struct InterventionCase {
  std::string context, condition;
  std::array<double, 3> eta{};
  bool reached_goal = false;
  double omega = 0.0;  ///< of the condition as run
  std::vector<std::int64_t> episode_ids, balanced_episode_ids;
  std::vector<Swap> swaps;   ///< objective, interaction, strategy, execution
  std::string interface;     ///< objective | interaction | strategy | execution | none | undecided
  std::string counterfactual_experiment;
  std::int64_t counterfactual_experiment_id = 0;
};

/// A condition running one of the injected-fault plugins (plugins/*/fault_*)
/// in one context: whether its preference was lost where its healthy
/// counterpart (same preference, no fault) kept it, and which layer each
/// diagnosis names.
struct FaultCase {
  std::string context, condition;
  std::string injected;  ///< the layer whose plugin is a fault_ one
  /// "lost" (the case the confusion matrix counts), "not lost" (the fault
  /// did not lose the preference), "healthy lost" (the healthy counterpart
  /// lost it too: no known cause), "no reference" (Balanced or the healthy
  /// counterpart is missing or did not reach the goal).
  std::string status;
  std::string attributed;  ///< the interventional diagnosis (lost cases)
  std::string rule_list;   ///< `tracer report diagnose`'s rule list on the same case ("" when it did not list it)
};

struct InterventionalDiagnosis {
  ExperimentSummary experiment;
  std::string db, out_db;
  int examined = 0, preserved = 0;
  std::vector<std::string> skipped;  ///< not examined, and why
  std::vector<InterventionCase> cases;  ///< the lost ones, by condition then context
  int episodes_planned = 0, episodes_run = 0;
  int episodes_rerun = 0;  ///< of episodes_run: stored failed before, run again on resume
  bool dry_run = false;
  int task_index = 0, task_count = 1;  ///< a shard when task_count > 1: nothing attributed
  /// Every (context, condition) with an injected fault; empty when the
  /// experiment has none. RenderInterventionMarkdown turns it into the
  /// confusion matrix of injected × attributed layer, beside the rule list's.
  std::vector<FaultCase> faults;
};

/// The order swaps are tried in and attributed by (highest first).
const std::vector<std::string>& DiagnosedLayers();

/// Finds the lost cases, runs their counterfactual episodes (resuming what
/// the out database holds) and attributes each. Throws InputError, writing
/// nothing, when the experiment has no Balanced-role condition, no condition
/// with a preference, or its spec or input files changed since the run.
InterventionalDiagnosis RunInterventionalDiagnosis(const InterventionOptions& options, PluginRegistry& registry);

std::string RenderInterventionMarkdown(const InterventionalDiagnosis& d);
/// A list of entries {"context", "condition", "preference", "interface",
/// "swaps": [{"layer", "reference", "applicable", "recovered", "undecided",
/// "candidates": [{"condition", "description", "episodes", "goals", "failed",
/// "omega", "recovered", "episode_ids", "failure"}]}], "evidence":
/// {"episode_ids", "balanced_episode_ids", "omega", "reached_goal",
/// "counterfactual_experiment", "counterfactual_experiment_id", "counterfactual_db"}}.
/// A dry run or a shard prints the plan instead: {"experiment", "examined",
/// "lost", "episodes_planned", "episodes_run", "counterfactual_db",
/// "dry_run", "task_index", "task_count"}.
std::string RenderInterventionJson(const InterventionalDiagnosis& d);

}  // namespace tracer::analysis

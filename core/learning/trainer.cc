#include "core/learning/trainer.h"

#include <chrono>
#include <fstream>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/json_file.h"
#include "core/common/json_params.h"
#include "core/common/output_file.h"
#include "core/learning/ars_training.h"

namespace tracer::learning {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

void TrainingOptions::VisitParams(ParamVisitor& v) {
  v.Visit({"iterations", "", "ARS iterations", 1, 100000}, iterations);
  v.Visit({"directions", "", "antithetic perturbation pairs per iteration (N)", 1, 1024}, directions);
  v.Visit({"top_directions", "", "best directions used in the update (b <= N)", 1, 1024}, top_directions);
  v.Visit({"episodes_per_direction", "", "rollouts per evaluation, shared by + and - (common random numbers)", 1, 64},
          episodes_per_direction);
  v.Visit({"step_size", "1", "ARS step size alpha", 1e-6, 10.0}, step_size);
  v.Visit({"noise", "1", "ARS perturbation scale nu", 1e-6, 10.0}, noise);
  v.Visit({"hidden_width", "", "width of the tanh hidden layer; 0 = a linear policy", 0, 1024}, hidden_width);
  v.Visit({"seed", "", "training seed (perturbations, contexts, beta draws)", 0, 9.0e15}, seed);
  v.Visit({.name = "output", .unit = "", .description = "policy file written, relative to the spec"}, output, {});
  v.Visit({.name = "objective",
           .unit = "",
           .description = "episode score: mean_cost = -N_max beta.Cbar - sum C_aux (N_max = timeout/dt_decision); sum = sum_t r_t"},
          objective, {"mean_cost", "sum"});
  v.Visit({.name = "action",
           .unit = "",
           .description = "components of Theta the policy outputs: paper = [v_x, omega_z, h_body]; gait adds "
                          "swing_height_m, gait_period_s, duty_factor (bounds in docs/training.md)"},
          action, policy::kActionSpaceNames);
  v.Visit({.name = "nominal",
           .unit = "",
           .description = "constant command file (relative to the spec) around which a residual policy acts; "
                          "required with action residual"},
          nominal, {});
  v.Visit({"residual_yaw_half_width_radps", "rad/s",
           "residual action: how far the policy may turn beyond the heading term (0 = the heading term alone)", 0.0,
           0.5},
          residual_yaw_half_width_radps);
}

TrainingOptions ParseTrainingOptions(const ExperimentSpec& spec) {
  TrainingOptions o;
  std::vector<ValidationIssue> issues;
  const json* j = spec.effective.contains("training") ? &spec.effective["training"] : nullptr;
  JsonParamReader reader(j, spec.file, "/training", &issues);
  o.VisitParams(reader);
  reader.ReportUnknownKeys();
  if (o.top_directions > o.directions)
    issues.push_back({spec.file, "/training/top_directions", "at most training.directions", std::to_string(o.top_directions), {}});
  if (o.action == "residual" && o.nominal.empty())
    issues.push_back({spec.file, "/training/nominal", "a constant command file (the residual action's nominal)",
                      "none", {}});
  if (o.action != "residual" && !o.nominal.empty())
    issues.push_back({spec.file, "/training/nominal", "no nominal unless training.action is \"residual\"",
                      "\"" + o.nominal + "\"", {}});
  if (!issues.empty()) throw ValidationError(std::move(issues));
  return o;
}

double EpisodeScore(const std::vector<DecisionRecord>& decisions, const std::array<double, 3>& beta,
                    const std::string& objective, double horizon_decisions) {
  if (decisions.empty()) return 0.0;
  double score = 0.0;
  if (objective == "sum") {
    for (const DecisionRecord& d : decisions) score += d.costs.reward;
    return score;
  }
  double c_m = 0, c_s = 0, c_e = 0;
  for (const DecisionRecord& d : decisions) {
    c_m += d.costs.c_motion;
    c_s += d.costs.c_stability;
    c_e += d.costs.c_energy;
    score -= d.costs.c_aux;
  }
  const double n = static_cast<double>(decisions.size());
  return score - horizon_decisions * (beta[0] * c_m + beta[1] * c_s + beta[2] * c_e) / n;
}

namespace {

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

TrainSummary SummaryOf(const ExperimentSpec& spec, const TrainingOptions& o, const TrainerState& st) {
  TrainSummary summary;
  summary.iterations_done = st.iterations_done;
  summary.policy_file = spec.dir / o.output;
  return summary;
}

std::vector<std::size_t> AllOf(const IterationPlan& plan) {
  std::vector<std::size_t> all(plan.rollouts.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

// Reads task `t`'s shard file of the plan's iteration into `results`,
// refusing a file of another run, iteration or task, and foreign or
// duplicated rollouts.
double ReadShard(const ArsTraining& training, const ExperimentSpec& spec, const TrainRunOptions& run,
                 const IterationPlan& plan, int t, std::vector<RolloutResult>& results, std::vector<bool>& seen) {
  const fs::path file = training.ShardFile(plan.iteration, t);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec)))
    throw InputError(file.string() + ": missing: run `tracer train " + spec.file + " --task-index " +
                     std::to_string(t) + " --task-count " + std::to_string(run.task_count) + "` for iteration " +
                     std::to_string(plan.iteration) + " first");
  const json j = json_io::ParseText(json_io::ReadText(file, "the shard result"), file.string(), "a shard result");
  auto expect = [&](const char* key, const json& want) {
    if (!j.contains(key) || j[key] != want)
      throw InputError(file.string() + ": /" + key + ": expected " + want.dump() + ", found " +
                       (j.contains(key) ? j[key].dump() : "nothing") + " (a shard of another run or iteration)");
  };
  expect("spec_hash", training.run_key());
  expect("iteration", plan.iteration);
  expect("task_index", t);
  expect("task_count", run.task_count);
  expect("rollouts", plan.rollouts.size());
  try {
    for (const json& row : j.at("results")) {
      const std::size_t i = row.at("index").get<std::size_t>();
      if (i >= results.size() || !InShard(static_cast<std::int64_t>(i), t, run.task_count) || seen[i])
        throw InputError(file.string() + ": rollout " + std::to_string(i) + " does not belong to task " +
                         std::to_string(t) + " or appears twice");
      seen[i] = true;
      results[i] = RolloutResultFromJson(row, training.num_features(), file.string());
    }
  } catch (const json::exception& e) {
    throw InputError(file.string() + ": /results: not a list of rollout results (" + e.what() + ")");
  }
  return j.value("wall_time_s", 0.0);
}

}  // namespace

TrainSummary Train(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
                   const TrainRunOptions& run) {
  const auto start = Clock::now();
  ArsTraining training(spec, o, registry, run);
  TrainerState st = training.LoadState(run.resume);
  const int first_iteration = st.iterations_done;
  TrainSummary summary = SummaryOf(spec, o, st);
  while (st.iterations_done < o.iterations) {
    const auto it_start = Clock::now();
    const IterationPlan plan = training.Plan(st);
    std::vector<RolloutResult> results = training.Evaluate(plan, AllOf(plan));
    const auto rec = training.Apply(st, plan, std::move(results), Seconds(it_start), Seconds(start));
    summary.iterations_done = st.iterations_done;
    training.Report(rec, first_iteration, Seconds(start));
  }
  summary.wall_time_s = st.previous_wall_s + Seconds(start);
  return summary;
}

TrainSummary EvaluateShard(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
                           const TrainRunOptions& run) {
  CheckShard(run.task_index, run.task_count);
  const auto start = Clock::now();
  ArsTraining training(spec, o, registry, run);
  TrainerState st = training.LoadState(true);
  TrainSummary summary = SummaryOf(spec, o, st);
  if (st.iterations_done >= o.iterations) return summary;  // training finished: nothing to evaluate
  const IterationPlan plan = training.Plan(st);
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < plan.rollouts.size(); ++i)
    if (InShard(static_cast<std::int64_t>(i), run.task_index, run.task_count)) mine.push_back(i);
  const std::vector<RolloutResult> results = training.Evaluate(plan, mine);
  json rows = json::array();
  for (std::size_t k = 0; k < mine.size(); ++k) rows.push_back(RolloutResultJson(mine[k], results[k]));
  WriteFileAtomically(training.ShardFile(plan.iteration, run.task_index),
                  json{{"spec_hash", training.run_key()},
                       {"iteration", plan.iteration},
                       {"task_index", run.task_index},
                       {"task_count", run.task_count},
                       {"rollouts", plan.rollouts.size()},
                       {"wall_time_s", Seconds(start)},
                       {"results", rows}}
                      .dump() +
                      "\n",
                  "the shard's rollouts");
  summary.wall_time_s = Seconds(start);
  return summary;
}

TrainSummary GatherShards(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
                          const TrainRunOptions& run) {
  TRACER_CHECK(run.task_count >= 1);
  const auto start = Clock::now();
  ArsTraining training(spec, o, registry, run);
  TrainerState st = training.LoadState(true);
  TrainSummary summary = SummaryOf(spec, o, st);
  if (st.iterations_done >= o.iterations) return summary;  // training finished: nothing to evaluate
  const IterationPlan plan = training.Plan(st);
  std::vector<RolloutResult> results(plan.rollouts.size());
  std::vector<bool> seen(plan.rollouts.size(), false);
  double slowest_shard_s = 0.0;
  for (int t = 0; t < run.task_count; ++t)
    slowest_shard_s = std::max(slowest_shard_s, ReadShard(training, spec, run, plan, t, results, seen));
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      throw InputError(training.ShardFile(plan.iteration, static_cast<int>(i % run.task_count)).string() +
                       ": rollout " + std::to_string(i) + " is missing");
  const auto rec =
      training.Apply(st, plan, std::move(results), slowest_shard_s + Seconds(start), slowest_shard_s + Seconds(start));
  training.Report(rec, plan.iteration, Seconds(start));
  summary.iterations_done = st.iterations_done;
  summary.wall_time_s = st.previous_wall_s + slowest_shard_s + Seconds(start);
  return summary;
}

}  // namespace tracer::learning

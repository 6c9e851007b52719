#include "core/learning/trainer.h"

#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/common/sha256.h"
#include "core/experiment/episode.h"
#include "core/experiment/json_params.h"
#include "core/learning/ars.h"
#include "core/learning/policy_network.h"
#include "core/model/robot_model.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer::learning {

namespace fs = std::filesystem;
using nlohmann::json;
using policy::ActionBounds;
using policy::Features;
using policy::kNumFeatures;
using policy::PolicyNetwork;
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
  if (!issues.empty()) throw ValidationError(std::move(issues));
  return o;
}

namespace {

// β fixed for an episode (the trainer's own Objective layer).
class FixedBeta final : public ObjectiveLayer {
 public:
  explicit FixedBeta(const Conditioning& b) : beta_(b) {}

 private:
  Conditioning DoSelect(const Task&, const Preference&, const ContextFeatures&) override { return beta_; }
  Conditioning beta_;
};

// The policy under training; also collects observation statistics.
class TrainingPolicy final : public StrategyLayer {
 public:
  TrainingPolicy(const PolicyNetwork& net, RunningStats* stats) : net_(net), stats_(stats) {}

 private:
  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning& beta, const InteractionLatent&) override {
    const Eigen::VectorXd f = Features(o, beta);
    stats_->Add(f);
    return net_.Act(f);
  }
  const PolicyNetwork& net_;
  RunningStats* stats_;
};

struct Rollout {
  int direction = 0;   ///< k, or -1 for none
  int sign = 0;        ///< +1, -1
  int context = 0;
  std::array<double, 3> beta{};
  std::uint64_t seed = 0;
};

struct RolloutResult {
  double episode_return = 0;
  int fell = 0, failed = 0;
  RunningStats stats{kNumFeatures};
};

const std::array<std::array<double, 3>, 4> kAnchors = {{{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                                        {0.70, 0.15, 0.15},
                                                        {0.15, 0.70, 0.15},
                                                        {0.15, 0.15, 0.70}}};

// β over the simplex: the four anchors in turn for half the episodes,
// uniform on the simplex (Dirichlet(1,1,1)) for the other half.
std::array<double, 3> DrawBeta(SplitMix64& rng, int episode) {
  if (episode % 2 == 0) return kAnchors[(episode / 2) % 4];
  double e[3];
  for (double& x : e) x = -std::log(1.0 - rng.Uniform01());
  const double s = e[0] + e[1] + e[2];
  return {e[0] / s, e[1] / s, 1.0 - e[0] / s - e[1] / s};
}

}  // namespace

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

class RolloutRunner {
 public:
  RolloutRunner(const ExperimentSpec& spec, PluginRegistry& registry, const RobotModel& robot, double budget_s,
                std::string objective)
      : spec_(spec), registry_(registry), robot_(robot), budget_s_(budget_s), objective_(std::move(objective)) {
    config_.robot = &robot_;
    config_.dt_sim_s = spec.timing.dt_sim_s;
    config_.dt_decision_s = spec.timing.dt_decision_s;
    config_.spec_dir = spec.dir;
  }

  RolloutResult Run(const PolicyNetwork& net, const Rollout& r) {
    RolloutResult out;
    try {
      FixedBeta objective{Conditioning(r.beta)};
      TrainingPolicy strategy(net, &out.stats);
      registry_.Resolve("none", LayerKind::kInteraction);
      auto interaction = registry_.CreateAs<InteractionLayer>("none");
      registry_.Resolve(spec_.execution.plugin, LayerKind::kExecution, spec_.execution.path);
      auto execution = registry_.CreateAs<ExecutionLayer>(spec_.execution.plugin);
      std::vector<ValidationIssue> issues;
      JsonParamReader reader(&spec_.execution.params, "", "/execution/params", &issues);
      execution->VisitParams(reader);
      execution->Configure(config_);
      objective.Configure(config_);
      strategy.Configure(config_);
      interaction->Configure(config_);
      EpisodeInputs in;
      in.robot = &robot_;
      in.context = spec_.contexts[r.context].terrain;
      in.task = spec_.task;
      in.timing = spec_.timing;
      in.metrics = spec_.metrics;
      in.seed = r.seed;
      in.wall_budget_s = budget_s_;
      const EpisodeRecord rec = RunEpisode(in, {&objective, interaction.get(), &strategy, execution.get()});
      out.episode_return = EpisodeScore(rec.decisions, r.beta, objective_,
                                        std::ceil(spec_.task.timeout_s / spec_.timing.dt_decision_s - 1e-9));
      out.fell = rec.result.outcome == EpisodeOutcome::kFall;
      out.failed = rec.status != "done";
      if (out.failed) out.episode_return -= spec_.metrics.fall_penalty;  // never reward a crash
    } catch (const std::exception&) {
      out.failed = 1;
      out.episode_return = -spec_.metrics.fall_penalty;
    }
    return out;
  }

 private:
  const ExperimentSpec& spec_;
  PluginRegistry& registry_;
  const RobotModel& robot_;
  double budget_s_;
  std::string objective_;
  LayerConfig config_;
};

// Runs every rollout with `jobs` forked workers (Ipopt 3.11 is not
// thread-safe); results return through pipes as raw doubles.
std::vector<RolloutResult> RunAll(RolloutRunner& runner, const std::vector<PolicyNetwork>& nets,
                                  const std::vector<Rollout>& rollouts, int jobs) {
  const std::size_t n = rollouts.size();
  std::vector<RolloutResult> results(n);
  auto net_of = [&](const Rollout& r) -> const PolicyNetwork& {
    return r.direction < 0 ? nets[0] : nets[1 + 2 * r.direction + (r.sign > 0 ? 0 : 1)];
  };
  if (jobs <= 1) {
    for (std::size_t i = 0; i < n; ++i) results[i] = runner.Run(net_of(rollouts[i]), rollouts[i]);
    return results;
  }
  constexpr int kDoubles = 4 + 2 * kNumFeatures;
  std::vector<pid_t> pids;
  std::vector<int> fds;
  for (int w = 0; w < jobs; ++w) {
    int p[2];
    TRACER_CHECK(::pipe(p) == 0);
    const pid_t pid = ::fork();
    TRACER_CHECK(pid >= 0);
    if (pid == 0) {
      ::close(p[0]);
      for (std::size_t i = static_cast<std::size_t>(w); i < n; i += static_cast<std::size_t>(jobs)) {
        const RolloutResult r = runner.Run(net_of(rollouts[i]), rollouts[i]);
        double buf[kDoubles];
        buf[0] = r.episode_return;
        buf[1] = r.fell;
        buf[2] = r.failed;
        buf[3] = r.stats.count;
        std::memcpy(buf + 4, r.stats.mean.data(), sizeof(double) * kNumFeatures);
        std::memcpy(buf + 4 + kNumFeatures, r.stats.m2.data(), sizeof(double) * kNumFeatures);
        const char* c = reinterpret_cast<const char*>(buf);
        std::size_t left = sizeof buf;
        while (left > 0) {
          const ssize_t k = ::write(p[1], c, left);
          if (k <= 0) ::_exit(3);
          c += k;
          left -= static_cast<std::size_t>(k);
        }
      }
      ::_exit(0);
    }
    ::close(p[1]);
    pids.push_back(pid);
    fds.push_back(p[0]);
  }
  for (int w = 0; w < jobs; ++w) {
    for (std::size_t i = static_cast<std::size_t>(w); i < n; i += static_cast<std::size_t>(jobs)) {
      double buf[kDoubles];
      char* c = reinterpret_cast<char*>(buf);
      std::size_t left = sizeof buf;
      bool ok = true;
      while (left > 0) {
        const ssize_t k = ::read(fds[w], c, left);
        if (k <= 0) {
          ok = false;
          break;
        }
        c += k;
        left -= static_cast<std::size_t>(k);
      }
      RolloutResult& r = results[i];
      if (!ok) {  // the worker died: this and its remaining rollouts count as failures
        r.failed = 1;
        r.episode_return = -1e3;
        continue;
      }
      r.episode_return = buf[0];
      r.fell = static_cast<int>(buf[1]);
      r.failed = static_cast<int>(buf[2]);
      r.stats.count = buf[3];
      r.stats.mean = Eigen::Map<Eigen::VectorXd>(buf + 4, kNumFeatures);
      r.stats.m2 = Eigen::Map<Eigen::VectorXd>(buf + 4 + kNumFeatures, kNumFeatures);
    }
    ::close(fds[w]);
    int status = 0;
    ::waitpid(pids[w], &status, 0);
  }
  return results;
}

json StatsJson(const RunningStats& s) {
  return {{"count", s.count},
          {"mean", std::vector<double>(s.mean.data(), s.mean.data() + s.mean.size())},
          {"m2", std::vector<double>(s.m2.data(), s.m2.data() + s.m2.size())}};
}

// Throws json::exception on a missing or mistyped field, InputError on a
// vector of the wrong length (`file` names where it came from).
RunningStats StatsFromJson(const json& j, const std::string& file) {
  RunningStats s(kNumFeatures);
  s.count = j.at("count").get<double>();
  const auto mean = j.at("mean").get<std::vector<double>>();
  const auto m2 = j.at("m2").get<std::vector<double>>();
  if (mean.size() != kNumFeatures || m2.size() != kNumFeatures)
    throw InputError(file + ": observation statistics of " + std::to_string(mean.size()) + " features; expected " +
                     std::to_string(kNumFeatures));
  s.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), kNumFeatures);
  s.m2 = Eigen::Map<const Eigen::VectorXd>(m2.data(), kNumFeatures);
  return s;
}

void WriteAtomically(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw InputError(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, file);
}

std::string MachineDescription() {
  utsname u{};
  ::uname(&u);
  return std::string(u.sysname) + " " + u.release + " " + u.machine + ", " +
         std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " cores";
}

}  // namespace

namespace {

// The trainer's state between iterations: what checkpoint.json holds.
struct TrainerState {
  PolicyNetwork net;
  RunningStats stats{kNumFeatures};
  int iterations_done = 0;
  double previous_wall_s = 0.0;
};

// One ARS iteration's rollouts, all derived from (seed, iteration).
struct IterationPlan {
  int iteration = 0;
  ArsBatch batch;
  std::vector<PolicyNetwork> nets;  ///< [θ, θ+νδ_0, θ−νδ_0, θ+νδ_1, ...]
  std::vector<Rollout> rollouts;
};

// Everything one training run shares across its iterations (or across the
// shard and gather invocations of one iteration).
class ArsTraining {
 public:
  ArsTraining(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
              const TrainRunOptions& run)
      : spec_(spec), o_(o), run_(run), robot_(RobotModel::FromUrdfFile(spec.robot)),
        runner_(spec, registry, robot_, run.episode_budget_s, o.objective),
        ars_{static_cast<int>(o.directions), static_cast<int>(o.top_directions), o.step_size, o.noise} {
    // A run is identified by its spec without training.iterations, so that a
    // finished run can be extended with --resume --set training.iterations=N.
    json identity = spec.effective;
    if (identity.contains("training")) identity["training"].erase("iterations");
    run_key_ = Sha256Hex(identity.dump());
    checkpoint_ = run.checkpoint_dir / "checkpoint.json";
  }

  const std::string& run_key() const { return run_key_; }
  RolloutRunner& runner() { return runner_; }

  // A fresh state, or the checkpoint's when `from_checkpoint` and one exists.
  TrainerState LoadState(bool from_checkpoint) const {
    TrainerState st{PolicyNetwork(o_.hidden_width > 0 ? std::vector<int>{static_cast<int>(o_.hidden_width)}
                                                      : std::vector<int>{},
                                  ActionBounds{})};
    if (!from_checkpoint || !fs::exists(checkpoint_)) return st;
    const json c = json::parse(std::ifstream(checkpoint_));
    if (c.at("spec_hash") != run_key_)
      throw InputError(checkpoint_.string() + ": checkpoint of another spec (hash " +
                       c.at("spec_hash").get<std::string>().substr(0, 12) + "); expected " + run_key_.substr(0, 12));
    st.net = PolicyNetwork::FromJson(c.at("policy"), checkpoint_.string());
    st.stats = StatsFromJson(c.at("stats"), checkpoint_.string());
    st.iterations_done = c.at("iterations_done").get<int>();
    st.previous_wall_s = c.value("wall_time_s", 0.0);
    return st;
  }

  // Everything random in iteration `it` derives from (seed, it): a resumed
  // run redoes exactly the iteration it was killed in, and every shard of a
  // sharded iteration draws the same rollouts.
  IterationPlan Plan(TrainerState& st) const {
    IterationPlan plan;
    plan.iteration = st.iterations_done;
    SplitMix64 rng(MixSeed(static_cast<std::uint64_t>(o_.seed), static_cast<std::uint64_t>(plan.iteration)));
    plan.batch = DrawBatch(st.net.num_parameters(), ars_.directions, rng);
    st.net.obs_mean() = st.stats.mean;
    st.net.obs_std() = st.stats.Std();
    plan.nets.push_back(st.net);
    for (const Eigen::VectorXd& d : plan.batch.deltas) {
      PolicyNetwork plus = st.net, minus = st.net;
      plus.SetParameters(st.net.Parameters() + o_.noise * d);
      minus.SetParameters(st.net.Parameters() - o_.noise * d);
      plan.nets.push_back(plus);
      plan.nets.push_back(minus);
    }
    for (int k = 0; k < ars_.directions; ++k)
      for (int e = 0; e < o_.episodes_per_direction; ++e) {
        // Common random numbers: + and − see the same context, β and seed.
        Rollout r;
        r.direction = k;
        r.context = static_cast<int>(rng.UniformBelow(spec_.contexts.size()));
        r.beta = DrawBeta(rng, k * static_cast<int>(o_.episodes_per_direction) + e + plan.iteration);
        r.seed = rng.Next() >> 1;
        r.sign = +1;
        plan.rollouts.push_back(r);
        r.sign = -1;
        plan.rollouts.push_back(r);
      }
    return plan;
  }

  // The ARS update from every rollout's result, then the curve row and the
  // checkpoint (policy with the statistics it will be used with, and the
  // trainer state, each written atomically). Returns the curve row.
  ResultStore::TrainingIterationRecord Apply(TrainerState& st, const IterationPlan& plan,
                                             const std::vector<RolloutResult>& results, double iteration_wall_s,
                                             double session_wall_s) {
    std::vector<double> r_plus(ars_.directions, 0.0), r_minus(ars_.directions, 0.0);
    ResultStore::TrainingIterationRecord rec;
    rec.iteration = plan.iteration;
    rec.max_return = -1e300;
    rec.min_return = 1e300;
    for (std::size_t i = 0; i < plan.rollouts.size(); ++i) {
      const double ret = results[i].episode_return;
      (plan.rollouts[i].sign > 0 ? r_plus : r_minus)[plan.rollouts[i].direction] += ret / o_.episodes_per_direction;
      rec.mean_return += ret / plan.rollouts.size();
      rec.max_return = std::max(rec.max_return, ret);
      rec.min_return = std::min(rec.min_return, ret);
      rec.falls += results[i].fell;
      rec.failures += results[i].failed;
      st.stats.Merge(results[i].stats);
    }
    rec.episodes = static_cast<int>(plan.rollouts.size());
    const Eigen::VectorXd step = ArsStep(plan.batch, r_plus, r_minus, ars_);
    st.net.SetParameters(st.net.Parameters() + step);
    rec.step_norm = step.norm();
    rec.wall_time_s = iteration_wall_s;
    Store().WriteTrainingIteration(RunId(), rec);

    st.iterations_done = plan.iteration + 1;
    st.net.obs_mean() = st.stats.mean;
    st.net.obs_std() = st.stats.Std();
    const double wall = st.previous_wall_s + session_wall_s;
    st.net.metadata() = {{"training_spec", spec_.file},       {"training_spec_hash", spec_.hash},
                         {"git_commit", Commit()},            {"algorithm", "ARS V2-t"},
                         {"iterations_done", st.iterations_done}, {"training_wall_time_s", wall},
                         {"machine", MachineDescription()},   {"training_contexts", spec_.contexts.size()}};
    WriteAtomically(spec_.dir / o_.output, st.net.ToJson().dump(1) + "\n");
    WriteAtomically(checkpoint_, json{{"spec_hash", run_key_},
                                      {"iterations_done", st.iterations_done},
                                      {"wall_time_s", wall},
                                      {"policy", st.net.ToJson()},
                                      {"stats", StatsJson(st.stats)}}
                                     .dump());
    return rec;
  }

  void Report(const ResultStore::TrainingIterationRecord& rec, int first_iteration, double elapsed_s) const {
    if (!run_.on_progress) return;
    TrainProgress p;
    p.iteration = rec.iteration + 1;
    p.iterations = static_cast<int>(o_.iterations);
    p.mean_return = rec.mean_return;
    p.max_return = rec.max_return;
    p.falls = rec.falls;
    p.episodes = rec.episodes;
    p.elapsed_s = elapsed_s;
    p.eta_s = elapsed_s / (rec.iteration + 1 - first_iteration) * (o_.iterations - rec.iteration - 1);
    run_.on_progress(p);
  }

  fs::path ShardFile(int iteration, int task_index) const {
    return run_.shard_dir / ("iteration_" + std::to_string(iteration) + ".task_" + std::to_string(task_index) + "_of_" +
                             std::to_string(run_.task_count) + ".json");
  }

 private:
  static std::string Commit() {
#ifdef TRACER_GIT_COMMIT
    return TRACER_GIT_COMMIT;
#else
    return "unknown";
#endif
  }

  ResultStore& Store() {
    if (!store_) {
      if (!run_.db.parent_path().empty()) fs::create_directories(run_.db.parent_path());
      store_ = ResultStore::Open(run_.db, ResultStore::Access::kReadWrite);
    }
    return *store_;
  }

  std::int64_t RunId() {
    if (run_id_ < 0) {
      ParamLister lister;
      TrainingOptions copy = o_;
      copy.VisitParams(lister);
      json options_json = json::object();
      for (const auto& e : lister.entries()) options_json[e.path] = json::parse(e.value);
      run_id_ = Store().FindOrInsertTrainingRun(spec_.name, spec_.canonical_json, run_key_, "ARS V2-t",
                                                options_json.dump(), Commit());
    }
    return run_id_;
  }

  const ExperimentSpec& spec_;
  const TrainingOptions& o_;
  const TrainRunOptions& run_;
  const RobotModel robot_;
  RolloutRunner runner_;
  const ArsOptions ars_;
  std::string run_key_;
  fs::path checkpoint_;
  std::unique_ptr<ResultStore> store_;
  std::int64_t run_id_ = -1;
};

json RolloutResultJson(std::size_t index, const RolloutResult& r) {
  return {{"index", index},   {"return", r.episode_return}, {"fell", r.fell},
          {"failed", r.failed}, {"stats", StatsJson(r.stats)}};
}

TrainSummary SummaryOf(const ExperimentSpec& spec, const TrainingOptions& o, const TrainerState& st) {
  TrainSummary summary;
  summary.iterations_done = st.iterations_done;
  summary.policy_file = spec.dir / o.output;
  return summary;
}

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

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
    const std::vector<RolloutResult> results = RunAll(training.runner(), plan.nets, plan.rollouts, run.jobs);
    const auto rec = training.Apply(st, plan, results, Seconds(it_start), Seconds(start));
    summary.iterations_done = st.iterations_done;
    training.Report(rec, first_iteration, Seconds(start));
  }
  summary.wall_time_s = st.previous_wall_s + Seconds(start);
  return summary;
}

TrainSummary EvaluateShard(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
                           const TrainRunOptions& run) {
  TRACER_CHECK(run.task_count >= 1 && run.task_index >= 0 && run.task_index < run.task_count);
  const auto start = Clock::now();
  ArsTraining training(spec, o, registry, run);
  TrainerState st = training.LoadState(true);
  TrainSummary summary = SummaryOf(spec, o, st);
  if (st.iterations_done >= o.iterations) return summary;  // training finished: nothing to evaluate
  const IterationPlan plan = training.Plan(st);
  // This shard's rollouts: index % task_count == task_index, as for `tracer run`.
  std::vector<std::size_t> mine;
  std::vector<Rollout> subset;
  for (std::size_t i = static_cast<std::size_t>(run.task_index); i < plan.rollouts.size();
       i += static_cast<std::size_t>(run.task_count)) {
    mine.push_back(i);
    subset.push_back(plan.rollouts[i]);
  }
  const std::vector<RolloutResult> results = RunAll(training.runner(), plan.nets, subset, run.jobs);
  json rows = json::array();
  for (std::size_t k = 0; k < mine.size(); ++k) rows.push_back(RolloutResultJson(mine[k], results[k]));
  WriteAtomically(training.ShardFile(plan.iteration, run.task_index),
                  json{{"spec_hash", training.run_key()},
                       {"iteration", plan.iteration},
                       {"task_index", run.task_index},
                       {"task_count", run.task_count},
                       {"rollouts", plan.rollouts.size()},
                       {"wall_time_s", Seconds(start)},
                       {"results", rows}}
                      .dump() +
                      "\n");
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
  for (int t = 0; t < run.task_count; ++t) {
    const fs::path file = training.ShardFile(plan.iteration, t);
    std::ifstream in(file);
    if (!in)
      throw InputError(file.string() + ": missing: run `tracer train " + spec.file + " --task-index " +
                       std::to_string(t) + " --task-count " + std::to_string(run.task_count) +
                       "` for iteration " + std::to_string(plan.iteration) + " first");
    json j;
    try {
      j = json::parse(in);
    } catch (const json::exception& e) {
      throw InputError(file.string() + ": not a shard result (" + e.what() + ")");
    }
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
      slowest_shard_s = std::max(slowest_shard_s, j.value("wall_time_s", 0.0));
      for (const json& row : j.at("results")) {
        const std::size_t i = row.at("index").get<std::size_t>();
        if (i >= results.size() || i % static_cast<std::size_t>(run.task_count) != static_cast<std::size_t>(t) || seen[i])
          throw InputError(file.string() + ": rollout " + std::to_string(i) + " does not belong to task " +
                           std::to_string(t) + " or appears twice");
        seen[i] = true;
        RolloutResult& r = results[i];
        r.episode_return = row.at("return").get<double>();
        r.fell = row.at("fell").get<int>();
        r.failed = row.at("failed").get<int>();
        r.stats = StatsFromJson(row.at("stats"), file.string());
      }
    } catch (const json::exception& e) {
      throw InputError(file.string() + ": /results: not a list of rollout results (" + e.what() + ")");
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      throw InputError(training.ShardFile(plan.iteration, static_cast<int>(i % run.task_count)).string() +
                       ": rollout " + std::to_string(i) + " is missing");
  const auto rec = training.Apply(st, plan, results, slowest_shard_s + Seconds(start), slowest_shard_s + Seconds(start));
  training.Report(rec, plan.iteration, Seconds(start));
  summary.iterations_done = st.iterations_done;
  summary.wall_time_s = st.previous_wall_s + slowest_shard_s + Seconds(start);
  return summary;
}

}  // namespace tracer::learning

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

class RolloutRunner {
 public:
  RolloutRunner(const ExperimentSpec& spec, PluginRegistry& registry, const RobotModel& robot, double budget_s)
      : spec_(spec), registry_(registry), robot_(robot), budget_s_(budget_s) {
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
      for (const DecisionRecord& d : rec.decisions) out.episode_return += d.costs.reward;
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

TrainSummary Train(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
                   const TrainRunOptions& run) {
  const auto start = Clock::now();
  // A run is identified by its spec without training.iterations, so that a
  // finished run can be extended with --resume --set training.iterations=N.
  json identity = spec.effective;
  if (identity.contains("training")) identity["training"].erase("iterations");
  const std::string run_key = Sha256Hex(identity.dump());
  if (!run.db.parent_path().empty()) fs::create_directories(run.db.parent_path());
  const RobotModel robot = RobotModel::FromUrdfFile(spec.robot);
  RolloutRunner runner(spec, registry, robot, run.episode_budget_s);

  PolicyNetwork net(o.hidden_width > 0 ? std::vector<int>{static_cast<int>(o.hidden_width)} : std::vector<int>{},
                    ActionBounds{});
  RunningStats stats(kNumFeatures);
  int first_iteration = 0;
  double previous_wall_s = 0.0;
  const fs::path checkpoint = run.checkpoint_dir / "checkpoint.json";
  if (run.resume && fs::exists(checkpoint)) {
    const json c = json::parse(std::ifstream(checkpoint));
    if (c.at("spec_hash") != run_key)
      throw InputError(checkpoint.string() + ": checkpoint of another spec (hash " +
                       c.at("spec_hash").get<std::string>().substr(0, 12) + "); expected " + run_key.substr(0, 12));
    net = PolicyNetwork::FromJson(c.at("policy"), checkpoint.string());
    stats.count = c.at("stats").at("count").get<double>();
    stats.mean = Eigen::Map<const Eigen::VectorXd>(c["stats"]["mean"].get<std::vector<double>>().data(), kNumFeatures);
    stats.m2 = Eigen::Map<const Eigen::VectorXd>(c["stats"]["m2"].get<std::vector<double>>().data(), kNumFeatures);
    first_iteration = c.at("iterations_done").get<int>();
    previous_wall_s = c.value("wall_time_s", 0.0);
  }

  auto store = ResultStore::Open(run.db, ResultStore::Access::kReadWrite);
  ParamLister lister;
  TrainingOptions copy = o;
  copy.VisitParams(lister);
  json options_json = json::object();
  for (const auto& e : lister.entries()) options_json[e.path] = json::parse(e.value);
#ifdef TRACER_GIT_COMMIT
  const std::string commit = TRACER_GIT_COMMIT;
#else
  const std::string commit = "unknown";
#endif
  const std::int64_t run_id =
      store->FindOrInsertTrainingRun(spec.name, spec.canonical_json, run_key, "ARS V2-t", options_json.dump(), commit);

  const ArsOptions ars{static_cast<int>(o.directions), static_cast<int>(o.top_directions), o.step_size, o.noise};
  const fs::path policy_file = spec.dir / o.output;
  TrainSummary summary;
  summary.policy_file = policy_file;
  for (int it = first_iteration; it < o.iterations; ++it) {
    const auto it_start = Clock::now();
    // Everything random in iteration `it` derives from (seed, it): a resumed
    // run redoes exactly the iteration it was killed in.
    SplitMix64 rng(MixSeed(static_cast<std::uint64_t>(o.seed), static_cast<std::uint64_t>(it)));
    const ArsBatch batch = DrawBatch(net.num_parameters(), ars.directions, rng);
    net.obs_mean() = stats.mean;
    net.obs_std() = stats.Std();
    std::vector<PolicyNetwork> nets{net};
    for (const Eigen::VectorXd& d : batch.deltas) {
      PolicyNetwork plus = net, minus = net;
      plus.SetParameters(net.Parameters() + o.noise * d);
      minus.SetParameters(net.Parameters() - o.noise * d);
      nets.push_back(plus);
      nets.push_back(minus);
    }
    std::vector<Rollout> rollouts;
    for (int k = 0; k < ars.directions; ++k)
      for (int e = 0; e < o.episodes_per_direction; ++e) {
        // Common random numbers: + and − see the same context, β and seed.
        Rollout r;
        r.direction = k;
        r.context = static_cast<int>(rng.UniformBelow(spec.contexts.size()));
        r.beta = DrawBeta(rng, k * static_cast<int>(o.episodes_per_direction) + e + it);
        r.seed = rng.Next() >> 1;
        r.sign = +1;
        rollouts.push_back(r);
        r.sign = -1;
        rollouts.push_back(r);
      }
    const std::vector<RolloutResult> results = RunAll(runner, nets, rollouts, run.jobs);
    std::vector<double> r_plus(ars.directions, 0.0), r_minus(ars.directions, 0.0);
    ResultStore::TrainingIterationRecord rec;
    rec.iteration = it;
    rec.max_return = -1e300;
    rec.min_return = 1e300;
    for (std::size_t i = 0; i < rollouts.size(); ++i) {
      const double ret = results[i].episode_return;
      (rollouts[i].sign > 0 ? r_plus : r_minus)[rollouts[i].direction] += ret / o.episodes_per_direction;
      rec.mean_return += ret / rollouts.size();
      rec.max_return = std::max(rec.max_return, ret);
      rec.min_return = std::min(rec.min_return, ret);
      rec.falls += results[i].fell;
      rec.failures += results[i].failed;
      stats.Merge(results[i].stats);
    }
    rec.episodes = static_cast<int>(rollouts.size());
    const Eigen::VectorXd step = ArsStep(batch, r_plus, r_minus, ars);
    net.SetParameters(net.Parameters() + step);
    rec.step_norm = step.norm();
    rec.wall_time_s = std::chrono::duration<double>(Clock::now() - it_start).count();
    store->WriteTrainingIteration(run_id, rec);

    // Checkpoint: the policy (with the statistics it will be used with) and
    // the trainer state, each written atomically.
    net.obs_mean() = stats.mean;
    net.obs_std() = stats.Std();
    const double wall = previous_wall_s + std::chrono::duration<double>(Clock::now() - start).count();
    net.metadata() = {{"training_spec", spec.file},       {"training_spec_hash", spec.hash},
                      {"git_commit", commit},             {"algorithm", "ARS V2-t"},
                      {"iterations_done", it + 1},        {"training_wall_time_s", wall},
                      {"machine", MachineDescription()},  {"training_contexts", spec.contexts.size()}};
    WriteAtomically(policy_file, net.ToJson().dump(1) + "\n");
    WriteAtomically(checkpoint, json{{"spec_hash", run_key},
                                     {"iterations_done", it + 1},
                                     {"wall_time_s", wall},
                                     {"policy", net.ToJson()},
                                     {"stats", StatsJson(stats)}}
                                    .dump());
    summary.iterations_done = it + 1;
    if (run.on_progress) {
      TrainProgress p;
      p.iteration = it + 1;
      p.iterations = static_cast<int>(o.iterations);
      p.mean_return = rec.mean_return;
      p.max_return = rec.max_return;
      p.falls = rec.falls;
      p.episodes = rec.episodes;
      p.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
      p.eta_s = p.elapsed_s / (it + 1 - first_iteration) * (o.iterations - it - 1);
      run.on_progress(p);
    }
  }
  summary.wall_time_s = previous_wall_s + std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace tracer::learning

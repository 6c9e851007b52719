#include "core/learning/ars_training.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>

#include "core/common/error.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/common/param_list.h"
#include "core/common/sha256.h"
#include "core/layers/constant_command.h"
#include "core/learning/trainable_strategy.h"

namespace tracer::learning {

namespace fs = std::filesystem;
using nlohmann::json;
using policy::PolicyNetwork;

namespace {

std::string MachineDescription() {
  utsname u{};
  ::uname(&u);
  return std::string(u.sysname) + " " + u.release + " " + u.machine + ", " +
         std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " cores";
}

std::string Commit() {
#ifdef TRACER_GIT_COMMIT
  return TRACER_GIT_COMMIT;
#else
  return "unknown";
#endif
}

LayerConfig TrainingConfig(const ExperimentSpec& spec, const RobotModel& robot) {
  LayerConfig c;
  c.robot = &robot;
  c.dt_sim_s = spec.timing.dt_sim_s;
  c.dt_decision_s = spec.timing.dt_decision_s;
  c.spec_dir = spec.dir;
  c.training = true;
  return c;
}

PolicyNetwork UntrainedNetwork(PluginRegistry& registry, const ExperimentSpec& spec, const RobotModel& robot,
                               const TrainingOptions& o) {
  const PluginChoice& choice = spec.training_layers.strategy;
  const LayerPtr<StrategyLayer> strategy = BuildLayer<StrategyLayer>(registry, choice, TrainingConfig(spec, robot));
  const auto* trainable = dynamic_cast<const TrainableStrategy*>(strategy.get());
  if (trainable == nullptr)
    throw InputError(spec.file + ": " + choice.pointer + "/plugin: expected a trainable Strategy plugin (one that "
                     "implements TrainableStrategy, e.g. a policy network), found '" + choice.plugin + "'");
  // The policy reads the z of the spec's Interaction layer: its size and
  // model from one inference on an empty history.
  const LayerPtr<InteractionLayer> interaction =
      BuildLayer<InteractionLayer>(registry, spec.training_layers.interaction, TrainingConfig(spec, robot));
  const InteractionLatent z = interaction->Infer(InteractionHistory{});
  return trainable->UntrainedNetwork(
      o.hidden_width > 0 ? std::vector<int>{static_cast<int>(o.hidden_width)} : std::vector<int>{},
      {static_cast<int>(z.z.size()), z.z.empty() ? std::string() : z.model_sha256}, TrainedActionSpace(spec, o));
}

}  // namespace

policy::ActionSpace TrainedActionSpace(const ExperimentSpec& spec, const TrainingOptions& o) {
  if (o.action != "residual") return policy::ActionSpace::Named(o.action);
  const fs::path file = spec.dir / o.nominal;
  ThetaValues nominal{};
  ReadConstantCommandFile(file, nominal, "omega_z_radps");
  return policy::ActionSpace::ResidualAround(ActionOf(nominal), file.string(), o.residual_yaw_half_width_radps);
}

namespace {

json RunIdentity(const ExperimentSpec& spec, const std::string& nominal_sha256) {
  // A run is identified by its spec without training.iterations, so that a
  // finished run can be extended with --resume --set training.iterations=N;
  // the residual nominal enters by content (the file may change, not its name).
  json identity = spec.effective;
  if (identity.contains("training")) identity["training"].erase("iterations");
  if (!nominal_sha256.empty()) identity["training"]["nominal_sha256"] = nominal_sha256;
  return identity;
}

}  // namespace

ArsTraining::ArsTraining(const ExperimentSpec& spec, const TrainingOptions& o, PluginRegistry& registry,
                         const TrainRunOptions& run)
    : spec_(spec), o_(o), run_(run), registry_(registry), robot_(RobotModel::FromUrdfFile(spec.robot)),
      ars_{static_cast<int>(o.directions), static_cast<int>(o.top_directions), o.step_size, o.noise},
      untrained_(UntrainedNetwork(registry, spec, robot_, o)) {
  rollouts_.spec = &spec_;
  rollouts_.trial = {&robot_, spec.task, spec.timing, spec.metrics, spec.dir, run.episode_budget_s, true};
  rollouts_.objective = o.objective;
  rollouts_.num_features = untrained_.num_inputs();
  if (!o.nominal.empty()) nominal_sha256_ = Sha256FileHex(spec.dir / o.nominal);
  run_key_ = Sha256Hex(RunIdentity(spec, nominal_sha256_).dump());
  checkpoint_ = run.checkpoint_dir / "checkpoint.json";
  // The policy file may replace an earlier policy, never an input.
  OutputRule rule{"the policy", {spec.file, run.db, checkpoint_}, [](const fs::path& p) {
                    return JsonFormatProblem(p, policy::kPolicyFormat);
                  }};
  for (const InputFile& f : spec.input_files) rule.inputs.push_back(f.path);
  if (!o.nominal.empty()) rule.inputs.push_back(spec.dir / o.nominal);
  CheckOutputFile(spec_.dir / o_.output, rule);
}

TrainerState ArsTraining::LoadState(bool from_checkpoint) const {
  TrainerState st{untrained_, RunningStats(num_features())};
  if (!from_checkpoint || !fs::exists(checkpoint_)) return st;
  const json c = json_io::ParseText(json_io::ReadText(checkpoint_, "the training checkpoint"), checkpoint_.string(),
                                    "a training checkpoint");
  if (c.at("spec_hash") != run_key_)
    throw InputError(checkpoint_.string() + ": checkpoint of another spec (hash " +
                     c.at("spec_hash").get<std::string>().substr(0, 12) + "); expected " + run_key_.substr(0, 12));
  st.net = PolicyNetwork::FromJson(c.at("policy"), checkpoint_.string());
  st.stats = StatsFromJson(c.at("stats"), num_features(), checkpoint_.string());
  st.iterations_done = c.at("iterations_done").get<int>();
  st.previous_wall_s = c.value("wall_time_s", 0.0);
  return st;
}

IterationPlan ArsTraining::Plan(TrainerState& st) const {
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

std::vector<RolloutResult> ArsTraining::Evaluate(const IterationPlan& plan, const std::vector<std::size_t>& which) {
  return EvaluateRollouts(registry_, rollouts_, plan.nets, plan.rollouts, which, run_.jobs);
}

TrainingIterationRecord ArsTraining::Apply(TrainerState& st, const IterationPlan& plan,
                                           std::vector<RolloutResult> results, double iteration_wall_s,
                                           double invocation_wall_s) {
  std::vector<double> r_plus(ars_.directions, 0.0), r_minus(ars_.directions, 0.0);
  std::vector<TrainingRolloutRecord> rows;
  TrainingIterationRecord rec;
  rec.iteration = plan.iteration;
  rec.max_return = -1e300;
  rec.min_return = 1e300;
  for (std::size_t i = 0; i < plan.rollouts.size(); ++i) {
    const Rollout& r = plan.rollouts[i];
    const double ret = results[i].episode_return;
    (r.sign > 0 ? r_plus : r_minus)[r.direction] += ret / o_.episodes_per_direction;
    rec.mean_return += ret / plan.rollouts.size();
    rec.max_return = std::max(rec.max_return, ret);
    rec.min_return = std::min(rec.min_return, ret);
    rec.falls += results[i].fell;
    rec.failures += results[i].failed;
    st.stats.Merge(results[i].stats);
    TrainingRolloutRecord row = results[i].record;
    row.rollout = static_cast<int>(i);
    row.direction = r.direction;
    row.sign = r.sign;
    row.context = spec_.contexts.at(static_cast<std::size_t>(r.context)).name;
    row.beta = r.beta;
    row.seed = static_cast<std::int64_t>(r.seed);
    row.episode_return = ret;
    rows.push_back(std::move(row));
  }
  rec.episodes = static_cast<int>(plan.rollouts.size());
  const Eigen::VectorXd step = ArsStep(plan.batch, r_plus, r_minus, ars_);
  st.net.SetParameters(st.net.Parameters() + step);
  rec.step_norm = step.norm();
  rec.wall_time_s = iteration_wall_s;
  Store().WriteTrainingIteration(RunId(), rec, rows);

  st.iterations_done = plan.iteration + 1;
  st.net.obs_mean() = st.stats.mean;
  st.net.obs_std() = st.stats.Std();
  const double wall = st.previous_wall_s + invocation_wall_s;
  st.net.metadata() = {{"training_spec", spec_.file},       {"training_spec_hash", spec_.hash},
                       {"git_commit", Commit()},            {"algorithm", "ARS V2-t"},
                       {"iterations_done", st.iterations_done}, {"training_wall_time_s", wall},
                       {"machine", MachineDescription()},   {"training_contexts", spec_.contexts.size()},
                       {"training_seed", o_.seed}};
  if (!o_.nominal.empty()) st.net.metadata()["residual_nominal"] = {{"file", o_.nominal}, {"sha256", nominal_sha256_}};
  WriteFileAtomically(spec_.dir / o_.output, st.net.ToJson().dump(1) + "\n", "the policy");
  WriteFileAtomically(checkpoint_, json{{"spec_hash", run_key_},
                                    {"iterations_done", st.iterations_done},
                                    {"wall_time_s", wall},
                                    {"policy", st.net.ToJson()},
                                    {"stats", StatsJson(st.stats)}}
                                   .dump(),
                      "the training checkpoint");
  return rec;
}

void ArsTraining::Report(const TrainingIterationRecord& rec, int first_iteration, double elapsed_s) const {
  if (!run_.on_progress) return;
  TrainProgress p;
  p.iteration = rec.iteration + 1;
  p.iterations = static_cast<int>(o_.iterations);
  p.mean_return = rec.mean_return;
  p.max_return = rec.max_return;
  p.falls = rec.falls;
  p.failures = rec.failures;
  p.episodes = rec.episodes;
  p.elapsed_s = elapsed_s;
  p.eta_s = elapsed_s / (rec.iteration + 1 - first_iteration) * (o_.iterations - rec.iteration - 1);
  run_.on_progress(p);
}

fs::path ArsTraining::ShardFile(int iteration, int task_index) const {
  return run_.shard_dir / ("iteration_" + std::to_string(iteration) + ".task_" + std::to_string(task_index) + "_of_" +
                           std::to_string(run_.task_count) + ".json");
}

ResultStore& ArsTraining::Store() {
  if (!store_) {
    if (!run_.db.parent_path().empty()) fs::create_directories(run_.db.parent_path());
    store_ = ResultStore::Open(run_.db, ResultStore::Access::kReadWrite);
  }
  return *store_;
}

std::int64_t ArsTraining::RunId() {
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

}  // namespace tracer::learning

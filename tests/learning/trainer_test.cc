// Mechanics of `tracer train` on a tiny spec with the joint_pd Execution:
// curve rows, checkpoint + resume, provenance in the policy file, and common
// random numbers (a policy that cannot affect the robot gets R+ == R-).
#include "core/learning/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/sha256.h"
#include "core/learning/ars_training.h"
#include "core/learning/policy_network.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer::learning {
namespace {

namespace fs = std::filesystem;

TEST(TrainerTest, WritesCurveCheckpointsAndResumes) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_train_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path spec_file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/train_tiny.json";
  const std::string out = "training.output=\"" + (dir / "policy.json").string() + "\"";
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  TrainRunOptions run;
  run.db = dir / "curve.sqlite";
  run.checkpoint_dir = dir / "ck";
  run.jobs = 2;
  {
    const ExperimentSpec spec = LoadSpec(spec_file, {out}, registry, SpecKind::kTraining);
    const TrainSummary s = Train(spec, ParseTrainingOptions(spec), registry, run);
    EXPECT_EQ(s.iterations_done, 2);
  }
  {
    run.resume = true;
    const ExperimentSpec spec = LoadSpec(spec_file, {out, "training.iterations=3"}, registry, SpecKind::kTraining);
    const TrainSummary s = Train(spec, ParseTrainingOptions(spec), registry, run);
    EXPECT_EQ(s.iterations_done, 3);
  }
  auto store = ResultStore::Open(run.db, ResultStore::Access::kReadOnly);
  const QueryResult q = store->Query(
      "SELECT count(*), count(DISTINCT training_run_id), max(step_norm), sum(episodes) FROM training_iteration");
  EXPECT_EQ(std::get<std::int64_t>(q.rows[0][0]), 3);
  EXPECT_EQ(std::get<std::int64_t>(q.rows[0][1]), 1);
  // joint_pd ignores Θ: + and − rollouts share context, β and seed, so their
  // returns are identical and ARS takes no step.
  EXPECT_EQ(std::get<double>(q.rows[0][2]), 0.0);
  EXPECT_EQ(std::get<std::int64_t>(q.rows[0][3]), 3 * 2 * 2);
  const policy::PolicyNetwork p = policy::PolicyNetwork::FromFile(dir / "policy.json");
  EXPECT_EQ(p.metadata().at("iterations_done"), 3);
  EXPECT_EQ(p.metadata().at("training_seed"), ParseTrainingOptions(LoadSpec(spec_file, {out}, registry,
                                                                             SpecKind::kTraining)).seed);
  EXPECT_EQ(p.metadata().at("algorithm"), "ARS V2-t");
  EXPECT_TRUE(p.metadata().contains("training_spec_hash"));
  EXPECT_TRUE(p.metadata().contains("git_commit"));
  EXPECT_TRUE(p.metadata().contains("training_wall_time_s"));
  fs::remove_all(dir);
}

// One iteration of train_tiny.json with `overrides`; returns the database.
fs::path TrainOneIteration(const fs::path& dir, std::vector<std::string> overrides) {
  const fs::path spec_file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/train_tiny.json";
  overrides.push_back("training.output=\"" + (dir / "policy.json").string() + "\"");
  overrides.push_back("training.iterations=1");
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec = LoadSpec(spec_file, overrides, registry, SpecKind::kTraining);
  TrainRunOptions run;
  run.db = dir / "curve.sqlite";
  run.checkpoint_dir = dir / "ck";
  run.jobs = 2;
  EXPECT_EQ(Train(spec, ParseTrainingOptions(spec), registry, run).iterations_done, 1);
  return run.db;
}

const std::string kFixtures = FIXTURE_PLUGIN_DIR;

TEST(TrainerTest, RecordsEveryFailedRolloutWithItsReason) {
  for (const std::string fault : {"segfault", "throw"}) {
    const fs::path dir = fs::temp_directory_path() / ("tracer_train_fail_" + std::to_string(::getpid()) + fault);
    fs::remove_all(dir);
    const fs::path db =
        TrainOneIteration(dir, {"strategy.plugin=crashing_policy", "strategy.path=" + kFixtures + "/tracer_crashing_policy.so",
                                "strategy.params.fault=" + fault});
    auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
    const QueryResult it = store->Query("SELECT episodes, failures FROM training_iteration");
    ASSERT_EQ(it.rows.size(), 1u);
    EXPECT_EQ(std::get<std::int64_t>(it.rows[0][0]), 4);  // 2 directions x 1 episode x (+, -)
    EXPECT_EQ(std::get<std::int64_t>(it.rows[0][1]), 4) << "every rollout crashed at its second decision";
    const QueryResult rows = store->Query("SELECT status, failure_reason, episode_return FROM training_rollout");
    ASSERT_EQ(rows.rows.size(), 4u);
    for (const auto& r : rows.rows) {
      EXPECT_EQ(std::get<std::string>(r[0]), "failed");
      const std::string reason = std::get<std::string>(r[1]);
      EXPECT_NE(reason.find("strategy layer"), std::string::npos) << reason;
      EXPECT_NE(reason.find(fault == "segfault" ? "SIGSEGV" : "fixture fault: policy weights corrupted"),
                std::string::npos)
          << reason;
      EXPECT_LT(std::get<double>(r[2]), 0.0) << "a failed rollout is never rewarded";
    }
    fs::remove_all(dir);
  }
}

TEST(TrainerTest, RunsTheInteractionLayerTheSpecNames) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_train_interaction_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "infer.log";
  const fs::path db = TrainOneIteration(
      dir, {"interaction.plugin=counting_interaction",
            "interaction.path=" + kFixtures + "/tracer_counting_interaction.so",
            "interaction.params.log_file=\"" + log.string() + "\""});
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  const QueryResult q = store->Query("SELECT sum(n_decisions), count(*) FROM training_rollout WHERE status = 'done'");
  const std::int64_t decisions = std::get<std::int64_t>(q.rows[0][0]);
  EXPECT_EQ(std::get<std::int64_t>(q.rows[0][1]), 4);
  EXPECT_GT(decisions, 0);
  std::ifstream in(log);
  std::int64_t calls = 0;
  for (std::string line; std::getline(in, line);) calls += line == "infer";
  // One Infer call per decision of every rollout, and two on an empty
  // history before any: the spec validator's check that the Strategy can
  // read this z, and the trainer's sizing of the policy's z input.
  EXPECT_EQ(calls, decisions + 2) << "one Infer call per decision of every rollout (+2 probes)";
  fs::remove_all(dir);
}

TEST(TrainerTest, RejectsConditionsAndBadTrainingBlock) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const fs::path spec_file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/train_tiny.json";
  const ExperimentSpec spec = LoadSpec(spec_file, {"training.top_directions=5", "training.noize=1"}, registry,
                                       SpecKind::kTraining);
  try {
    ParseTrainingOptions(spec);
    FAIL();
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].pointer, "/training/noize");
    EXPECT_EQ(e.issues()[0].hint, "did you mean 'noise'?");
    EXPECT_EQ(e.issues()[1].pointer, "/training/top_directions");
  }
  EXPECT_THROW(LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/valid_minimal.json", {}, registry,
                        SpecKind::kTraining),
               ValidationError);
}

DecisionRecord Decision(double c_m, double c_s, double c_e, double c_aux, const std::array<double, 3>& beta) {
  DecisionRecord d;
  d.costs.c_motion = c_m;
  d.costs.c_stability = c_s;
  d.costs.c_energy = c_e;
  d.costs.c_aux = c_aux;
  d.costs.reward = -(beta[0] * c_m + beta[1] * c_s + beta[2] * c_e) - c_aux;
  return d;
}

// Closed forms of the two episode scores on a hand-made three-decision episode.
TEST(TrainerTest, EpisodeScoresMatchTheirDefinitions) {
  const std::array<double, 3> beta{0.15, 0.15, 0.70};
  const std::vector<DecisionRecord> ep = {Decision(0.2, 0.01, 0.3, 0.0, beta), Decision(0.4, 0.03, 0.1, 0.5, beta),
                                          Decision(0.0, 0.02, 0.2, -2.0, beta)};
  // sum: Σ r_t = −Σ β·C_t − Σ C_aux,t
  const double sum = -(0.15 * 0.6 + 0.15 * 0.06 + 0.70 * 0.6) - (0.5 - 2.0);
  EXPECT_NEAR(EpisodeScore(ep, beta, "sum", 10), sum, 1e-12);
  // mean_cost: −N_max β·C̄ − Σ C_aux,t with C̄ the mean over the three decisions
  const double mean = -10 * (0.15 * 0.2 + 0.15 * 0.02 + 0.70 * 0.2) - (0.5 - 2.0);
  EXPECT_NEAR(EpisodeScore(ep, beta, "mean_cost", 10), mean, 1e-12);
  // The point of mean_cost: doubling an episode's length at the same
  // per-decision costs doubles the β-weighted part of "sum" but leaves the
  // β-weighted part of "mean_cost" unchanged.
  std::vector<DecisionRecord> twice = ep;
  for (DecisionRecord d : ep) {
    d.costs.c_aux = 0;
    d.costs.reward = -(beta[0] * d.costs.c_motion + beta[1] * d.costs.c_stability + beta[2] * d.costs.c_energy);
    twice.push_back(d);
  }
  EXPECT_NEAR(EpisodeScore(twice, beta, "mean_cost", 10), mean, 1e-12);
  EXPECT_NEAR(EpisodeScore(twice, beta, "sum", 10), sum - (0.15 * 0.6 + 0.15 * 0.06 + 0.70 * 0.6), 1e-12);
}

// Training is reproducible from its spec: the same spec and seed give the
// same policy (weights, normalisation, bounds) whatever the number of worker
// processes, and whether the population is evaluated in one process or as
// shards gathered afterwards (docs/scaling.md). Runs the real nmpc Execution so that
// Θ moves the robot and ARS actually changes the weights (checked, so the
// comparison cannot pass by the policy never moving).
class TrainerReproTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_train_repro_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExperimentSpec Spec(const std::string& name, const std::vector<std::string>& extra = {}) {
    const fs::path spec_file = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/train_tiny.json";
    std::vector<std::string> overrides = {"training.output=\"" + (dir_ / (name + ".json")).string() + "\"",
                                          "execution.plugin=\"nmpc\"", "training.hidden_width=0",
                                          "task.timeout_s=1.0"};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    return LoadSpec(spec_file, overrides, registry_, SpecKind::kTraining);
  }
  TrainRunOptions Run(const std::string& name, int jobs) {
    TrainRunOptions run;
    run.db = dir_ / (name + ".sqlite");
    run.checkpoint_dir = dir_ / name;
    run.shard_dir = dir_ / name / "shards";
    run.jobs = jobs;
    return run;
  }
  nlohmann::json Policy(const std::string& name) {
    std::ifstream in(dir_ / (name + ".json"));
    nlohmann::json j = nlohmann::json::parse(in);
    j.erase("metadata");  // wall time differs; the rest must not
    return j;
  }
  nlohmann::json Train(const std::string& name, int jobs, const std::vector<std::string>& extra = {}) {
    const ExperimentSpec spec = Spec(name, extra);
    learning::Train(spec, ParseTrainingOptions(spec), registry_, Run(name, jobs));
    return Policy(name);
  }

  fs::path dir_;
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

TEST_F(TrainerReproTest, SameSpecAndSeedGiveTheSamePolicy) {
  const nlohmann::json a = Train("a", 2);
  const nlohmann::json b = Train("b", 1);
  EXPECT_EQ(a.dump(), b.dump());
  auto store = ResultStore::Open(dir_ / "a.sqlite", ResultStore::Access::kReadOnly);
  const QueryResult q = store->Query("SELECT min(step_norm), count(*) FROM training_iteration");
  EXPECT_GT(std::get<double>(q.rows[0][0]), 0.0) << "ARS never moved the policy: the comparison would be vacuous";
  EXPECT_EQ(std::get<std::int64_t>(q.rows[0][1]), 2);
}

// The heterogeneous policy's configuration: 6-D Θ (gait authority) and the z
// of the shipped history model as input. Reproducible as the 3-D one is, and
// the file says what it outputs and which model's z it reads.
TEST_F(TrainerReproTest, GaitPolicyReadingZIsReproducibleAndDeclaresItsInputsAndOutputs) {
  const fs::path model = fs::path(TRACER_SOURCE_DIR) / "experiments/interaction/models/go2_interaction.json";
  const std::vector<std::string> gait_z = {
      "training.action=gait",
      "interaction={\"plugin\": \"history\", \"params\": {\"file\": \"" + model.string() + "\"}}"};
  const nlohmann::json a = Train("gait_a", 2, gait_z);
  const nlohmann::json b = Train("gait_b", 1, gait_z);
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a["action_bounds"]["components"].size(), 6u);
  EXPECT_EQ(a["interaction"]["z_dim"], 6);
  EXPECT_EQ(a["interaction"]["model_sha256"], Sha256FileHex(model));
  const policy::PolicyNetwork p = policy::PolicyNetwork::FromJson(a, "gait_a.json");
  EXPECT_EQ(p.action_space(), policy::ActionSpace::Gait());
  EXPECT_EQ(p.num_inputs(), policy::kNumFeatures + 6);
  auto store = ResultStore::Open(dir_ / "gait_a.sqlite", ResultStore::Access::kReadOnly);
  const QueryResult q = store->Query("SELECT min(step_norm) FROM training_iteration");
  EXPECT_GT(std::get<double>(q.rows[0][0]), 0.0) << "ARS never moved the policy: the comparison would be vacuous";
  // The weights of the gait outputs and of the z inputs moved too.
  const Eigen::VectorXd theta = p.Parameters();  // W (6 × 33, column-major), then b
  double gait_rows = 0.0, z_columns = 0.0;
  for (int c = 0; c < p.num_inputs(); ++c)
    for (int r = 3; r < 6; ++r) gait_rows += std::abs(theta(c * 6 + r));
  for (int c = policy::kNumFeatures; c < p.num_inputs(); ++c)
    for (int r = 0; r < 6; ++r) z_columns += std::abs(theta(c * 6 + r));
  EXPECT_GT(gait_rows, 0.0);
  EXPECT_GT(z_columns, 0.0);
}

// The residual action: the trained file carries the nominal read from the
// spec's command file (ω_z steered), ARS moved it, and the run's identity
// follows the file's content. A residual spec without a nominal, or a
// nominal with another action, is a validation error naming the key.
TEST_F(TrainerReproTest, ResidualPolicyActsAroundTheNominalCommandFile) {
  fs::create_directories(dir_);
  const fs::path nominal = dir_ / "nominal.json";
  std::ofstream(nominal) << R"({"v_x_mps": 0.35, "omega_z_radps": 0.2, "body_height_m": 0.29,
                               "swing_height_m": 0.09, "gait_period_s": 0.45, "duty_factor": 0.62})";
  const std::vector<std::string> residual = {"training.action=residual",
                                             "training.nominal=\"" + nominal.string() + "\""};
  const nlohmann::json a = Train("residual", 2, residual);
  const policy::PolicyNetwork p = policy::PolicyNetwork::FromJson(a, "residual.json");
  ASSERT_TRUE(p.action_space().residual.has_value());
  EXPECT_EQ(p.action_space().residual->nominal, (std::vector<double>{0.35, 0.0, 0.29, 0.09, 0.45, 0.62}));
  EXPECT_EQ(p.action_space().components[0].lower, 0.1);
  EXPECT_GT(p.Parameters().norm(), 0.0) << "ARS never moved the policy";
  std::ifstream in(dir_ / "residual.json");
  const nlohmann::json meta = nlohmann::json::parse(in)["metadata"];
  EXPECT_EQ(meta["residual_nominal"]["sha256"], Sha256FileHex(nominal));
  const ExperimentSpec spec = Spec("residual", residual);
  const std::string key = ArsTraining(spec, ParseTrainingOptions(spec), registry_, Run("residual", 1)).run_key();
  std::ofstream(nominal) << R"({"v_x_mps": 0.3, "body_height_m": 0.29, "swing_height_m": 0.09,
                               "gait_period_s": 0.45, "duty_factor": 0.62})";
  EXPECT_NE(ArsTraining(spec, ParseTrainingOptions(spec), registry_, Run("residual", 1)).run_key(), key);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"training.action=residual"},
        std::vector<std::string>{"training.action=gait", "training.nominal=\"" + nominal.string() + "\""}}) {
    const ExperimentSpec b = Spec("bad", bad);
    try {
      ParseTrainingOptions(b);
      ADD_FAILURE() << "accepted " << bad.back();
    } catch (const ValidationError& e) {
      ASSERT_EQ(e.issues().size(), 1u);
      EXPECT_EQ(e.issues()[0].pointer, "/training/nominal");
    }
  }
}

// The shipped Table I policy is reproduced by its documented command
// (docs/training.md "The shipped policy"; a full retrain is ≈ 10 min). Here
// the first iteration of that very training — experiments/train_hl.json as
// committed, nmpc rollouts on the twelve Perlin contexts — is retrained and
// compared with a frozen checkpoint of it, weights and normalisation bit for
// bit. The frozen file records the spec hash it came from, so a change to the
// training spec fails here with the command that refreshes it.
TEST_F(TrainerReproTest, TableOneTrainingReproducesItsFrozenFirstIteration) {
  const fs::path source = TRACER_SOURCE_DIR;
  const fs::path frozen = source / "tests/fixtures/policies/train_hl_first_iteration.json";
  const ExperimentSpec as_frozen =
      LoadSpec(source / "experiments/train_hl.json",
               {"training.iterations=1", "training.output=\"../tests/fixtures/policies/train_hl_first_iteration.json\""},
               registry_, SpecKind::kTraining);
  std::ifstream in(frozen);
  nlohmann::json want = nlohmann::json::parse(in);
  ASSERT_EQ(want.at("metadata").at("training_spec_hash"), as_frozen.hash)
      << frozen << " was frozen from another experiments/train_hl.json; refresh it with\n  tracer train "
      << "experiments/train_hl.json --set training.iterations=1 --set "
         "training.output=../tests/fixtures/policies/train_hl_first_iteration.json --db results/train_hl_prefix.sqlite --checkpoints results/train_hl_prefix";
  want.erase("metadata");

  const ExperimentSpec spec =
      LoadSpec(source / "experiments/train_hl.json",
               {"training.iterations=1", "training.output=\"" + (dir_ / "prefix.json").string() + "\""}, registry_,
               SpecKind::kTraining);
  learning::Train(spec, ParseTrainingOptions(spec), registry_, Run("prefix", 2));
  const nlohmann::json got = Policy("prefix");
  EXPECT_GT(policy::PolicyNetwork::FromJson(got, "prefix.json").Parameters().norm(), 0.0)
      << "ARS never moved the policy: the comparison would be vacuous";
  EXPECT_EQ(got.dump(), want.dump());
}

TEST_F(TrainerReproTest, ShardedPopulationEvaluationGivesTheSamePolicyAsOneProcess) {
  const nlohmann::json whole = Train("whole", 1);
  const ExperimentSpec spec = Spec("sharded");
  const TrainingOptions options = ParseTrainingOptions(spec);
  TrainRunOptions run = Run("sharded", 1);
  run.task_count = 3;  // train_tiny: 2 directions × 1 episode × ± = 4 rollouts, so task 0 has two
  // Gathering before every task has run names the missing file.
  try {
    GatherShards(spec, options, registry_, run);
    FAIL() << "gathered without shards";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("iteration_0.task_0_of_3.json: missing"), std::string::npos) << e.what();
  }
  for (int it = 0; it < 2; ++it) {
    for (int t = 2; t >= 0; --t) {  // any order, as on a cluster
      run.task_index = t;
      EXPECT_EQ(EvaluateShard(spec, options, registry_, run).iterations_done, it);
    }
    EXPECT_EQ(GatherShards(spec, options, registry_, run).iterations_done, it + 1);
  }
  EXPECT_EQ(Policy("sharded").dump(), whole.dump());
  // Once trained, both do nothing; the curve has one row per iteration.
  EXPECT_EQ(EvaluateShard(spec, options, registry_, run).iterations_done, 2);
  EXPECT_EQ(GatherShards(spec, options, registry_, run).iterations_done, 2);
  auto store = ResultStore::Open(dir_ / "sharded.sqlite", ResultStore::Access::kReadOnly);
  EXPECT_EQ(std::get<std::int64_t>(store->Query("SELECT count(*) FROM training_iteration").rows[0][0]), 2);

  // A shard of another task count is refused, naming the file and the field.
  const ExperimentSpec longer = LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/train_tiny.json",
                                         {"training.output=\"" + (dir_ / "sharded.json").string() + "\"",
                                          "execution.plugin=\"nmpc\"", "training.hidden_width=0",
                                          "task.timeout_s=1.0", "training.iterations=3"},
                                         registry_, SpecKind::kTraining);
  const TrainingOptions longer_options = ParseTrainingOptions(longer);
  run.task_count = 2;
  for (int t = 0; t < 2; ++t) {
    run.task_index = t;
    EvaluateShard(longer, longer_options, registry_, run);
  }
  fs::rename(run.shard_dir / "iteration_2.task_1_of_2.json", run.shard_dir / "iteration_2.task_0_of_2.json");
  try {
    GatherShards(longer, longer_options, registry_, run);
    FAIL() << "gathered a shard under the wrong name";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("iteration_2.task_0_of_2.json: /task_index: expected 0, found 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tracer::learning

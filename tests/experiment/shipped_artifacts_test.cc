// The artifacts the main job depends on are consistent with the specs that
// made them: training contexts disjoint from the held-out ones,
// the shipped policy trained from the shipped training spec, and the Fixed
// command computed from the shipped policy. A stale file fails here rather
// than silently changing Table I.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/sha256.h"
#include "core/experiment/spec.h"
#include "core/plugin/registry.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
const fs::path kExperiments = fs::path(TRACER_SOURCE_DIR) / "experiments";

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

class ShippedArtifactsTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

// The Table I policy's three Perlin splits: training (train_hl.json),
// validation, where its objective and iteration count were chosen
// (table1_validation.json), and the held-out contexts of Table I
// (table1.json) share no terrain; validation runs Table I's conditions.
TEST_F(ShippedArtifactsTest, TableOneSplitsAreDisjointAndValidationRunsItsConditions) {
  const ExperimentSpec train = LoadSpec(kExperiments / "train_hl.json", {}, registry_, SpecKind::kTraining);
  const ExperimentSpec validation = LoadSpec(kExperiments / "table1_validation.json", {}, registry_);
  const ExperimentSpec table1 = LoadSpec(kExperiments / "table1.json", {}, registry_);
  ASSERT_EQ(table1.contexts.size(), 9u);
  ASSERT_EQ(validation.contexts.size(), 9u);
  ASSERT_GE(train.contexts.size(), 1u);
  std::map<std::uint64_t, std::string> seen;  // terrain seed → split
  for (const auto& [split, spec] : {std::pair<std::string, const ExperimentSpec*>{"train_hl", &train},
                                    {"table1_validation", &validation},
                                    {"table1", &table1}}) {
    for (const ContextSpec& c : spec->contexts) {
      EXPECT_EQ(c.terrain.terrain.type, "perlin") << split << " " << c.name;
      const auto seed = static_cast<std::uint64_t>(c.terrain.terrain.seed);
      const auto [it, fresh] = seen.emplace(seed, split);
      EXPECT_TRUE(fresh) << split << " " << c.name << " shares terrain seed " << seed << " with " << it->second;
    }
  }
  ASSERT_EQ(validation.conditions.size(), table1.conditions.size());
  for (std::size_t i = 0; i < table1.conditions.size(); ++i) {
    EXPECT_EQ(validation.conditions[i].json, table1.conditions[i].json) << "condition " << i;
  }
  EXPECT_EQ(validation.effective.at("repeats"), table1.effective.at("repeats"));
  EXPECT_EQ(validation.effective.at("task"), table1.effective.at("task"));
  EXPECT_NE(validation.effective.at("seed"), table1.effective.at("seed"));
}

// `./run.sh table1-retrain` (tracer train experiments/train_hl.json) wrote the
// shipped policy from the committed spec, whose objective and iterations are
// the validation choice (docs/study_protocol.md).
TEST_F(ShippedArtifactsTest, ShippedPolicyWasTrainedFromTheShippedSpec) {
  const ExperimentSpec train = LoadSpec(kExperiments / "train_hl.json", {}, registry_, SpecKind::kTraining);
  const nlohmann::json policy = ReadJson(kExperiments / "policies/go2_hl.json");
  const nlohmann::json& meta = policy.at("metadata");
  EXPECT_EQ(meta.at("training_spec_hash"), train.hash)
      << "experiments/policies/go2_hl.json was trained from another version of experiments/train_hl.json: "
         "retrain (./run.sh table1-retrain) or restore the spec";
  EXPECT_EQ(meta.at("iterations_done"), train.effective.at("training").at("iterations"));
  EXPECT_EQ(meta.at("training_contexts"), train.contexts.size());
}

TEST_F(ShippedArtifactsTest, FixedCommandWasComputedFromTheShippedPolicy) {
  const nlohmann::json fixed = ReadJson(kExperiments / "policies/fixed_command.json");
  EXPECT_EQ(fixed.at("provenance").at("policy_sha256"), Sha256FileHex(kExperiments / "policies/go2_hl.json"))
      << "experiments/policies/fixed_command.json belongs to another policy: rerun tracer baseline fixed";
  EXPECT_EQ(fixed.at("provenance").at("failed_episodes"), 0);
}

// The heterogeneous study's policy (docs/training.md, "The heterogeneous
// policy"): trained from experiments/hetero/train.json as committed, with
// gait authority and the z of the shipped Interaction model; its Fixed
// command derived from it; the validation and test splits run them.
TEST_F(ShippedArtifactsTest, HeterogeneousPolicyWasTrainedFromItsSpecWithGaitAndZ) {
  const fs::path hetero = kExperiments / "hetero";
  const ExperimentSpec train = LoadSpec(hetero / "train.json", {}, registry_, SpecKind::kTraining);
  const fs::path policy_file = kExperiments / "policies/go2_hetero.json";
  const nlohmann::json policy = ReadJson(policy_file);
  const nlohmann::json& meta = policy.at("metadata");
  EXPECT_EQ(meta.at("training_spec_hash"), train.hash)
      << "experiments/policies/go2_hetero.json was trained from another version of experiments/hetero/train.json";
  EXPECT_EQ(meta.at("iterations_done"), train.effective.at("training").at("iterations"));
  EXPECT_EQ(policy.at("action_bounds").at("components"),
            nlohmann::json({"v_x_mps", "omega_z_radps", "body_height_m", "swing_height_m", "gait_period_s",
                            "duty_factor"}));
  EXPECT_EQ(policy.at("interaction").at("model_sha256"),
            Sha256FileHex(kExperiments / "interaction/models/go2_interaction.json"));

  const nlohmann::json fixed = ReadJson(kExperiments / "policies/go2_hetero_fixed.json");
  EXPECT_EQ(fixed.at("provenance").at("policy_sha256"), Sha256FileHex(policy_file));
  EXPECT_EQ(fixed.at("provenance").at("failed_episodes"), 0);
  for (const char* k : {"swing_height_m", "gait_period_s", "duty_factor"}) EXPECT_TRUE(fixed.contains(k)) << k;

  for (const char* split : {"validation.json", "test.json"}) {
    const ExperimentSpec spec = LoadSpec(hetero / split, {}, registry_);
    for (const ConditionSpec& c : spec.conditions) {
      const std::string file = c.strategy.params.value("file", "");
      EXPECT_EQ(file, c.name == "fixed" ? "../policies/go2_hetero_fixed.json" : "../policies/go2_hetero.json")
          << split << " condition " << c.name;
    }
  }
}

// The ablations of the Strategy study (docs/training.md, "Ablations"): the
// training spec with the overrides `./run.sh strategy` gives each, trained to
// the same 60 iterations, each with its own Fixed command.
TEST_F(ShippedArtifactsTest, AblationPoliciesWereTrainedFromTheSpecWithTheirOverrides) {
  struct Ablation {
    const char* name;
    std::vector<std::string> overrides;
    std::size_t components;
    bool reads_z;
  };
  const std::vector<Ablation> ablations = {
      {"go2_hetero_no_z",
       {"interaction={\"plugin\":\"none\"}", "training.output=../policies/ablations/go2_hetero_no_z.json"},
       6,
       false},
      {"go2_hetero_3d_z", {"training.action=paper", "training.output=../policies/ablations/go2_hetero_3d_z.json"}, 3,
       true}};
  for (const Ablation& a : ablations) {
    std::vector<std::string> overrides = a.overrides;
    overrides.push_back("training.iterations=60");
    const ExperimentSpec train = LoadSpec(kExperiments / "hetero/train.json", overrides, registry_, SpecKind::kTraining);
    const fs::path file = kExperiments / "policies/ablations" / (std::string(a.name) + ".json");
    const nlohmann::json policy = ReadJson(file);
    EXPECT_EQ(policy.at("metadata").at("training_spec_hash"), train.hash) << a.name;
    EXPECT_EQ(policy.at("metadata").at("iterations_done"), 60) << a.name;
    EXPECT_EQ(policy.at("action_bounds").at("components").size(), a.components) << a.name;
    EXPECT_EQ(policy.contains("interaction"), a.reads_z) << a.name;
    const nlohmann::json fixed = ReadJson(kExperiments / "policies/ablations" / (std::string(a.name) + "_fixed.json"));
    EXPECT_EQ(fixed.at("provenance").at("policy_sha256"), Sha256FileHex(file)) << a.name;
  }
}

// The widened benchmark's Strategy (docs/training.md, "The residual
// Strategy"): a residual policy around the shipped best steered command,
// trained by `./run.sh wide` from experiments/hetero/wide/train.json (the
// seed and stage chosen on validation), reading the shipped Interaction
// model's z; its Fixed command derived from it; the splits run these files.
TEST_F(ShippedArtifactsTest, WidenedBenchmarkPolicyActsAroundTheShippedSteeredCommand) {
  const fs::path policy_file = kExperiments / "policies/go2_wide.json";
  const nlohmann::json policy = ReadJson(policy_file);
  const nlohmann::json& meta = policy.at("metadata");
  EXPECT_EQ(meta.at("training_spec"), "experiments/hetero/wide/train.json");
  const nlohmann::json steered = ReadJson(kExperiments / "policies/go2_wide_steered.json");
  EXPECT_EQ(meta.at("residual_nominal").at("sha256"), Sha256FileHex(kExperiments / "policies/go2_wide_steered.json"));
  const nlohmann::json& residual = policy.at("action_bounds").at("residual");
  EXPECT_EQ(residual.at("nominal"),
            nlohmann::json({steered.at("v_x_mps"), 0.0, steered.at("body_height_m"), steered.at("swing_height_m"),
                            steered.at("gait_period_s"), steered.at("duty_factor")}));
  EXPECT_EQ(policy.at("interaction").at("model_sha256"),
            Sha256FileHex(kExperiments / "interaction/models/go2_interaction.json"));
  const int iterations = meta.at("iterations_done");
  EXPECT_TRUE(iterations == 30 || iterations == 60) << "a stage of ./run.sh wide";
  const nlohmann::json fixed = ReadJson(kExperiments / "policies/go2_wide_fixed.json");
  EXPECT_EQ(fixed.at("provenance").at("policy_sha256"), Sha256FileHex(policy_file));
  for (const char* split : {"validation.json", "test.json"}) {
    const ExperimentSpec spec = LoadSpec(kExperiments / "hetero/wide" / split, {}, registry_);
    for (const ConditionSpec& c : spec.conditions) {
      const std::string file = c.strategy.params.value("file", "");
      const std::string want = c.name == "steered_best"                        ? "../../policies/go2_wide_steered.json"
                               : c.name == "fixed" || c.name == "steered_fixed" ? "../../policies/go2_wide_fixed.json"
                                                                                : "../../policies/go2_wide.json";
      EXPECT_EQ(file, want) << split << " condition " << c.name;
    }
  }
}

TEST_F(ShippedArtifactsTest, HeterogeneousPolicyRefusesToRunWithoutItsInteractionModel) {
  try {
    LoadSpec(kExperiments / "hetero/test.json", {"condition_defaults.interaction={\"plugin\": \"none\"}"},
             registry_);
    FAIL() << "a policy trained with z ran without its Interaction model";
  } catch (const ValidationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/conditions/1/strategy"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot run with this condition's Interaction layer"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tracer

// Mechanics of `tracer train` on a tiny spec with the joint_pd Execution:
// curve rows, checkpoint + resume, provenance in the policy file, and common
// random numbers (a policy that cannot affect the robot gets R+ == R-).
#include "core/learning/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  EXPECT_EQ(p.metadata().at("algorithm"), "ARS V2-t");
  EXPECT_TRUE(p.metadata().contains("training_spec_hash"));
  EXPECT_TRUE(p.metadata().contains("git_commit"));
  EXPECT_TRUE(p.metadata().contains("training_wall_time_s"));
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

}  // namespace
}  // namespace tracer::learning

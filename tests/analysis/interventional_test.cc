// The interventional diagnosis on cases whose failing layer is known: one
// injected fault per layer (plugins/*/fault_*) on the Motion preference of
// the widened benchmark's residual Strategy, one rough context, a short task
// (tests/fixtures/specs/diagnose_faults.json). Each case must be lost, and
// attributed to the layer its fault is in; the healthy Motion condition
// keeps its preference. Plus what a bad input gets.
#include "analysis/diagnose/interventional.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;
const fs::path kSpec = fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/diagnose_faults.json";

class InterventionalDiagnosisTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tracer_interventional_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    PluginRegistry registry;
    RunOptions o;
    o.db = dir_ / "study.sqlite";
    o.jobs = 2;
    RunSweep(LoadSpec(kSpec, {}, registry), registry, o);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  InterventionOptions Options(const std::string& out) const {
    InterventionOptions o;
    o.db = dir_ / "study.sqlite";
    o.out_db = dir_ / out;
    o.jobs = 2;
    return o;
  }

  static fs::path dir_;
  PluginRegistry registry_;
};
fs::path InterventionalDiagnosisTest::dir_;

TEST_F(InterventionalDiagnosisTest, EachInjectedFaultIsAttributedToItsLayer) {
  const InterventionalDiagnosis d = RunInterventionalDiagnosis(Options("cf.sqlite"), registry_);
  std::map<std::string, std::string> attributed;
  for (const InterventionCase& c : d.cases) attributed[c.condition] = c.interface;
  EXPECT_EQ(attributed, (std::map<std::string, std::string>{{"motion.fault_objective", "objective"},
                                                           {"motion.fault_interaction", "interaction"},
                                                           {"motion.fault_strategy", "strategy"},
                                                           {"motion.fault_execution", "execution"}}))
      << RenderInterventionMarkdown(d);
  EXPECT_EQ(d.examined, 5);
  EXPECT_EQ(d.preserved, 1) << "the healthy Motion condition keeps its preference";
  // Every swap's outcome is shown, with the counterfactual episodes behind it.
  for (const InterventionCase& c : d.cases) {
    ASSERT_EQ(c.swaps.size(), 4u);
    EXPECT_EQ(c.episode_ids.size(), 1u);
    EXPECT_EQ(c.balanced_episode_ids.size(), 1u);
    for (const Swap& s : c.swaps)
      for (const SwapCandidate& k : s.candidates) EXPECT_EQ(k.episode_ids.size(), 1u) << k.condition;
  }
  // 45 counterfactuals of the four cases, and Balanced under the reference
  // Execution (the execution swap's yardstick).
  EXPECT_EQ(d.episodes_planned, 46);
  EXPECT_EQ(d.episodes_run, 46);
  // The strategy fault ignores β: under the reference Execution it commands
  // what Balanced does there, so that swap must not count as recovering.
  const InterventionCase& strategy_fault =
      *std::find_if(d.cases.begin(), d.cases.end(), [](const auto& c) { return c.condition == "motion.fault_strategy"; });
  EXPECT_EQ(strategy_fault.swaps[3].judged_against, "Balanced under the reference Execution");
  EXPECT_EQ(strategy_fault.swaps[3].reference_episode_ids.size(), 1u);
  EXPECT_FALSE(strategy_fault.swaps[3].recovered);
  // The injected-fault validation: each fault lost the preference the
  // healthy Motion condition kept, and is attributed to its own layer.
  ASSERT_EQ(d.faults.size(), 4u);
  for (const FaultCase& f : d.faults) {
    EXPECT_EQ(f.status, "lost") << f.condition;
    EXPECT_EQ(f.attributed, f.injected) << f.condition;
  }
  EXPECT_NE(RenderInterventionMarkdown(d).find("| strategy | 0 | 0 | 1 | 0 | 0 | 0 | 1/1 (100 %) |"), std::string::npos)
      << RenderInterventionMarkdown(d);

  // The objective swap's β = η candidate of the objective fault runs what
  // the healthy Motion condition runs (anchor β_M there, identity with η_M
  // here): the same episode as stored, bit for bit.
  const InterventionCase& objective_fault =
      *std::find_if(d.cases.begin(), d.cases.end(), [](const auto& c) { return c.condition == "motion.fault_objective"; });
  const SwapCandidate& beta_eta = objective_fault.swaps[0].candidates[0];
  ASSERT_EQ(beta_eta.description, "β = (0.70, 0.15, 0.15)");
  const auto energy_of = [](const fs::path& db, const std::string& where) {
    auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
    return std::get<double>(store->Query("SELECT energy_J FROM v_episode WHERE " + where).rows.at(0).at(0));
  };
  EXPECT_EQ(energy_of(dir_ / "cf.sqlite", "episode_id = " + std::to_string(beta_eta.episode_ids.at(0))),
            energy_of(dir_ / "study.sqlite", "condition = 'motion'"));
  // Its β = β_bal candidate rebuilds Balanced (the Strategy, Interaction
  // and Execution are healthy): Ω is 1 to the last digits of β, a tie,
  // which recovers nothing.
  const SwapCandidate& beta_bal = objective_fault.swaps[0].candidates[1];
  ASSERT_EQ(beta_bal.description, "β = (0.33, 0.33, 0.33)");
  EXPECT_NEAR(beta_bal.omega, 1.0, kOmegaTie);
  EXPECT_FALSE(beta_bal.recovered);
  EXPECT_FALSE(BeatsBalanced(true, 1.0 - 1e-12));
  EXPECT_TRUE(BeatsBalanced(true, 0.999));
  EXPECT_FALSE(BeatsBalanced(false, 0.5));

  const nlohmann::json j = nlohmann::json::parse(RenderInterventionJson(d));
  ASSERT_EQ(j.size(), 4u);
  for (const auto& e : j) {
    EXPECT_TRUE(e.contains("evidence")) << e.dump();
    EXPECT_EQ(e["swaps"].size(), 4u);
  }

  // A rerun finds every counterfactual stored and attributes the same.
  const InterventionalDiagnosis again = RunInterventionalDiagnosis(Options("cf.sqlite"), registry_);
  EXPECT_EQ(again.episodes_run, 0);
  EXPECT_EQ(RenderInterventionJson(again), RenderInterventionJson(d));
}

TEST_F(InterventionalDiagnosisTest, ADryRunCountsTheEpisodesAndWritesNothing) {
  InterventionOptions o = Options("dry.sqlite");
  o.dry_run = true;
  const InterventionalDiagnosis d = RunInterventionalDiagnosis(o, registry_);
  EXPECT_EQ(d.episodes_planned, 46);
  EXPECT_EQ(d.episodes_run, 0);
  EXPECT_FALSE(fs::exists(o.out_db));
  o = Options("one.sqlite");
  o.dry_run = true;
  o.conditions = {"motion.fault_strategy"};
  // β = η is β_M: four objective candidates, no interaction swap (it runs the
  // reference), six steered commands, one Execution.
  // and Balanced once under the reference Execution.
  EXPECT_EQ(RunInterventionalDiagnosis(o, registry_).episodes_planned, 4 + 0 + 6 + 1 + 1);
}

TEST_F(InterventionalDiagnosisTest, BadInputIsRefusedAndNothingIsWritten) {
  const auto refused = [&](InterventionOptions o, const std::string& says) {
    try {
      RunInterventionalDiagnosis(o, registry_);
      ADD_FAILURE() << "accepted; expected: " << says;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out_db)) << o.out_db;
  };
  InterventionOptions o = Options("bad.sqlite");
  o.conditions = {"nope"};
  refused(o, "no condition 'nope'");
  // A spec that is not the run's.
  const fs::path moved = dir_ / "moved.json";
  nlohmann::json spec = nlohmann::json::parse(std::ifstream(kSpec));
  spec["task"]["timeout_s"] = 11.0;
  std::string text = spec.dump(2);  // the same files, named from its folder
  for (std::size_t at; (at = text.find("../../../")) != std::string::npos;)
    text.replace(at, 9, std::string(TRACER_SOURCE_DIR) + "/");
  std::ofstream(moved) << text;
  o = Options("bad.sqlite");
  o.spec = moved;
  refused(o, "is not the one experiment 'diagnose_faults' ran");
  // A study without a Balanced-role condition.
  PluginRegistry registry;
  RunOptions ro;
  ro.db = dir_ / "no_balanced.sqlite";
  ro.jobs = 2;
  ro.conditions = {"motion"};
  RunSweep(LoadSpec(kSpec, {"conditions.0.role=\"fixed\""}, registry), registry, ro);
  o = Options("bad.sqlite");
  o.db = ro.db;
  refused(o, "has no condition with role 'balanced'");
}

}  // namespace
}  // namespace tracer::analysis

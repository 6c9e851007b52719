// The diagnosis of lost preferences (analysis/diagnose.h) on a database
// built by hand: one context per rule where exactly that rule holds, and
// contexts where none does, so each rule is seen to fire and not to fire.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "analysis/diagnose/diagnose.h"
#include "analysis/diagnose/rule_thresholds.h"
#include "core/calibration/outcome.h"
#include "core/common/error.h"
#include "synthetic_db.h"

namespace tracer::analysis {
namespace {

using testing::AddExperiment;
using testing::FlatContext;
using testing::TestDir;

// What one cell's episode shows.
struct Cell {
  EpisodeOutcome outcome = EpisodeOutcome::kGoal;
  double time_s = 10.0, attitude = 0.02, energy = 100.0;
  std::array<double, 3> beta{1.0 / 3, 1.0 / 3, 1.0 / 3};
  double v_x = 0.3, realised_v_x = 0.3;
  std::optional<double> response_error = 0.2;
  int not_converged = 0;  // of 10 solves
  bool layer_failed = false;  // stored failed before its first decision
};

void Write(ResultStore& store, const ExperimentIds& ids, const std::string& condition, const std::string& context,
           const Cell& c) {
  EpisodeRecord r;
  r.experiment_id = ids.experiment_id;
  r.condition_id = ids.condition_id.at(condition);
  r.context_id = ids.context_id.at(context);
  r.result.outcome = c.outcome;
  r.result.success = c.outcome == EpisodeOutcome::kGoal;
  r.result.completion_time_s = c.time_s;
  r.result.attitude_rms_rad = c.attitude;
  r.result.roll_rms_rad = r.result.pitch_rms_rad = c.attitude / std::sqrt(2.0);
  r.result.energy_J = c.energy;
  if (c.layer_failed) {
    r.Fail(EpisodeStatus::kFailed, "strategy layer: configure: test");
    store.WriteEpisode(r);
    return;
  }
  for (int s = 0; s < 4; ++s) {
    DecisionRecord d;
    d.step = s;
    d.t_s = 0.2 * s;
    d.beta = c.beta;
    d.theta.v_x_mps = c.v_x;
    d.theta.omega_z_radps = 0.0;
    d.theta.body_height_m = 0.28;
    d.response.values[0] = c.realised_v_x;
    d.response_error = c.response_error;
    r.decisions.push_back(d);
  }
  for (int k = 0; k < 10; ++k) {
    SolveRecord s;
    s.t_s = 0.02 * k;
    s.converged = k >= c.not_converged;
    s.iterations = 5;
    r.solves.push_back(s);
  }
  store.WriteEpisode(r);
}

const std::array<double, 3> kMotionBeta{0.7, 0.15, 0.15};

// Contexts and what `motion` does in each (Balanced is the default Cell
// everywhere but in "no_reference").
std::map<std::string, Cell> MotionCells() {
  std::map<std::string, Cell> m;
  auto moved = [] {
    Cell c;
    c.beta = kMotionBeta;
    c.time_s = 12.0;  // slower than Balanced: Motion's preference is lost
    c.v_x = 0.4;
    c.realised_v_x = 0.39;
    return c;
  };
  m["preserved"] = moved();
  m["preserved"].time_s = 8.0;
  m["fell"] = moved();
  m["fell"].outcome = EpisodeOutcome::kFall;
  m["solver"] = moved();
  m["solver"].not_converged = 2;  // 20 % of the solves
  m["still"] = moved();
  m["still"].v_x = 0.3;  // Θ as Balanced's
  m["still"].realised_v_x = 0.3;
  m["bound"] = moved();
  m["bound"].v_x = 0.5;  // v_x's upper bound
  m["bound"].realised_v_x = 0.5;
  m["tracking"] = moved();
  m["tracking"].realised_v_x = 0.2;  // 0.2 m/s short of the command
  m["interaction"] = moved();
  m["interaction"].response_error = 3.5;  // above the 3.0 threshold
  m["objective"] = moved();  // every layer did its part
  m["objective_no_predictor"] = moved();
  m["objective_no_predictor"].response_error.reset();
  m["no_reference"] = moved();
  m["layer_failed"] = moved();
  m["layer_failed"].layer_failed = true;
  return m;
}

Diagnosis Diagnose(const std::filesystem::path& db) {
  auto store = ResultStore::Open(db, ResultStore::Access::kReadWrite);
  const std::map<std::string, Cell> cells = MotionCells();
  std::vector<ContextRecord> contexts;
  for (const auto& [name, c] : cells) contexts.push_back(FlatContext(name));
  const ExperimentIds ids = AddExperiment(*store, "diag", "d", {"balanced", "motion"}, contexts);
  for (const auto& [name, c] : cells) {
    Cell bal;
    if (name == "no_reference") bal.outcome = EpisodeOutcome::kTimeout;
    Write(*store, ids, "balanced", name, bal);
    Write(*store, ids, "motion", name, c);
  }
  return ComputeDiagnosis(*store, LoadStudy(*store, SelectExperiment(*store, {})));
}

TEST(DiagnoseTest, EachRuleFiresOnItsContextAndNowhereElse) {
  const Diagnosis d = Diagnose(TestDir("diagnose") / "d.sqlite");
  std::map<std::string, std::string> got;
  for (const DiagnosisEntry& e : d.entries) {
    EXPECT_EQ(e.objective, "motion");
    got[e.context] = e.interface;
  }
  const std::map<std::string, std::string> want = {
      {"fell", "execution"},     {"solver", "execution"},          {"still", "strategy"},
      {"bound", "strategy"},     {"tracking", "execution"},        {"interaction", "interaction"},
      {"objective", "objective"}, {"objective_no_predictor", "objective"}};
  EXPECT_EQ(got, want);
  EXPECT_EQ(d.examined, 9);  // every context but no_reference and layer_failed
  EXPECT_EQ(d.preserved, 1);
  ASSERT_EQ(d.skipped.size(), 2u);
  EXPECT_NE(d.skipped[0].find("motion on layer_failed: no completed episode"), std::string::npos) << d.skipped[0];
  EXPECT_NE(d.skipped[1].find("no_reference"), std::string::npos) << d.skipped[1];
}

TEST(DiagnoseTest, EvidenceCarriesTheFiguresTheRulesRead) {
  const Diagnosis d = Diagnose(TestDir("diagnose") / "d.sqlite");
  std::map<std::string, DiagnosisEvidence> e;
  for (const DiagnosisEntry& x : d.entries) e[x.context] = x.evidence;
  // τ is the corner of motion's largest β component: Ω_τ = time / time_bal.
  EXPECT_EQ(e["objective"].target, (std::array<double, 3>{1, 0, 0}));
  EXPECT_NEAR(e["objective"].omega, 1.2, 1e-12);
  EXPECT_NEAR(e["objective"].theta_shift, 0.1 / 0.5 / std::sqrt(3.0), 1e-12);  // v_x moved 0.1 of its 0.5 range
  EXPECT_NEAR(e["tracking"].tracking_error_mps, 0.2, 1e-12);
  EXPECT_NEAR(e["solver"].solver_failure_share, 0.2, 1e-12);
  EXPECT_NEAR(e["bound"].at_bound_share, 1.0, 1e-12);
  EXPECT_NEAR(e["still"].theta_shift, 0.0, 1e-12);
  EXPECT_NEAR(*e["interaction"].response_error, 3.5, 1e-12);
  EXPECT_FALSE(e["objective_no_predictor"].response_error.has_value());
  EXPECT_FALSE(e["fell"].normalised.has_value());
  EXPECT_NEAR(e["fell"].omega, calibration::kFailedComponent, 1e-12);
}

TEST(DiagnoseTest, JsonListsEntriesWithContextObjectiveInterfaceAndEvidence) {
  const Diagnosis d = Diagnose(TestDir("diagnose") / "d.sqlite");
  const nlohmann::json j = nlohmann::json::parse(RenderDiagnosisJson(d));
  ASSERT_EQ(j["entries"].size(), d.entries.size());
  for (const auto& e : j["entries"]) {
    EXPECT_TRUE(e["context"].is_string());
    EXPECT_EQ(e["objective"], "motion");
    EXPECT_TRUE(e["interface"] == "objective" || e["interface"] == "interaction" || e["interface"] == "strategy" ||
                e["interface"] == "execution");
    EXPECT_TRUE(e["evidence"].contains("theta_shift"));
    EXPECT_TRUE(e["evidence"].contains("tracking_error_mps"));
  }
  const std::string md = RenderDiagnosisMarkdown(d);
  EXPECT_NE(md.find("| objective | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| execution | 3 |"), std::string::npos) << md;
}

TEST(DiagnoseTest, AStudyWithoutBalancedIsRefused) {
  auto store = ResultStore::Open(TestDir("diagnose") / "d.sqlite", ResultStore::Access::kReadWrite);
  const ExperimentIds ids = AddExperiment(*store, "nobal", "n", {"motion"}, {FlatContext("a")});
  Cell c;
  c.beta = kMotionBeta;
  Write(*store, ids, "motion", "a", c);
  try {
    ComputeDiagnosis(*store, LoadStudy(*store, SelectExperiment(*store, {})));
    FAIL() << "no Balanced condition accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'balanced'"), std::string::npos) << e.what();
  }
}

// The rule list's thresholds judged on labelled cases: two entries whose
// layer is known, one an Objective fault whose Θ moved a little (shift 0.02)
// with a response error of 0.7, one a β-ignoring Strategy (shift 0.001).
// The first thresholds (Θ shift 0.05, set from test-split figures) call
// both "strategy"; the grid's best must separate them: a shift threshold
// in (0.001, 0.02] and a response threshold above 0.7.
TEST(RuleThresholdsTest, TheGridsBestSeparatesCasesTheShippedThresholdsConfuse) {
  Diagnosis d;
  DiagnosisEvidence objective_fault, strategy_fault;
  objective_fault.theta_shift = 0.02;
  objective_fault.response_error = 0.7;
  strategy_fault.theta_shift = 0.001;
  strategy_fault.response_error = 0.7;
  d.entries = {{"c1", "motion.fault_objective", "", "", objective_fault},
               {"c1", "motion.fault_strategy", "", "", strategy_fault}};
  const std::vector<LabelledCase> cases = {{"motion.fault_objective", "c1", "objective"},
                                           {"motion.fault_strategy", "c1", "strategy"},
                                           {"motion.fault_execution", "c1", "execution"}};
  const DiagnosisThresholds first{0.05, 0.05, 0.5, 0.10, 0.5};
  const RuleListScore before = ScoreRuleList(d, cases, first);
  EXPECT_EQ(before.correct, 1);
  EXPECT_EQ(before.confusion.at("objective").at("strategy"), 1);
  EXPECT_EQ(before.confusion.at("execution").at("not listed"), 1) << "a case the rule list keeps is not listed";
  const std::vector<RuleListScore> all = ChooseRuleThresholds(d, cases);
  ASSERT_FALSE(all.empty());
  const RuleListScore& best = all.front();
  EXPECT_EQ(best.correct, 2);
  EXPECT_GT(best.thresholds.theta_shift, 0.001);
  EXPECT_LE(best.thresholds.theta_shift, 0.02);
  EXPECT_GT(best.thresholds.response_error, 0.7);
  // Ties are broken towards the shipped thresholds (which separate these
  // two): none changes.
  const DiagnosisThresholds shipped_t;
  EXPECT_EQ(best.thresholds.solver_failure_share, shipped_t.solver_failure_share);
  EXPECT_EQ(best.thresholds.at_bound_share, shipped_t.at_bound_share);
  EXPECT_EQ(best.thresholds.tracking_error_mps, shipped_t.tracking_error_mps);
  EXPECT_EQ(best.thresholds.theta_shift, shipped_t.theta_shift);
  EXPECT_EQ(best.thresholds.response_error, shipped_t.response_error);
}

TEST(RuleThresholdsTest, ALabelFileThatIsNoFaultDiagnosisIsRefusedNamingIt) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / ("labels_" + std::to_string(::getpid()));
  std::ofstream(f) << R"({"entries": []})";
  EXPECT_THROW(ReadLabelledCases(f), InputError);
  std::ofstream(f) << R"([{"condition": "motion", "context": "c1", "interface": "objective"}])";
  try {
    ReadLabelledCases(f);
    ADD_FAILURE() << "a diagnosis without injected faults was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("injected_status"), std::string::npos) << e.what();
  }
  std::ofstream(f) << R"([{"condition": "m", "context": "c", "injected": "wheels", "injected_status": "lost"}])";
  EXPECT_THROW(ReadLabelledCases(f), InputError);
  std::filesystem::remove(f);
}

}  // namespace
}  // namespace tracer::analysis

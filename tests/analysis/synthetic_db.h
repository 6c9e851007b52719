#pragma once
// Result databases built by hand for the analysis tests: experiments with
// chosen names and spec hashes, and episodes whose every stored value is
// given, so each expected count can be worked out on paper.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "analysis/table1/table1.h"
#include "core/store/result_store.h"

namespace tracer::analysis::testing {

/// The five Table I condition names.
inline const std::vector<std::string> kTable1Conditions = {"fixed", "balanced", "motion", "stability", "energy"};

/// A flat context (no height grid) with the given extra JSON members.
inline ContextRecord FlatContext(const std::string& name, const std::string& members = "") {
  return {name, "flat", 0, 1.0, 0.0,
          R"({"name":")" + name + R"(","terrain":{"type":"flat"})" + (members.empty() ? "" : "," + members) + "}"};
}

/// A condition of the anchor/constant kind; named like a Table I
/// condition ("fixed", "balanced", "motion", "stability", "energy"), it
/// carries that role, as the shipped specs' conditions do. Its Strategy's
/// bounds are the 6-D policy's action space (policy::ActionSpace::Gait).
inline ConditionRecord Condition(const std::string& name) {
  ConditionRecord c{name, "anchor", "none", "constant", {1.0 / 3, 1.0 / 3, 1.0 / 3}, "{}", {},
                    R"({"v_x_mps":[0,0.5],"omega_z_radps":[-0.5,0.5],"body_height_m":[0.22,0.32],)"
                    R"("swing_height_m":[0.04,0.16],"gait_period_s":[0.35,0.65],"duty_factor":[0.55,0.75]})", "nmpc"};
  if (name == "fixed" || name == "balanced") c.role = name;
  if (name == "motion" || name == "stability" || name == "energy") c.role = "anchor:" + name;
  return c;
}

/// Inserts an experiment named `name` whose spec hash is `hash_char`
/// repeated (or `hash` when given in full), with those conditions and
/// contexts and a 0.2 s decision interval.
inline ExperimentIds AddExperiment(ResultStore& store, const std::string& name, const std::string& hash,
                                   const std::vector<std::string>& conditions,
                                   const std::vector<ContextRecord>& contexts) {
  ExperimentRecord e;
  e.name = name;
  e.spec_file = name + ".json";
  e.spec_json = "{\"name\":\"" + name + "\",\"hash\":\"" + hash + "\"}";
  e.spec_hash = hash.size() == 64 ? hash : std::string(64, hash.at(0));
  e.overrides_json = "[]";
  e.constants_json = "{}";
  e.tracer_version = "test";
  e.git_commit = "test";
  std::vector<ConditionRecord> conds;
  for (const std::string& k : conditions) conds.push_back(Condition(k));
  return store.InsertExperiment(e, {}, conds, contexts, {{"timing", "dt_decision_s", "0.2", "s", {}}});
}

/// One episode, every stored value chosen.
struct Episode {
  std::string condition, context;
  int repeat = 0;
  EpisodeOutcome outcome = EpisodeOutcome::kGoal;
  EpisodeStatus status = EpisodeStatus::kDone;
  double completion_time_s = 10, roll = 0.01, pitch = 0.01, attitude = 0.014, slip = 0.1, energy = 100;
  double c_m = 0.3, c_s = 0.1, c_e = 0.2, c_posture = 0.05, c_traction = 0.1;
  double v_x = 0.3, omega_z = 0.0, h = 0.28;
  std::optional<double> swing{}, period{}, duty{};  ///< Θ's gait components; unset: a 3-D Strategy
};

/// Writes `ep` with two decisions whose means are its costs and action.
inline void AddEpisode(ResultStore& store, const ExperimentIds& ids, const Episode& ep) {
  EpisodeRecord r;
  r.experiment_id = ids.experiment_id;
  r.condition_id = ids.condition_id.at(ep.condition);
  r.context_id = ids.context_id.at(ep.context);
  r.repeat_index = ep.repeat;
  r.status = ep.status;
  r.result.outcome = ep.outcome;
  r.result.success = ep.outcome == EpisodeOutcome::kGoal;
  r.result.completion_time_s = ep.completion_time_s;
  r.result.roll_rms_rad = ep.roll;
  r.result.pitch_rms_rad = ep.pitch;
  r.result.attitude_rms_rad = ep.attitude;
  r.result.slip_m = ep.slip;
  r.result.energy_J = ep.energy;
  if (ep.outcome == EpisodeOutcome::kFailed) r.result.failure_reason = "test: failed";
  for (int s = 0; s < 2; ++s) {
    DecisionRecord d;
    d.step = s;
    d.t_s = 0.2 * s;
    const double wobble = s == 0 ? 0.01 : -0.01;  // the mean is the value
    d.costs.c_motion = ep.c_m + wobble;
    d.costs.c_stability = ep.c_s;
    d.costs.c_energy = ep.c_e;
    d.costs.c_posture = ep.c_posture;
    d.costs.c_traction = ep.c_traction;
    d.theta.v_x_mps = ep.v_x;
    d.theta.omega_z_radps = ep.omega_z;
    d.theta.body_height_m = ep.h;
    d.theta.swing_height_m = ep.swing;
    d.theta.gait_period_s = ep.period;
    d.theta.duty_factor = ep.duty;
    d.base_x_m = ep.v_x * 0.2 * (s + 1);
    r.decisions.push_back(d);
  }
  store.WriteEpisode(r);
}

/// A fresh folder under the temporary directory, named after the test.
inline std::filesystem::path TestDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    (prefix + "_" + std::to_string(::getpid()) + "_" + info->test_suite_name() +
                                     "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The whole file as text.
inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// How often `needle` occurs in `text`.
inline int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + needle.size())) ++n;
  return n;
}

/// Runs `command` in a shell; returns its exit status and its output
/// (stdout and stderr together).
inline std::pair<int, std::string> Shell(const std::string& command, const std::filesystem::path& log) {
  const int rc = std::system((command + " > " + log.string() + " 2>&1").c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ReadText(log)};
}

/// analysis/table1/sql/table1_counts.sql gives the very counts ComputeTable1 does:
/// the reward side, the physical side and the excluded contexts.
inline void ExpectSqlCountsEqualTable1(ResultStore& store, const ExperimentSelector& selector) {
  const Table1 t = ComputeTable1(store, selector);
  const QueryRows q =
      RunQuery(store, sql::k_table1_counts_sql, {{":experiment_id", SqlValue(std::int64_t{t.experiment_id})}});
  ASSERT_EQ(q.size(), 4u);
  std::size_t i = 0;
  for (const ObjectiveRow& r : t.rows)
    for (const Comparison& c : r.physical) {
      const QueryRows::Row row = q[i++];
      SCOPED_TRACE(r.objective + " " + c.quantity);
      EXPECT_EQ(row.Text("objective"), r.objective);
      EXPECT_EQ(row.Text("outcome"), c.quantity);
      EXPECT_EQ(row.Int("reward_n"), r.reward_side.n_contexts);
      EXPECT_EQ(row.Int("reward_better"), r.reward_side.better);
      EXPECT_EQ(row.Int("reward_ties"), r.reward_side.ties);
      EXPECT_EQ(row.Int("physical_n"), c.n_contexts);
      EXPECT_EQ(row.Int("physical_better"), c.better);
      EXPECT_EQ(row.Int("physical_ties"), c.ties);
      EXPECT_EQ(row.Int("physical_excluded"), c.excluded);
    }
}

}  // namespace tracer::analysis::testing

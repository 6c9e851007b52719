// Table I from a small database built by hand, with known answers, and the
// plain-SQL counts in analysis/table1/sql/table1_counts.sql agreeing with the report.
#include "analysis/table1/table1.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "analysis/pca/pca.h"
#include "analysis/sql_sources.h"
#include "core/store/result_store.h"

#include <nlohmann/json.hpp>
#include "synthetic_db.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;

struct Cell {
  double c_m, c_s, c_e, time, roll, pitch, energy, v_x, h;
};

class Table1Test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_table1_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = dir_ / "t.sqlite";
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadWrite);
    ExperimentRecord e;
    e.name = "synthetic";
    e.spec_file = "x.json";
    e.spec_json = "{}";
    e.spec_hash = std::string(64, 'b');
    e.overrides_json = "[]";
    e.constants_json = "{}";
    std::vector<ConditionRecord> conds;
    for (const char* k : {"fixed", "balanced", "motion", "stability", "energy"})
      conds.push_back(testing::Condition(k));
    std::vector<ContextRecord> ctxs;
    for (int i = 0; i < 3; ++i) ctxs.push_back({"c" + std::to_string(i), "perlin", i, 1.0, 0.0, "{}"});
    const ExperimentIds ids = store->InsertExperiment(e, {}, conds, ctxs, {{"timing", "dt_decision_s", "0.2", "s", {}}});
    // Per context: balanced is the reference; motion is better in C̄_M in all
    // three contexts, faster by 0.5 s in c0, by 0.1 s (a tie) in c1, slower in
    // c2; stability better in C̄_S in c0 only; energy better in C̄_E in c0, c1.
    auto put = [&](const std::string& k, int ctx, const Cell& v) {
      EpisodeRecord ep;
      ep.experiment_id = ids.experiment_id;
      ep.condition_id = ids.condition_id.at(k);
      ep.context_id = ids.context_id.at("c" + std::to_string(ctx));
      ep.result.outcome = EpisodeOutcome::kGoal;
      ep.result.completion_time_s = v.time;
      ep.result.roll_rms_rad = v.roll;
      ep.result.pitch_rms_rad = v.pitch;
      ep.result.energy_J = v.energy;
      for (int s = 0; s < 2; ++s) {
        DecisionRecord d;
        d.step = s;
        // Two decisions whose mean is the cell value.
        const double sign = s == 0 ? 1.0 : -1.0;
        d.costs.c_motion = v.c_m + 0.01 * sign;
        d.costs.c_stability = v.c_s;
        d.costs.c_energy = v.c_e;
        d.theta.v_x_mps = v.v_x;
        d.theta.body_height_m = v.h;
        ep.decisions.push_back(d);
      }
      store->WriteEpisode(ep);
    };
    for (int c = 0; c < 3; ++c) {
      put("balanced", c, {0.30, 0.20, 0.50, 10.0, 0.05, 0.05, 100.0, 0.30, 0.28});
      put("fixed", c, {0.35, 0.20, 0.40, 10.5, 0.05, 0.05, 90.0, 0.30, 0.28});
    }
    put("motion", 0, {0.20, 0.25, 0.60, 9.5, 0.06, 0.04, 110.0, 0.40, 0.30});
    put("motion", 1, {0.25, 0.25, 0.60, 9.9, 0.06, 0.06, 110.0, 0.38, 0.30});
    put("motion", 2, {0.28, 0.25, 0.60, 10.4, 0.06, 0.06, 110.0, 0.36, 0.30});
    put("stability", 0, {0.40, 0.10, 0.50, 11.0, 0.04, 0.04, 95.0, 0.28, 0.26});
    put("stability", 1, {0.40, 0.30, 0.50, 11.0, 0.04, 0.06, 95.0, 0.28, 0.26});
    put("stability", 2, {0.40, 0.20, 0.50, 11.0, 0.04, 0.06, 95.0, 0.28, 0.26});
    put("energy", 0, {0.45, 0.20, 0.30, 12.0, 0.05, 0.05, 80.0, 0.20, 0.25});
    put("energy", 1, {0.45, 0.20, 0.40, 12.0, 0.05, 0.05, 120.0, 0.22, 0.25});
    put("energy", 2, {0.45, 0.20, 0.60, 12.0, 0.05, 0.05, 80.0, 0.24, 0.25});
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, db_;
};

TEST_F(Table1Test, CountsMatchTheConstructedDatabase) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const Table1 t = ComputeTable1(*store, {});
  EXPECT_EQ(t.experiment, "synthetic");
  ASSERT_EQ(t.rows.size(), 3u);
  const ObjectiveRow& m = t.rows[0];
  EXPECT_EQ(m.reward_side.better, 3);
  EXPECT_EQ(m.reward_side.n_contexts, 3);
  EXPECT_NEAR(m.reward_side.p_value, 0.25, 1e-15);  // 3/3 -> 2 * 1/8
  EXPECT_EQ(m.argmin_count, 3);
  ASSERT_EQ(m.physical.size(), 1u);
  EXPECT_EQ(m.physical[0].better, 1);  // c0 faster by 0.5 s
  EXPECT_EQ(m.physical[0].ties, 1);    // c1 faster by 0.1 s < one decision step
  EXPECT_EQ(m.physical[0].worse, 1);
  const ObjectiveRow& s = t.rows[1];
  EXPECT_EQ(s.reward_side.better, 1);
  EXPECT_EQ(s.reward_side.ties, 1);   // c2 equal C̄_S
  EXPECT_EQ(s.argmin_count, 1);
  EXPECT_EQ(s.physical[0].quantity, "pitch_rms_rad");
  EXPECT_EQ(s.physical[0].better, 1);
  EXPECT_EQ(s.physical[1].quantity, "roll_rms_rad");
  EXPECT_EQ(s.physical[1].better, 3);
  const ObjectiveRow& e = t.rows[2];
  EXPECT_EQ(e.reward_side.better, 2);
  EXPECT_EQ(e.physical[0].better, 2);
  EXPECT_EQ(t.balanced_vs_fixed[0].better, 3);  // C̄_M 0.30 < 0.35
  EXPECT_EQ(t.balanced_vs_fixed[2].better, 0);  // C̄_E 0.50 > 0.40
  EXPECT_TRUE(t.missing.empty());
}

// The statistics of a row are those of its per-context differences,
// checked against hand-computed values of the constructed cells: motion's
// C̄_M differences are 0.20 − 0.30, 0.25 − 0.30, 0.28 − 0.30.
TEST_F(Table1Test, EveryComparisonCarriesItsIntervalTestsAndEffectSize) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const Table1 t = ComputeTable1(*store, {});
  const Comparison& m = t.rows[0].reward_side;
  ASSERT_EQ(m.differences.size(), 3u);
  EXPECT_NEAR(m.differences[0], -0.10, 1e-12);
  EXPECT_NEAR(m.differences[1], -0.05, 1e-12);
  EXPECT_NEAR(m.differences[2], -0.02, 1e-12);
  EXPECT_NEAR(m.stats.mean_difference, -0.17 / 3.0, 1e-12);
  // Three negative differences: the exact two-sided signed-rank p is 2/8.
  EXPECT_NEAR(m.stats.wilcoxon_p, 0.25, 1e-12);
  // Cohen's d_z = mean / sd (n − 1): sd = sqrt(0.0032666…/2).
  EXPECT_NEAR(m.stats.effect_size, (-0.17 / 3.0) / std::sqrt((0.04333333333333333 * 0.04333333333333333 +
                                                               0.00666666666666667 * 0.00666666666666667 +
                                                               0.03666666666666667 * 0.03666666666666667) / 2.0),
              1e-9);
  // A bootstrap mean lies between the smallest and the largest difference.
  EXPECT_GE(m.stats.ci95[0], -0.10 - 1e-12);
  EXPECT_LE(m.stats.ci95[1], -0.02 + 1e-12);
  EXPECT_LE(m.stats.ci95[0], m.stats.mean_difference);
  EXPECT_GE(m.stats.ci95[1], m.stats.mean_difference);
  // Holm over the table's ten tests: the smallest p is multiplied by ten.
  std::vector<const Comparison*> all;
  for (const ObjectiveRow& r : t.rows) {
    all.push_back(&r.reward_side);
    for (const Comparison& c : r.physical) all.push_back(&c);
  }
  for (const Comparison& c : t.balanced_vs_fixed) all.push_back(&c);
  ASSERT_EQ(all.size(), 10u);
  const Comparison* smallest = all[0];
  for (const Comparison* c : all) {
    EXPECT_GE(c->stats.holm_p, c->stats.wilcoxon_p);
    if (c->stats.wilcoxon_p < smallest->stats.wilcoxon_p) smallest = c;
  }
  EXPECT_NEAR(smallest->stats.holm_p, std::min(1.0, 10.0 * smallest->stats.wilcoxon_p), 1e-12);
  // Goal rates: every episode reached the goal; 3/3 has the exact lower
  // bound 0.025^(1/3) and no discordant pair.
  ASSERT_EQ(t.goals.size(), 4u);
  for (const GoalComparison& g : t.goals) {
    EXPECT_EQ(g.candidate.goals, 3);
    EXPECT_EQ(g.candidate.episodes, 3);
    EXPECT_NEAR(g.candidate.ci95[0], std::pow(0.025, 1.0 / 3.0), 1e-9);
    EXPECT_EQ(g.candidate.ci95[1], 1.0);
    EXPECT_EQ(g.pairs, 3);
    EXPECT_EQ(g.mcnemar_p, 1.0);
  }
  // The JSON rows hold the keys a reader relies on.
  const nlohmann::json j = nlohmann::json::parse(RenderTable1Json(t));
  for (const char* key : {"mean_difference", "ci95", "sign_p", "wilcoxon_p", "holm_p", "effect_size"})
    EXPECT_TRUE(j["rows"][0]["reward_side"].contains(key)) << key;
  EXPECT_TRUE(j["goals"][0]["candidate"].contains("goal_rate_ci95"));
  EXPECT_TRUE(j["goals"][0].contains("mcnemar_p"));
}

TEST_F(Table1Test, PlainSqlCountsAgreeWithTheReport) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  testing::ExpectSqlCountsEqualTable1(*store, ExperimentSelector::Named("synthetic"));
}

TEST_F(Table1Test, SqlFilesRunInTheSqlite3Shell) {
  if (std::system("command -v sqlite3 >/dev/null 2>&1") != 0) GTEST_SKIP() << "sqlite3 shell not installed";
  const fs::path out = dir_ / "counts.txt";
  const std::string cmd = "sqlite3 -readonly " + db_.string() + " \".param set :experiment_id 1\" \".read " +
                          std::string(TRACER_SOURCE_DIR) + "/analysis/table1/sql/table1_counts.sql\" > " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(),
            "motion|completion_time_s|3|3|0|3|1|1|0\n"
            "stability|pitch_rms_rad|3|1|1|3|1|0|0\n"
            "stability|roll_rms_rad|3|1|1|3|3|0|0\n"
            "energy|energy_J|3|2|0|3|2|0|0\n");
}

TEST_F(Table1Test, PcaDirectionsFollowTheConstructedActions) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const PcaReport p = ComputePca(ComputeTable1(*store, {}));
  EXPECT_EQ(p.n_points, 12);
  EXPECT_NEAR(p.explained_ratio.sum(), 1.0, 1e-12);
  EXPECT_GT(p.pc1(0), 0.0);
  // Motion raises v_x and h, energy lowers both: opposite directions.
  EXPECT_LT(p.cos_m_e, -0.9);
  // Hand-computed: motion direction = mean over contexts of normalised deltas.
  const ActionBounds b;
  const Eigen::Vector3d dm = (NormalizeAction({0.38, 0, 0.30}, b) - NormalizeAction({0.30, 0, 0.28}, b));
  EXPECT_NEAR((p.directions.at("motion") - dm).norm(), 0.0, 1e-12);
}

// Reports find conditions by role: the Table I study run with every
// condition renamed gives the same Table I numbers (two of its contexts).
TEST(Table1RolesTest, RenamingEveryConditionOfTheStudyGivesTheSameTableI) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_roles_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string tracer = std::string(TRACER_BINARY_DIR) + "/bin/tracer";
  const std::string spec = std::string(TRACER_SOURCE_DIR) + "/experiments/table1.json";
  std::string renamed;
  for (int i = 0; i < 5; ++i) renamed += " --set conditions." + std::to_string(i) + ".name=cond_" + std::to_string(i);
  nlohmann::json tables[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path db = dir / (std::to_string(k) + ".sqlite"), out = dir / (std::to_string(k) + ".json");
    const std::string run = tracer + " run " + spec + " --contexts heldout_1,heldout_2 --set repeats=1 -q --db " + db.string() +
                            (k == 1 ? renamed : "") + "; [ $? -le 1 ] && " + tracer +  // 1: the Fixed episodes stored failed
                            " report table1 --format json --db " +
                            db.string() + " > " + out.string();
    ASSERT_EQ(std::system(run.c_str()), 0) << run;
    std::ifstream in(out);
    tables[k] = nlohmann::json::parse(in);
  }
  // Everything but the condition names the numbers are reported under.
  std::function<nlohmann::json(const nlohmann::json&)> numbers = [&](const nlohmann::json& j) {
    if (j.is_array()) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& x : j) out.push_back(numbers(x));
      return out;
    }
    if (!j.is_object()) return j;
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : j.items())
      if (key != "candidate" && key != "reference" && key != "condition") out[key] = numbers(value);
    return out;
  };
  ASSERT_EQ(tables[0]["rows"].size(), 3u);
  EXPECT_EQ(numbers(tables[0]["rows"]), numbers(tables[1]["rows"]));
  EXPECT_EQ(numbers(tables[0]["balanced_vs_fixed"]), numbers(tables[1]["balanced_vs_fixed"]));
  EXPECT_EQ(tables[1]["rows"][0]["physical"][0]["candidate"], "cond_2");  // the anchor:motion condition, by its name
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer::analysis

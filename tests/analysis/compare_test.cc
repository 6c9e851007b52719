// Paired comparisons: the reward side over completed episodes, physical
// outcomes only where every episode of both sides reached the goal (a fall
// never passes for a short completion time), through ComputeComparisons,
// Table I, plain SQL and `tracer report compare`, against counts made by hand.
#include "analysis/compare/compare.h"
#include "analysis/compare/join.h"

#include <gtest/gtest.h>

#include "analysis/common/stats.h"
#include "analysis/table1/table1.h"
#include "core/common/error.h"
#include "synthetic_db.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;
using testing::AddEpisode;
using testing::Episode;

// Balanced reaches the goal everywhere in 10 s. Motion, per context:
//   c0 goal in 9.0 s (faster), C̄_M 0.20 (lower)
//   c1 falls after 4.0 s, C̄_M 0.25: a completed episode, so on the reward
//      side; excluded from every physical comparison (fall)
//   c2 goal in 9.9 s (a tie: < one 0.2 s decision step), C̄_M 0.30 (equal)
//   c3 two repeats, one goal in 11 s and one timeout, C̄_M 0.35: excluded (timeout)
//   c4 failed (a layer raised): on neither side; physical excluded (failed)
// "alt" reaches the goal everywhere: 10.5 s (slower) but 9.5 s in c4, and
// C̄_E 0.10 everywhere (lower than Balanced's 0.20).
class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestDir("tracer_compare");
    db_ = dir_ / "cmp.sqlite";
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadWrite);
    std::vector<std::string> conds = testing::kTable1Conditions;
    conds.push_back("alt");
    std::vector<ContextRecord> ctxs;
    for (int i = 0; i < 5; ++i) ctxs.push_back(Context("c", i));
    const ExperimentIds ids = testing::AddExperiment(*store, "cmp", "d", conds, ctxs);
    for (int i = 0; i < 5; ++i) {
      const std::string c = "c" + std::to_string(i);
      for (const char* k : {"fixed", "balanced", "stability", "energy"}) AddEpisode(*store, ids, {k, c});
      Episode alt{"alt", c};
      alt.completion_time_s = i == 4 ? 9.5 : 10.5;
      alt.c_e = 0.1;
      AddEpisode(*store, ids, alt);
    }
    auto motion = [&](const char* c, EpisodeOutcome o, double t, double c_m, int repeat = 0) {
      Episode e{"motion", c};
      e.outcome = o;
      e.completion_time_s = t;
      e.c_m = c_m;
      e.repeat = repeat;
      e.energy = 90;
      if (o == EpisodeOutcome::kFailed) e.status = EpisodeStatus::kFailed;
      AddEpisode(*store, ids, e);
    };
    motion("c0", EpisodeOutcome::kGoal, 9.0, 0.20);
    motion("c1", EpisodeOutcome::kFall, 4.0, 0.25);
    motion("c2", EpisodeOutcome::kGoal, 9.9, 0.30);
    motion("c3", EpisodeOutcome::kGoal, 11.0, 0.35);
    motion("c3", EpisodeOutcome::kTimeout, 20.0, 0.35, 1);
    motion("c4", EpisodeOutcome::kFailed, 3.0, 0.10);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Context i of a prefix: flat ground with a payload of i kg, so that
  // contexts differ by content.
  static ContextRecord Context(const std::string& prefix, int i) {
    return testing::FlatContext(prefix + std::to_string(i), R"("payload_kg":)" + std::to_string(i));
  }
  Study Load() {
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
    return LoadStudy(*store, SelectExperiment(*store, {}));
  }

  fs::path dir_, db_;
};

TEST_F(CompareTest, AFallOnOneSideExcludesTheContextFromCompletionTimeAndIsCounted) {
  const Comparison c = Compare(Load(), "motion", "balanced", "completion_time_s");
  EXPECT_EQ(c.better, 1);  // c0; the fall in c1 (4 s) is not a faster completion
  EXPECT_EQ(c.ties, 1);    // c2
  EXPECT_EQ(c.worse, 0);
  EXPECT_EQ(c.n_contexts, 2);
  EXPECT_EQ(c.better_contexts, (std::vector<std::string>{"c0"}));
  EXPECT_EQ(c.excluded, 3);
  EXPECT_EQ(c.excluded_fall, 1);
  EXPECT_EQ(c.excluded_timeout, 1);
  EXPECT_EQ(c.excluded_failed, 1);
  EXPECT_EQ(c.excluded_contexts, (std::vector<std::string>{"c1", "c3", "c4"}));
  EXPECT_DOUBLE_EQ(c.p_value, 1.0);
  EXPECT_EQ(ExclusionNote(c), "excluded: 3 contexts (fall 1, timeout 1, failed 1)");
}

TEST_F(CompareTest, RewardSideKeepsEveryCompletedEpisodeWhateverItsOutcome) {
  const Comparison c = Compare(Load(), "motion", "balanced", "cbar_m");
  EXPECT_EQ(c.better, 2);  // c0, and c1 whose episode fell
  EXPECT_EQ(c.ties, 1);    // c2
  EXPECT_EQ(c.worse, 1);   // c3 (both repeats)
  EXPECT_EQ(c.n_contexts, 4);  // c4 has no completed motion episode
  EXPECT_EQ(c.excluded, 0);
  EXPECT_DOUBLE_EQ(c.p_value, SignTestTwoSided(2, 3));
}

TEST_F(CompareTest, AnyConditionsAgainstHandCountedNumbers) {
  const CompareReport r =
      ComputeComparisons(Load(), {{"motion", "alt"}, "balanced", {"cbar_e", "completion_time_s", "energy_J"}});
  ASSERT_EQ(r.rows.size(), 6u);
  struct Want { const char* k; const char* q; int better, worse, ties, n, excluded; double p; };
  const std::vector<Want> want = {
      {"motion", "cbar_e", 0, 0, 4, 4, 0, 1.0},
      {"motion", "completion_time_s", 1, 0, 1, 2, 3, 1.0},
      {"motion", "energy_J", 2, 0, 0, 2, 3, 0.5},  // 90 J < 100 J in c0 and c2
      {"alt", "cbar_e", 5, 0, 0, 5, 0, 0.0625},
      {"alt", "completion_time_s", 1, 4, 0, 5, 0, 0.375},
      {"alt", "energy_J", 0, 0, 5, 5, 0, 1.0}};
  for (std::size_t i = 0; i < want.size(); ++i) {
    const Comparison& c = r.rows[i];
    SCOPED_TRACE(std::string(want[i].k) + " " + want[i].q);
    EXPECT_EQ(c.candidate, want[i].k);
    EXPECT_EQ(c.reference, "balanced");
    EXPECT_EQ(c.quantity, want[i].q);
    EXPECT_EQ(c.better, want[i].better);
    EXPECT_EQ(c.worse, want[i].worse);
    EXPECT_EQ(c.ties, want[i].ties);
    EXPECT_EQ(c.n_contexts, want[i].n);
    EXPECT_EQ(c.excluded, want[i].excluded);
    EXPECT_NEAR(c.p_value, want[i].p, 1e-15);
  }
  // No quantities named: the defaults.
  EXPECT_EQ(ComputeComparisons(Load(), {{"alt"}, "balanced", {}}).rows.size(), kDefaultCompareQuantities.size());
}

TEST_F(CompareTest, UnknownConditionsAndQuantitiesAreRefused) {
  const Study s = Load();
  EXPECT_THROW(ComputeComparisons(s, {{"motoin"}, "balanced", {}}), InputError);
  EXPECT_THROW(ComputeComparisons(s, {{"motion"}, "balanced", {"speed"}}), InputError);
  EXPECT_THROW(ComputeComparisons(s, {{"balanced"}, "balanced", {}}), InputError);
  EXPECT_THROW(ComputeComparisons(s, {{}, "balanced", {}}), InputError);
  try {
    ComputeComparisons(s, {{"motoin"}, "balanced", {}});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(it has: fixed, balanced, motion, stability, energy, alt)"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(CompareTest, TableOneUsesTheSameRulesAndItsSqlCountsAgree) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const Table1 t = ComputeTable1(*store, {});
  const Comparison& time = t.rows[0].physical[0];
  EXPECT_EQ(time.quantity, "completion_time_s");
  EXPECT_EQ(time.better, 1);
  EXPECT_EQ(time.n_contexts, 2);
  EXPECT_EQ(time.excluded, 3);
  EXPECT_EQ(t.rows[0].reward_side.n_contexts, 4);
  EXPECT_NE(RenderTable1Markdown(t).find("1/2 completion time (1 ties) [excluded: 3 contexts (fall 1, timeout 1, "
                                         "failed 1)]"),
            std::string::npos)
      << RenderTable1Markdown(t);
  testing::ExpectSqlCountsEqualTable1(*store, {});
}

TEST_F(CompareTest, CliComparesAnyConditions) {
  const std::string tracer = (fs::path(TRACER_BINARY_DIR) / "bin/tracer").string();
  const auto [rc, out] = testing::Shell(tracer + " report compare --db " + db_.string() +
                                            " --candidates motion,alt --reference balanced --quantities "
                                            "completion_time_s --format csv",
                                        dir_ / "cli.log");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(out,
            "candidate,reference,quantity,better,worse,ties,n_contexts,excluded,excluded_fall,excluded_timeout,"
            "excluded_failed,p_value\n"
            "motion,balanced,completion_time_s,1,0,1,2,3,1,1,1,1\n"
            "alt,balanced,completion_time_s,1,4,0,5,0,0,0,0,0.375\n");
  const auto [rc2, bad] = testing::Shell(
      tracer + " report compare --db " + db_.string() + " --candidates nope --reference balanced", dir_ / "bad.log");
  EXPECT_EQ(rc2, 1) << bad;
  EXPECT_NE(bad.find("no condition named 'nope'"), std::string::npos) << bad;
}

// A second experiment in its own database: the same five contexts by
// content under other names and in another order, plus one of its own, with
// a Balanced that behaves exactly like the first's. Comparing the first's
// conditions with it must give exactly the within-experiment comparison.
class CompareAcrossTest : public CompareTest {
 protected:
  void SetUp() override {
    CompareTest::SetUp();
    other_ = dir_ / "other.sqlite";
    auto store = ResultStore::Open(other_, ResultStore::Access::kReadWrite);
    std::vector<ContextRecord> ctxs;
    for (int i = 4; i >= 0; --i) ctxs.push_back(Context("k", i));
    ctxs.push_back(Context("k", 9));
    const ExperimentIds ids = testing::AddExperiment(*store, "other", "e", {"balanced"}, ctxs);
    for (int i = 0; i < 5; ++i) AddEpisode(*store, ids, {"balanced", "k" + std::to_string(i)});
    AddEpisode(*store, ids, {"balanced", "k9"});
  }
  Study LoadOther() {
    auto store = ResultStore::Open(other_, ResultStore::Access::kReadOnly);
    return LoadStudy(*store, SelectExperiment(*store, {}));
  }
  fs::path other_;
};

TEST_F(CompareAcrossTest, ContextsMatchByContentAndTheComparisonEqualsTheWithinExperimentOne) {
  const JoinedStudy j = JoinStudies(Load(), LoadOther());
  ASSERT_EQ(j.matched.size(), 5u);
  EXPECT_EQ(j.matched[0], std::make_pair(std::string("c0"), std::string("k0")));
  EXPECT_EQ(j.matched[4], std::make_pair(std::string("c4"), std::string("k4")));
  EXPECT_TRUE(j.only_first.empty());
  EXPECT_EQ(j.only_second, std::vector<std::string>{"k9"});
  EXPECT_EQ(j.second_prefix, "other/");
  for (const char* q : {"completion_time_s", "cbar_m", "energy_J"}) {
    const Comparison within = Compare(Load(), "motion", "balanced", q);
    const Comparison across = Compare(j.study, "motion", "other/balanced", q);
    EXPECT_EQ(across.better, within.better) << q;
    EXPECT_EQ(across.worse, within.worse) << q;
    EXPECT_EQ(across.ties, within.ties) << q;
    EXPECT_EQ(across.excluded, within.excluded) << q;
    EXPECT_EQ(across.differences, within.differences) << q;
    EXPECT_EQ(across.stats.ci95, within.stats.ci95) << q;
    EXPECT_EQ(across.stats.wilcoxon_p, within.stats.wilcoxon_p) << q;
  }
  const GoalComparison g = CompareGoals(j.study, "motion", "other/balanced");
  const GoalComparison w = CompareGoals(Load(), "motion", "balanced");
  EXPECT_EQ(g.pairs, w.pairs);
  EXPECT_EQ(g.only_reference, w.only_reference);
  EXPECT_EQ(g.mcnemar_p, w.mcnemar_p);
}

TEST_F(CompareAcrossTest, ExperimentsSharingNoContextOrDecisionRateAreRefused) {
  Study other = LoadOther();
  for (auto& [name, json] : other.context_json) json = R"({"terrain":{"type":"slope","slope_rad":0.1}})";
  try {
    JoinStudies(Load(), other);
    FAIL() << "no shared context was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("share no context by content"), std::string::npos) << e.what();
  }
  Study slower = LoadOther();
  slower.dt_decision_s = 0.25;
  EXPECT_THROW(JoinStudies(Load(), slower), InputError);
}

TEST_F(CompareAcrossTest, CliTakesTheReferenceFromAnotherDatabase) {
  const std::string tracer = (fs::path(TRACER_BINARY_DIR) / "bin/tracer").string();
  const std::string base = tracer + " report compare --db " + db_.string() + " --against-db " + other_.string();
  const auto [rc, out] = testing::Shell(
      base + " --candidates motion,alt --reference balanced --quantities completion_time_s --format csv",
      dir_ / "across.log");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(out,
            "candidate,reference,quantity,better,worse,ties,n_contexts,excluded,excluded_fall,excluded_timeout,"
            "excluded_failed,p_value\n"
            "motion,other/balanced,completion_time_s,1,0,1,2,3,1,1,1,1\n"
            "alt,other/balanced,completion_time_s,1,4,0,5,0,0,0,0,0.375\n");
  const auto [rc_md, md] = testing::Shell(base + " --candidates motion --reference balanced", dir_ / "md.log");
  ASSERT_EQ(rc_md, 0) << md;
  EXPECT_NE(md.find("| c3 | k3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("in 'other' k9"), std::string::npos) << md;
  const auto [rc_bad, bad] =
      testing::Shell(base + " --candidates motion --reference motion", dir_ / "bad.log");
  EXPECT_EQ(rc_bad, 1) << bad;
  EXPECT_NE(bad.find("experiment 'other' (the reference's side) has no condition named 'motion'"), std::string::npos)
      << bad;
}

}  // namespace
}  // namespace tracer::analysis

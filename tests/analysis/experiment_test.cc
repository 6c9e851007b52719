// Selecting the experiment a report is about: by id, by spec hash prefix, by
// a name only when it is unique, and never a selection without a finished
// episode; through the library and through `tracer report`.
#include "analysis/common/experiment.h"

#include <gtest/gtest.h>

#include "analysis/common/cells.h"
#include "analysis/table1/table1.h"
#include "core/common/error.h"
#include "synthetic_db.h"

namespace tracer::analysis {
namespace {

namespace fs = std::filesystem;
using testing::AddEpisode;
using testing::AddExperiment;
using testing::FlatContext;
using testing::kTable1Conditions;

// Two experiments named "walk" (ids 1 and 2, spec hashes aaaa… and ab12…):
// the first with three contexts of episodes, the second with one; a third,
// "empty", whose only episode failed.
class SelectExperimentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestDir("tracer_select");
    db_ = dir_ / "s.sqlite";
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadWrite);
    const std::vector<ContextRecord> ctxs = {FlatContext("c0"), FlatContext("c1"), FlatContext("c2")};
    const ExperimentIds first = AddExperiment(*store, "walk", "a", kTable1Conditions, ctxs);
    const ExperimentIds second = AddExperiment(*store, "walk", "ab12" + std::string(60, '0'), kTable1Conditions, ctxs);
    const ExperimentIds empty = AddExperiment(*store, "empty", "e", kTable1Conditions, ctxs);
    for (const std::string& k : kTable1Conditions) {
      for (const char* c : {"c0", "c1", "c2"}) AddEpisode(*store, first, {k, c});
      AddEpisode(*store, second, {k, "c0"});
    }
    testing::Episode failed{"balanced", "c0"};
    failed.status = EpisodeStatus::kFailed;
    failed.outcome = EpisodeOutcome::kFailed;
    AddEpisode(*store, empty, failed);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string ErrorOf(const ExperimentSelector& s) {
    auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
    try {
      SelectExperiment(*store, s);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  std::pair<int, std::string> Tracer(const std::string& args) {
    const fs::path tracer = fs::path(TRACER_BINARY_DIR) / "bin/tracer";
    return testing::Shell(tracer.string() + " report " + args + " --db " + db_.string(), dir_ / "cli.log");
  }

  fs::path dir_, db_;
};

TEST_F(SelectExperimentTest, SharedNameIsRefusedWithAListingOfBoth) {
  const std::string e = ErrorOf(ExperimentSelector::Named("walk"));
  EXPECT_NE(e.find("2 experiments match the name 'walk'"), std::string::npos) << e;
  EXPECT_NE(e.find("--experiment-id or --spec-hash"), std::string::npos) << e;
  // id, spec hash prefix, created_utc and episodes of each, and not the third.
  EXPECT_NE(e.find("     1  aaaaaaaaaaaa  "), std::string::npos) << e;
  EXPECT_NE(e.find("     2  ab1200000000  "), std::string::npos) << e;
  EXPECT_NE(e.find("15 (15)"), std::string::npos) << e;
  EXPECT_NE(e.find("5 (5)"), std::string::npos) << e;
  EXPECT_NE(e.find("created_utc"), std::string::npos) << e;
  EXPECT_EQ(e.find("empty"), std::string::npos) << e;
}

TEST_F(SelectExperimentTest, IdPicksTheRightOneOfTwoSameNamedExperiments) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const ExperimentSummary two = SelectExperiment(*store, ExperimentSelector::Id(2));
  EXPECT_EQ(two.name, "walk");
  EXPECT_EQ(two.episodes_done, 5);
  const Study s = LoadStudy(*store, two);
  ASSERT_EQ(s.cells.size(), 1u);  // only c0 has episodes in the second
  EXPECT_EQ(s.cells.at("c0").at("motion").n_episodes, 1);
  const Table1 t1 = ComputeTable1(*store, ExperimentSelector::Id(1));
  EXPECT_EQ(t1.rows[0].reward_side.n_contexts, 3);
  const Table1 t2 = ComputeTable1(*store, ExperimentSelector::Id(2));
  EXPECT_EQ(t2.rows[0].reward_side.n_contexts, 1);
  EXPECT_EQ(t2.experiment_id, 2);
}

TEST_F(SelectExperimentTest, SpecHashPrefixSelectsOnlyWhenUnique) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  EXPECT_EQ(SelectExperiment(*store, ExperimentSelector::SpecHash("AB1")).id, 2);  // case-insensitive
  EXPECT_EQ(SelectExperiment(*store, ExperimentSelector::SpecHash("aa")).id, 1);
  EXPECT_NE(ErrorOf(ExperimentSelector::SpecHash("a")).find("2 experiments match spec hash prefix a"), std::string::npos);
  EXPECT_NE(ErrorOf(ExperimentSelector::SpecHash("f")).find("no experiment matches spec hash prefix f"), std::string::npos);
  ExperimentSelector both = ExperimentSelector::Named("empty");
  both.spec_hash_prefix = "a";  // every criterion must hold
  EXPECT_NE(ErrorOf(both).find("no experiment matches spec hash prefix a, the name 'empty'"), std::string::npos);
}

TEST_F(SelectExperimentTest, NoSelectorOnSeveralExperimentsIsRefused) {
  const std::string e = ErrorOf({});
  EXPECT_NE(e.find("the database holds 3 experiments"), std::string::npos) << e;
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
}

TEST_F(SelectExperimentTest, ExperimentWithoutFinishedEpisodesIsRefused) {
  auto store = ResultStore::Open(db_, ResultStore::Access::kReadOnly);
  const ExperimentSummary e = SelectExperiment(*store, ExperimentSelector::Named("empty"));
  EXPECT_EQ(e.episodes, 1);
  EXPECT_EQ(e.episodes_done, 0);
  try {
    LoadStudy(*store, e);
    FAIL() << "an experiment without a finished episode was reported";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("has no finished episode"), std::string::npos) << err.what();
  }
}

TEST_F(SelectExperimentTest, CliRefusesASharedNameWithExitCode1AndTheListing) {
  const auto [rc, out] = Tracer("table1 --experiment walk");
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("2 experiments match the name 'walk'"), std::string::npos) << out;
  EXPECT_NE(out.find("aaaaaaaaaaaa"), std::string::npos) << out;
  EXPECT_NE(out.find("ab1200000000"), std::string::npos) << out;
}

TEST_F(SelectExperimentTest, CliExperimentIdReportsTheChosenExperiment) {
  const auto [rc1, one] = Tracer("table1 --format csv --experiment-id 1");
  ASSERT_EQ(rc1, 0) << one;
  EXPECT_NE(one.find("reward,motion,cbar_m,0,0,3,3,"), std::string::npos) << one;
  const auto [rc2, two] = Tracer("table1 --format csv --experiment-id 2");
  ASSERT_EQ(rc2, 0) << two;
  EXPECT_NE(two.find("reward,motion,cbar_m,0,0,1,1,"), std::string::npos) << two;
  const auto [rc3, hash] = Tracer("table1 --format csv --spec-hash ab1");
  EXPECT_EQ(hash, two);
}

TEST_F(SelectExperimentTest, CliEmptySelectionExits1) {
  for (const char* sub : {"table1", "pca", "all"}) {
    SCOPED_TRACE(sub);
    const auto [rc, out] = Tracer(std::string(sub) + " --experiment empty" +
                                  (std::string(sub) == "all" ? " --out " + (dir_ / "out").string() : ""));
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find("experiment 'empty' (id 3) has no finished episode"), std::string::npos) << out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(SelectExperimentTest, CliWithoutSelectorOnSeveralExperimentsExits1) {
  const auto [rc, out] = Tracer("pca");
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("the database holds 3 experiments"), std::string::npos) << out;
}

}  // namespace
}  // namespace tracer::analysis

#include "core/store/result_store.h"

#include <gtest/gtest.h>

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "core/store/schema.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tracer_store_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExperimentIds InsertSmallExperiment(ResultStore& s) {
    ExperimentRecord e;
    e.name = "unit";
    e.spec_file = "spec.json";
    e.spec_json = "{}";
    e.spec_hash = std::string(64, 'a');
    e.overrides_json = "[]";
    e.git_commit = "abc";
    e.tracer_version = "0.1.0";
    e.constants_json = "{}";
    return s.InsertExperiment(e, {{"anchor", "objective", "1.0.0", "b", "/p/tracer_anchor.so", std::string(64, 'f')}},
                              {{"balanced", "anchor", "none", "constant", {1.0 / 3, 1.0 / 3, 1.0 / 3}, "{}", "balanced", {}, "joint_pd"}},
                              {{"rough_1", "perlin", 11, 1.0, 0.0, "{}"}},
                              {{"execution", "gain", "1.5", "1", {}}});
  }

  EpisodeRecord SmallEpisode(const ExperimentIds& ids) {
    EpisodeRecord ep;
    ep.experiment_id = ids.experiment_id;
    ep.condition_id = ids.condition_id.at("balanced");
    ep.context_id = ids.context_id.at("rough_1");
    ep.seed = 7;
    ep.result.outcome = EpisodeOutcome::kGoal;
    ep.result.success = true;
    ep.result.n_decisions = 2;
    for (int i = 0; i < 2; ++i) {
      DecisionRecord d;
      d.step = i;
      d.t_s = 0.2 * i;
      d.beta = {1.0 / 3, 1.0 / 3, 1.0 / 3};
      d.costs.c_motion = 0.25 * i;
      ep.decisions.push_back(d);
    }
    ep.solves.push_back(SolveRecord{0.0, 0, true, false, 5, 1.2, 3.0, 1e-9});
    ep.metrics.push_back({"clipped_torque_steps", 3, "1"});
    return ep;
  }

  fs::path dir_;
};

TEST_F(StoreTest, CreatesSchemaAtCurrentVersionInWalMode) {
  auto s = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadWrite);
  EXPECT_EQ(s->schema_version(), store::CurrentSchemaVersion());
  const StoreInfo info = s->Info();
  EXPECT_EQ(info.journal_mode, "wal");
  EXPECT_TRUE(info.experiments.empty());
}

TEST_F(StoreTest, WritesEpisodeWithAllRowsAndViews) {
  auto s = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadWrite);
  const ExperimentIds ids = InsertSmallExperiment(*s);
  s->WriteEpisode(SmallEpisode(ids));
  const QueryResult ep = s->Query("SELECT condition, context, context_seed, outcome FROM v_episode");
  ASSERT_EQ(ep.rows.size(), 1u);
  EXPECT_EQ(std::get<std::string>(ep.rows[0][0]), "balanced");
  EXPECT_EQ(std::get<std::int64_t>(ep.rows[0][2]), 11);
  EXPECT_EQ(std::get<std::string>(ep.rows[0][3]), "goal");
  const QueryResult dec = s->Query("SELECT step, c_m FROM v_decision ORDER BY step");
  ASSERT_EQ(dec.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<double>(dec.rows[1][1]), 0.25);
  const auto stored = s->StoredEpisodes(ids.experiment_id);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored.begin()->second, EpisodeStatus::kDone);
  EXPECT_EQ(s->Info().experiments.at(0).decisions, 2);
}

TEST_F(StoreTest, DuplicateEpisodeIsRejectedAndLeavesNoPartialRows) {
  auto s = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadWrite);
  const ExperimentIds ids = InsertSmallExperiment(*s);
  s->WriteEpisode(SmallEpisode(ids));
  EXPECT_THROW(s->WriteEpisode(SmallEpisode(ids)), StoreError);
  EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM decision").rows[0][0]), 2);
  EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM solver_stat").rows[0][0]), 1);
}

TEST_F(StoreTest, CheckConstraintRejectsBadEnumWithoutPartialWrite) {
  auto s = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadWrite);
  const ExperimentIds ids = InsertSmallExperiment(*s);
  // EpisodeStatus cannot hold another value; the CHECK guards the table
  // against any other writer (here: plain SQL).
  EXPECT_THROW(s->Query("INSERT INTO episode (experiment_id, condition_id, context_id, repeat_index, seed, status, "
                        "outcome, success, n_decisions, n_solves, n_solve_failures, wall_time_s, finished_utc) "
                        "VALUES (" + std::to_string(ids.experiment_id) + ", " +
                        std::to_string(ids.condition_id.begin()->second) + ", " +
                        std::to_string(ids.context_id.begin()->second) +
                        ", 0, 1, 'exploded', 'goal', 1, 0, 0, 0, 0.0, 'now')"),
               StoreError);
  EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM episode").rows[0][0]), 0);
}

// A database written before a view existed (here: one dropped by hand) is
// read through today's view on a read-only open, as a TEMP view of that
// connection: the file is not touched, and a write-open stores the view.
TEST_F(StoreTest, AReadOnlyOpenOfAnOlderDatabaseReadsThroughTodaysViews) {
  const fs::path p = dir_ / "older.sqlite";
  {
    auto s = ResultStore::Open(p, ResultStore::Access::kReadWrite);
    s->FindOrInsertTrainingRun("older", "{}", std::string(64, 'b'), "ARS V2-t", "{}", "abc");
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "DROP VIEW v_training_run;", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  const auto size_before = fs::file_size(p);
  const auto time_before = fs::last_write_time(p);
  {
    auto s = ResultStore::Open(p, ResultStore::Access::kReadOnly);
    const QueryResult q = s->Query("SELECT name FROM v_training_run");
    ASSERT_EQ(q.rows.size(), 1u);
    EXPECT_EQ(std::get<std::string>(q.rows[0][0]), "older");
    EXPECT_EQ(std::get<std::int64_t>(
                  s->Query("SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name = 'v_training_run'")
                      .rows[0][0]),
              0)
        << "the stored schema is unchanged";
  }
  EXPECT_EQ(fs::file_size(p), size_before);
  EXPECT_EQ(fs::last_write_time(p), time_before);
  {
    auto s = ResultStore::Open(p, ResultStore::Access::kReadWrite);
    EXPECT_EQ(std::get<std::int64_t>(
                  s->Query("SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name = 'v_training_run'")
                      .rows[0][0]),
              1);
  }
}

TEST_F(StoreTest, RefusesNewerSchemaAndLeavesFileUntouched) {
  const fs::path p = dir_ / "future.sqlite";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE t(x); PRAGMA user_version = 99;", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  const auto size_before = fs::file_size(p);
  const auto time_before = fs::last_write_time(p);
  try {
    ResultStore::Open(p, ResultStore::Access::kReadWrite);
    FAIL();
  } catch (const StoreError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("future.sqlite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("schema version 99 is newer"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected at most " + std::to_string(store::CurrentSchemaVersion())), std::string::npos);
  }
  EXPECT_EQ(fs::file_size(p), size_before);
  EXPECT_EQ(fs::last_write_time(p), time_before);
  EXPECT_FALSE(fs::exists(dir_ / "future.sqlite-wal"));
}

TEST_F(StoreTest, RefusesFileThatIsNotADatabase) {
  const fs::path p = dir_ / "notes.sqlite";
  std::ofstream(p) << "these are my notes, not a database\n";
  try {
    ResultStore::Open(p, ResultStore::Access::kReadWrite);
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not an SQLite database"), std::string::npos) << e.what();
  }
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "these are my notes, not a database");
}

TEST_F(StoreTest, RefusesForeignSqliteDatabase) {
  const fs::path p = dir_ / "other.sqlite";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE customers(name TEXT);", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  EXPECT_THROW(ResultStore::Open(p, ResultStore::Access::kReadWrite), StoreError);
}

TEST_F(StoreTest, ReadOnlyOpenOfMissingFileFails) {
  EXPECT_THROW(ResultStore::Open(dir_ / "missing.sqlite", ResultStore::Access::kReadOnly), StoreError);
  EXPECT_FALSE(fs::exists(dir_ / "missing.sqlite"));
}

TEST_F(StoreTest, ReopenKeepsDataAndDoesNotRemigrate) {
  const fs::path p = dir_ / "r.sqlite";
  {
    auto s = ResultStore::Open(p, ResultStore::Access::kReadWrite);
    s->WriteEpisode(SmallEpisode(InsertSmallExperiment(*s)));
  }
  auto s = ResultStore::Open(p, ResultStore::Access::kReadOnly);
  EXPECT_EQ(s->Info().experiments.size(), 1u);
  ASSERT_TRUE(s->FindExperiment(std::string(64, 'a')).has_value());
  EXPECT_EQ(s->FindExperiment(std::string(64, 'a'))->condition_id.count("balanced"), 1u);
}

TEST_F(StoreTest, NanIsStoredAsNull) {
  auto s = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadWrite);
  EpisodeRecord ep = SmallEpisode(InsertSmallExperiment(*s));
  ep.result.energy_J = NAN;
  s->WriteEpisode(ep);
  const QueryResult r = s->Query("SELECT energy_J IS NULL FROM episode");
  EXPECT_EQ(std::get<std::int64_t>(r.rows[0][0]), 1);
}

TEST_F(StoreTest, SkipIfStoredWritesNothingForAStoredEpisode) {
  auto s = ResultStore::Open(dir_ / "r.sqlite", ResultStore::Access::kReadWrite);
  const ExperimentIds ids = InsertSmallExperiment(*s);
  EpisodeRecord ep = SmallEpisode(ids);
  EXPECT_FALSE(s->HasEpisode(ep.experiment_id, ep.condition_id, ep.context_id, 0));
  EXPECT_GT(s->WriteEpisode(ep, ResultStore::IfStored::kSkip), 0);
  EXPECT_TRUE(s->HasEpisode(ep.experiment_id, ep.condition_id, ep.context_id, 0));
  ep.decisions.push_back(ep.decisions.back());
  ep.decisions.back().step = 2;
  EXPECT_EQ(s->WriteEpisode(ep, ResultStore::IfStored::kSkip), 0);
  EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM decision").rows[0][0]), 2);
}

TEST_F(StoreTest, InsertingAStoredExperimentAgainReturnsItsIds) {
  const fs::path p = dir_ / "r.sqlite";
  auto a = ResultStore::Open(p, ResultStore::Access::kReadWrite);
  auto b = ResultStore::Open(p, ResultStore::Access::kReadWrite);
  const ExperimentIds first = InsertSmallExperiment(*a);
  const ExperimentIds second = InsertSmallExperiment(*b);  // b had not seen it: another run got there first
  EXPECT_EQ(first.experiment_id, second.experiment_id);
  EXPECT_EQ(first.condition_id, second.condition_id);
  EXPECT_EQ(std::get<std::int64_t>(a->Query("SELECT count(*) FROM condition").rows[0][0]), 1);
  EXPECT_EQ(std::get<std::int64_t>(a->Query("SELECT count(*) FROM param").rows[0][0]), 1);
}

// Processes racing to create, migrate and fill one new database: all succeed,
// one experiment and one episode result (the second writer skips it).
TEST_F(StoreTest, ConcurrentWritersOfANewDatabaseAllSucceed) {
  for (int round = 0; round < 10; ++round) {
    const fs::path p = dir_ / ("race_" + std::to_string(round) + ".sqlite");
    int go[2];
    ASSERT_EQ(::pipe(go), 0);
    std::vector<pid_t> pids;
    for (int k = 0; k < 4; ++k) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::close(go[1]);
        char c;
        if (::read(go[0], &c, 1) != 0) ::_exit(2);  // wait for the start signal (EOF)
        try {
          auto s = ResultStore::Open(p, ResultStore::Access::kReadWrite);
          const ExperimentIds ids = InsertSmallExperiment(*s);
          s->WriteEpisode(SmallEpisode(ids), ResultStore::IfStored::kSkip);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "writer %d: %s\n", k, e.what());
          ::_exit(1);
        }
        ::_exit(0);
      }
      pids.push_back(pid);
    }
    ::close(go[0]);
    ::close(go[1]);  // start all at once
    for (const pid_t pid : pids) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "round " << round;
    }
    auto s = ResultStore::Open(p, ResultStore::Access::kReadOnly);
    EXPECT_EQ(s->schema_version(), store::CurrentSchemaVersion());
    EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM experiment").rows[0][0]), 1);
    EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM episode").rows[0][0]), 1);
    EXPECT_EQ(std::get<std::int64_t>(s->Query("SELECT count(*) FROM decision").rows[0][0]), 2);
  }
}

}  // namespace
}  // namespace tracer

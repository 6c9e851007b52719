// SIGKILL at random points of a sweep, and inside episodes' commits (the
// store's test hook widens the commit window and marks it with a file),
// then --resume: the database always ends equal to an uninterrupted run's in
// every table and column but the wall-clock ones, and passes PRAGMA
// integrity_check. The sweep runs the nmpc Execution and has a condition that
// fails on purpose, so solver rows, metrics and stored failures are compared
// too (a resume reruns the failed episodes; they fail again, identically).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "core/model/portable_random.h"
#include "core/store/result_store.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

// The sweep of `tracer run` with a commit window a kill can aim at.
const std::string kRunner = std::string(TRACER_BINARY_DIR) + "/tests/kill_resume_runner";
const std::string kSpec = std::string(TRACER_SOURCE_DIR) + "/tests/fixtures/specs/equality_nmpc.json";
const std::string kFaulty =
    "conditions.1.strategy.path=\"" + std::string(FIXTURE_PLUGIN_DIR) + "/tracer_faulty_strategy.so\"";

// Runs the sweep on the spec (8 episodes, 2 workers; each commit held open
// 60 ms with `marker` present) and returns the child's pid. The NMPC's
// wall-clock hang guard is raised from 1 s to 100 s: on a loaded machine a
// solve past the guard falls back (a solve failure), and the rows would
// depend on the load rather than on what this test checks.
pid_t StartRun(const fs::path& db, bool resume, const fs::path& marker) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<const char*> argv = {kRunner.c_str(), kSpec.c_str(), db.c_str(), marker.c_str(), "60",
                                     "--set", "repeats=2", "--set", kFaulty.c_str(),
                                     "--set", "execution.params.solver.max_solve_time_ms=100000"};
    if (resume) argv.push_back("--resume");
    argv.push_back(nullptr);
    ::execv(kRunner.c_str(), const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Every result table of `db` as comparable text.
std::map<std::string, std::string> Tables(const fs::path& db) {
  std::map<std::string, std::string> out;
  for (const std::string& t : testing::ResultTables()) out[t] = testing::DumpTable(db, t);
  return out;
}

// The first line where `got` and `want` differ, with its number, for the
// failure message (the tables are thousands of lines).
std::string FirstDifference(const std::string& got, const std::string& want) {
  std::size_t line = 1, i = 0;
  while (i < got.size() && i < want.size() && got[i] == want[i]) line += got[i++] == '\n';
  auto line_at = [&](const std::string& s) {
    const std::size_t begin = s.rfind('\n', i == 0 ? 0 : i - 1);
    const std::size_t from = begin == std::string::npos || i == 0 ? 0 : begin + 1;
    return s.substr(from, s.find('\n', from) - from);
  };
  return "line " + std::to_string(line) + ": got  " + line_at(got) + "\n          want " + line_at(want);
}

// Sleeps until `marker` exists (an episode is between its inserts and its
// commit) or `limit_s` passes; true when it appeared.
bool WaitForCommitWindow(const fs::path& marker, double limit_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < until) {
    if (fs::exists(marker)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

TEST(KillResumeTest, TwentyKillsSomeInsideCommitsThenResumeEqualAnUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path marker = dir / "committing";
  const fs::path reference = dir / "reference.sqlite";
  const auto t0 = std::chrono::steady_clock::now();
  // Exit 1: the crash condition's episodes are stored as failed.
  ASSERT_EQ(WEXITSTATUS(Wait(StartRun(reference, false, marker))), 1);
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto want = Tables(reference);
  ASSERT_FALSE(want.at("solver_stat").empty());
  ASSERT_NE(want.at("episode").find("failed"), std::string::npos) << "the sweep must include failed episodes";

  SplitMix64 rng(2026);
  int killed_mid_run = 0, killed_in_commit = 0;
  std::vector<fs::path> kept;  // databases that differ, left for inspection
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    const fs::path db = dir / ("t" + std::to_string(trial) + ".sqlite");
    // Kill once or twice: in the first ten trials at random times within the
    // run's duration, in the others as soon as a commit window opens.
    const int kills = 1 + static_cast<int>(rng.UniformBelow(2));
    for (int k = 0; k < kills; ++k) {
      fs::remove(marker);
      const pid_t pid = StartRun(db, k > 0, marker);
      if (trial < 10) std::this_thread::sleep_for(std::chrono::duration<double>(rng.Uniform01() * full_s));
      else WaitForCommitWindow(marker, full_s);
      const bool in_commit = fs::exists(marker);
      ::kill(pid, SIGKILL);  // the writer; its workers see their pipe close and exit
      const int status = Wait(pid);
      if (WIFSIGNALED(status)) {
        ++killed_mid_run;
        killed_in_commit += in_commit;
      }
    }
    // Orphaned workers notice their closed pipe and exit; give them a moment.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(WEXITSTATUS(Wait(StartRun(db, true, marker))), 1) << "the failed episodes are still failed";
    auto s = ResultStore::Open(db, ResultStore::Access::kReadOnly);
    EXPECT_EQ(std::get<std::string>(s->Query("PRAGMA integrity_check").rows[0][0]), "ok");
    const auto got = Tables(db);
    bool equal = true;
    for (const auto& [table, rows] : want) {
      EXPECT_TRUE(got.at(table) == rows) << "table " << table << " differs from the uninterrupted run's at "
                                         << FirstDifference(got.at(table), rows);
      equal = equal && got.at(table) == rows;
    }
    if (!equal) kept.push_back(db);
  }
  EXPECT_GE(killed_mid_run, 10) << "most kills should land while the run is still going";
  EXPECT_GE(killed_in_commit, 5) << "at least five kills must land inside an episode's commit";
  std::printf("kills: %d while running, %d of them inside a commit\n", killed_mid_run, killed_in_commit);
  if (kept.empty()) fs::remove_all(dir);
  else std::printf("kept for inspection: %s (reference: %s)\n", kept.front().c_str(), reference.c_str());
}

}  // namespace
}  // namespace tracer

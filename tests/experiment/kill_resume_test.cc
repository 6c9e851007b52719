// SIGKILL at random points of a sweep (including during commits), then
// --resume: the database always ends equal to an uninterrupted run's (same
// v_decision and v_episode rows) and passes PRAGMA integrity_check.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "core/model/portable_random.h"
#include "core/store/result_store.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

const std::string kTracer = std::string(TRACER_BINARY_DIR) + "/bin/tracer";
const std::string kSpec = std::string(TRACER_SOURCE_DIR) + "/tests/fixtures/specs/valid_minimal.json";

// Runs `tracer run` on the spec (12 episodes) and returns the child's pid.
pid_t StartRun(const fs::path& db, bool resume) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<const char*> argv = {kTracer.c_str(), "run", kSpec.c_str(), "--db", db.c_str(), "-j", "2", "-q",
                                     "--set", "repeats=3"};
    if (resume) argv.push_back("--resume");
    argv.push_back(nullptr);
    ::execv(kTracer.c_str(), const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

using tracer::testing::DumpRows;
const char* kEpisodes = tracer::testing::kEpisodeRowsSql;
const char* kDecisions = tracer::testing::kDecisionRowsSql;

TEST(KillResumeTest, TwentyRandomKillsThenResumeEqualAnUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path reference = dir / "reference.sqlite";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(Wait(StartRun(reference, false)), 0);
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string want_episodes = DumpRows(reference, kEpisodes);
  const std::string want_decisions = DumpRows(reference, kDecisions);
  ASSERT_FALSE(want_decisions.empty());

  SplitMix64 rng(2026);
  int killed_mid_run = 0;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    const fs::path db = dir / ("t" + std::to_string(trial) + ".sqlite");
    // Kill once or twice at random times within the run's duration.
    const int kills = 1 + static_cast<int>(rng.UniformBelow(2));
    for (int k = 0; k < kills; ++k) {
      const pid_t pid = StartRun(db, k > 0);
      std::this_thread::sleep_for(std::chrono::duration<double>(rng.Uniform01() * full_s));
      ::kill(pid, SIGKILL);  // the writer; its workers see their pipe close and exit
      const int status = Wait(pid);
      if (WIFSIGNALED(status)) ++killed_mid_run;
    }
    // Orphaned workers notice their closed pipe and exit; give them a moment.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_EQ(Wait(StartRun(db, true)), 0);
    auto s = ResultStore::Open(db, ResultStore::Access::kReadOnly);
    EXPECT_EQ(std::get<std::string>(s->Query("PRAGMA integrity_check").rows[0][0]), "ok");
    EXPECT_EQ(DumpRows(db, kEpisodes), want_episodes);
    EXPECT_EQ(DumpRows(db, kDecisions), want_decisions);
  }
  EXPECT_GE(killed_mid_run, 10) << "most kills should land while the run is still going";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer

// Storage faults, through the `tracer` command (docs/reliability.md):
//  - a read-only database (read-only file system, immutable file, mode 0444):
//    `tracer run` fails before any episode runs, naming the file, and leaves
//    it unchanged; `tracer db info` still reads it;
//  - a full disk (a size-limited tmpfs): a clear error, the episodes stored
//    before are intact, integrity_check ok, and `--resume` after freeing
//    space completes the sweep with the rows of an uninterrupted run;
//  - two runs writing the same database at once: each finishes or stops with
//    a clear error, and the final rows equal a single run's;
//  - a database of a newer schema and a file that is not a database, given to
//    `tracer run --db`, `tracer db info` and `tracer report table1`: exit 1,
//    a message naming the file, the file unchanged.
//
// We run as root in CI, where chmod does not stop writes. The read-only and
// disk-full cases therefore mount a tmpfs (read-only remount, size limit) in
// a private mount namespace: the mounts are invisible to the rest of the
// machine and vanish with the test process. Without CAP_SYS_ADMIN those
// tests skip with the reason; the immutable-file case needs
// CAP_LINUX_IMMUTABLE and a file system with chattr support.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/fs.h>
#include <sched.h>
#include <sqlite3.h>
#include <sys/ioctl.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/store/result_store.h"
#include "tests/support/db_rows.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

const std::string kTracer = std::string(TRACER_BINARY_DIR) + "/bin/tracer";
const std::string kSpec = std::string(TRACER_SOURCE_DIR) + "/tests/fixtures/specs/valid_minimal.json";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TracerRun {
  int code = -1;
  std::string out, err;
};

class StorageFaultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("tracer_storage_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base_);
    fs::create_directories(base_ / "logs");
  }
  void TearDown() override {
    for (auto it = mounts_.rbegin(); it != mounts_.rend(); ++it) ::umount2(it->c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(base_, ec);
  }

  // Starts `tracer ARGS` with stdout/stderr to files; Finish collects it.
  pid_t Start(const std::vector<std::string>& args) {
    const int n = counter_++;
    const std::string out = (base_ / "logs" / (std::to_string(n) + ".out")).string();
    const std::string err = (base_ / "logs" / (std::to_string(n) + ".err")).string();
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      std::vector<const char*> argv{kTracer.c_str()};
      for (const auto& a : args) argv.push_back(a.c_str());
      argv.push_back(nullptr);
      ::execv(kTracer.c_str(), const_cast<char* const*>(argv.data()));
      ::_exit(127);
    }
    logs_[pid] = {out, err};
    return pid;
  }
  TracerRun Finish(pid_t pid) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    TracerRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = ReadFile(logs_[pid].first);
    r.err = ReadFile(logs_[pid].second);
    return r;
  }
  TracerRun Tracer(const std::vector<std::string>& args) { return Finish(Start(args)); }

  // Moves this test process into its own mount namespace; "" on success,
  // else why not (then the test skips).
  static std::string PrivateMountNamespace() {
    if (::unshare(CLONE_NEWNS) != 0) return std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
    if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
      return std::string("making / a private mount: ") + std::strerror(errno);
    return "";
  }
  std::string MountTmpfs(const fs::path& dir, const std::string& options) {
    fs::create_directories(dir);
    if (::mount("tracer_test", dir.c_str(), "tmpfs", 0, options.c_str()) != 0)
      return "mount -t tmpfs -o " + options + " " + dir.string() + ": " + std::strerror(errno);
    mounts_.push_back(dir);
    return "";
  }

  static std::vector<std::string> RunArgs(const fs::path& db, std::vector<std::string> extra = {},
                                          const std::string& jobs = "1") {
    std::vector<std::string> a{"run", kSpec, "--db", db.string(), "-j", jobs};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  fs::path base_;
  std::vector<fs::path> mounts_;
  std::map<pid_t, std::pair<std::string, std::string>> logs_;
  int counter_ = 0;
};

std::string Rows(const fs::path& db, const std::string& sql) { return testing::DumpRows(db, sql); }
// Every result table, every column but the wall-clock ones.
std::map<std::string, std::string> AllTables(const fs::path& db) {
  std::map<std::string, std::string> out;
  for (const std::string& t : testing::ResultTables()) out[t] = testing::DumpTable(db, t);
  return out;
}
const char* kDecisions = testing::kDecisionRowsSql;
std::string IntegrityCheck(const fs::path& db) {
  auto s = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  return std::get<std::string>(s->Query("PRAGMA integrity_check").rows.at(0).at(0));
}
std::int64_t Count(const fs::path& db, const std::string& table) {
  auto s = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  return std::get<std::int64_t>(s->Query("SELECT count(*) FROM " + table).rows.at(0).at(0));
}
std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// ---- read-only database -----------------------------------------------------

TEST_F(StorageFaultsTest, ReadOnlyFileSystemFailsBeforeAnyEpisodeAndLeavesTheFileUnchanged) {
  if (const std::string why = PrivateMountNamespace(); !why.empty()) GTEST_SKIP() << "needs CAP_SYS_ADMIN: " << why;
  const fs::path dir = base_ / "media";
  if (const std::string why = MountTmpfs(dir, "size=16m"); !why.empty()) GTEST_SKIP() << why;
  const fs::path db = dir / "results.sqlite";
  ASSERT_EQ(Tracer(RunArgs(db, {"-q", "--conditions", "balanced"})).code, 0);
  ASSERT_EQ(::mount(nullptr, dir.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr), 0) << std::strerror(errno);
  const std::string bytes = ReadFile(db);
  const auto files = Listing(dir);

  const TracerRun resume = Tracer(RunArgs(db, {"--resume"}));
  EXPECT_EQ(resume.code, 1) << resume.err;
  EXPECT_NE(resume.err.find(db.string() + ": cannot write the database: Read-only file system"), std::string::npos)
      << resume.err;
  EXPECT_EQ(resume.err.find("[1/"), std::string::npos) << "an episode ran: " << resume.err;
  EXPECT_EQ(ReadFile(db), bytes);
  EXPECT_EQ(Listing(dir), files);

  const TracerRun fresh = Tracer(RunArgs(dir / "new.sqlite"));
  EXPECT_EQ(fresh.code, 1) << fresh.err;
  EXPECT_NE(fresh.err.find((dir / "new.sqlite").string() + ": cannot write in the database's folder"),
            std::string::npos)
      << fresh.err;
  EXPECT_FALSE(fs::exists(dir / "new.sqlite"));

  // Results on read-only media stay readable (SQLite's immutable mode: no
  // -shm file can be created there, and no writer can exist).
  const TracerRun info = Tracer({"db", "info", db.string()});
  EXPECT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("2 episodes"), std::string::npos) << info.out;
  EXPECT_EQ(Listing(dir), files);
}

// chattr +i: refused for root too, on the ordinary (ext4) temp folder.
class ImmutableFlag {
 public:
  explicit ImmutableFlag(const fs::path& p) : path_(p) {
    const int fd = ::open(p.c_str(), O_RDONLY);
    int flags = 0;
    if (fd < 0 || ::ioctl(fd, FS_IOC_GETFLAGS, &flags) != 0) {
      error_ = std::string("FS_IOC_GETFLAGS: ") + std::strerror(errno);
    } else {
      flags |= FS_IMMUTABLE_FL;
      if (::ioctl(fd, FS_IOC_SETFLAGS, &flags) != 0) error_ = std::string("chattr +i: ") + std::strerror(errno);
      else set_ = true;
    }
    if (fd >= 0) ::close(fd);
  }
  ~ImmutableFlag() {
    if (!set_) return;
    const int fd = ::open(path_.c_str(), O_RDONLY);
    int flags = 0;
    if (fd >= 0 && ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0) {
      flags &= ~FS_IMMUTABLE_FL;
      ::ioctl(fd, FS_IOC_SETFLAGS, &flags);
    }
    if (fd >= 0) ::close(fd);
  }
  const std::string& error() const { return error_; }

 private:
  fs::path path_;
  std::string error_;
  bool set_ = false;
};

TEST_F(StorageFaultsTest, ImmutableFileFailsBeforeAnyEpisodeAndLeavesTheFileUnchanged) {
  const fs::path db = base_ / "results.sqlite";
  ASSERT_EQ(Tracer(RunArgs(db, {"-q", "--conditions", "balanced"})).code, 0);
  const std::string bytes = ReadFile(db);
  const auto files = Listing(base_);
  ImmutableFlag immutable(db);
  if (!immutable.error().empty()) GTEST_SKIP() << "needs CAP_LINUX_IMMUTABLE and chattr support: " << immutable.error();
  const TracerRun resume = Tracer(RunArgs(db, {"--resume"}));
  EXPECT_EQ(resume.code, 1) << resume.err;
  EXPECT_NE(resume.err.find(db.string() + ": cannot write the database: Operation not permitted"), std::string::npos)
      << resume.err;
  EXPECT_EQ(resume.err.find("[1/"), std::string::npos) << "an episode ran: " << resume.err;
  EXPECT_EQ(ReadFile(db), bytes);
  EXPECT_EQ(Listing(base_), files);
}

TEST_F(StorageFaultsTest, ReadOnlyModeFileFailsForAnOrdinaryUser) {
  if (::geteuid() == 0)
    GTEST_SKIP() << "running as root, for whom mode 0444 does not prevent writing (the read-only file system and "
                    "immutable-file tests cover root)";
  const fs::path db = base_ / "results.sqlite";
  ASSERT_EQ(Tracer(RunArgs(db, {"-q", "--conditions", "balanced"})).code, 0);
  fs::permissions(db, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const std::string bytes = ReadFile(db);
  const TracerRun resume = Tracer(RunArgs(db, {"--resume"}));
  EXPECT_EQ(resume.code, 1) << resume.err;
  EXPECT_NE(resume.err.find(db.string() + ": cannot write the database: Permission denied"), std::string::npos)
      << resume.err;
  EXPECT_EQ(ReadFile(db), bytes);
}

// ---- disk full -------------------------------------------------------------

TEST_F(StorageFaultsTest, DiskFullIsAClearErrorKeepsStoredEpisodesAndResumeCompletes) {
  if (const std::string why = PrivateMountNamespace(); !why.empty()) GTEST_SKIP() << "needs CAP_SYS_ADMIN: " << why;
  const fs::path reference = base_ / "reference.sqlite";
  ASSERT_EQ(Tracer(RunArgs(reference, {"-q"})).code, 0);

  const fs::path dir = base_ / "small";
  if (const std::string why = MountTmpfs(dir, "size=4m"); !why.empty()) GTEST_SKIP() << why;
  const fs::path db = dir / "results.sqlite";
  ASSERT_EQ(Tracer(RunArgs(db, {"-q", "--conditions", "balanced"})).code, 0);
  ASSERT_EQ(Count(db, "episode"), 2);
  const std::string decisions_before = Rows(db, kDecisions);

  // Fill the file system, leaving room for SQLite's 32 KiB -shm file and two
  // WAL frames: less than one episode's commit.
  struct statvfs v {};
  ASSERT_EQ(::statvfs(dir.c_str(), &v), 0);
  const std::uint64_t free_bytes = static_cast<std::uint64_t>(v.f_bavail) * v.f_bsize;
  const std::uint64_t keep = 32 * 1024 + 2 * 4120;
  ASSERT_GT(free_bytes, keep);
  {
    std::ofstream filler(dir / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (std::uint64_t n = 0; n + keep + 4096 <= free_bytes; n += 4096) filler.write(block.data(), block.size());
  }
  const TracerRun full = Tracer(RunArgs(db, {"--resume"}, "2"));
  EXPECT_EQ(full.code, 1) << full.err;
  EXPECT_NE(full.err.find(db.string()), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("database or disk is full"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("rerun with --resume"), std::string::npos) << full.err;

  std::cerr << "disk full: " << full.err;

  fs::remove(dir / "filler");
  EXPECT_EQ(IntegrityCheck(db), "ok");
  // The run may have stored an episode before the disk filled up (a small
  // episode's commit fits in the room left); never a half-written one: every
  // stored episode has all its decision rows, and every row is the
  // uninterrupted run's.
  const std::int64_t stored = Count(db, "episode");
  EXPECT_GE(stored, 2);
  EXPECT_LT(stored, 4);
  EXPECT_EQ(Rows(db, "SELECT count(*) FROM episode e WHERE n_decisions != "
                     "(SELECT count(*) FROM decision d WHERE d.episode_id = e.episode_id)"),
            "0|\n");
  EXPECT_EQ(Rows(db, kDecisions).substr(0, decisions_before.size()), decisions_before);
  {
    std::istringstream got(Rows(db, kDecisions));
    const std::string want = Rows(reference, kDecisions);
    for (std::string line; std::getline(got, line);) EXPECT_NE(want.find(line + "\n"), std::string::npos) << line;
  }

  const TracerRun resume = Tracer(RunArgs(db, {"-q", "--resume"}));
  EXPECT_EQ(resume.code, 0) << resume.err;
  EXPECT_EQ(IntegrityCheck(db), "ok");
  EXPECT_EQ(AllTables(db), AllTables(reference));
}

// ---- two runs writing one database at once ---------------------------------

TEST_F(StorageFaultsTest, TwoRunsAtOnceEachFinishOrStopClearlyAndTheRowsEqualASingleRun) {
  const std::vector<std::string> sets{"-q", "--set", "repeats=2"};
  const fs::path reference = base_ / "reference.sqlite";
  ASSERT_EQ(Tracer(RunArgs(reference, sets)).code, 0);
  const auto want = AllTables(reference);

  // Both on a new file at the same instant (racing to create the schema and
  // the experiment), the second one later, and both with --resume.
  struct Case {
    int delay_ms;
    bool resume;
  };
  int both_finished = 0;
  for (const Case c : {Case{0, false}, Case{0, true}, Case{400, false}, Case{400, true}, Case{0, false}}) {
    SCOPED_TRACE("delay " + std::to_string(c.delay_ms) + " ms, resume " + std::to_string(c.resume));
    const fs::path db = base_ / ("shared_" + std::to_string(counter_) + ".sqlite");
    std::vector<std::string> args = RunArgs(db, sets);
    if (c.resume) args.push_back("--resume");
    const pid_t a = Start(args);
    std::this_thread::sleep_for(std::chrono::milliseconds(c.delay_ms));
    const pid_t b = Start(args);
    const TracerRun ra = Finish(a), rb = Finish(b);
    for (const TracerRun& r : {ra, rb}) {
      // exit 0, or exit 1 with a clear error naming the database (the second
      // run finding the first one's episodes without --resume).
      EXPECT_TRUE(r.code == 0 || (r.code == 1 && r.err.find(db.string() + ": already holds experiment") !=
                                                     std::string::npos))
          << r.code << "\n" << r.err;
    }
    if (c.resume) {
      EXPECT_TRUE(ra.code == 0 && rb.code == 0) << ra.err << rb.err;
    }
    both_finished += ra.code == 0 && rb.code == 0;
    EXPECT_EQ(IntegrityCheck(db), "ok");
    EXPECT_EQ(AllTables(db), want);
    EXPECT_EQ(Count(db, "experiment"), 1);
  }
  EXPECT_GE(both_finished, 2);
}

// ---- newer schema, not a database -----------------------------------------

TEST_F(StorageFaultsTest, NewerSchemaAndNonDatabaseAreRefusedByEveryCommandWithoutChange) {
  const fs::path future = base_ / "future.sqlite";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(future.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA journal_mode = WAL; CREATE TABLE experiment(x); PRAGMA user_version = 99;",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  const fs::path notes = base_ / "notes.sqlite";
  std::ofstream(notes) << "these are my notes, not a database\n";

  for (const fs::path& f : {future, notes}) {
    const std::string bytes = ReadFile(f);
    const auto files = Listing(base_);
    for (const std::vector<std::string>& args : {RunArgs(f), std::vector<std::string>{"db", "info", f.string()},
                                                 std::vector<std::string>{"report", "table1", "--db", f.string()}}) {
      SCOPED_TRACE(args[0] + " " + args[1] + " on " + f.filename().string());
      const TracerRun r = Tracer(args);
      EXPECT_EQ(r.code, 1) << r.out << r.err;
      EXPECT_NE(r.err.find(f.string() + ": "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(f == future ? "schema version 99 is newer" : "not an SQLite database"), std::string::npos)
          << r.err;
      EXPECT_EQ(r.err.find("[1/"), std::string::npos) << "an episode ran: " << r.err;
      EXPECT_EQ(ReadFile(f), bytes);
      EXPECT_EQ(Listing(base_), files);
    }
  }
}

}  // namespace
}  // namespace tracer

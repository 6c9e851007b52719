#include "core/trial/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "core/common/check.h"
#include "core/trial/episode.h"

namespace tracer {

namespace {

using Clock = std::chrono::steady_clock;

// The episode loop checks its own wall clock at every decision; the parent
// kills a worker only when it overruns by this much (a hang inside a plugin).
constexpr double kWatchdogGrace_s = 2.0;

bool WriteAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool ReadAll(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

std::string DescribeExit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* abbrev = sigabbrev_np(sig);
    return std::string("killed by signal SIG") + (abbrev ? abbrev : std::to_string(sig).c_str()) + " (" +
           strsignal(sig) + ")";
  }
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  return "stopped";
}

[[noreturn]] void WorkerMain(int from_parent, int to_parent, const WorkerPool::Work& work, char* stage_slot) {
  for (;;) {
    std::int32_t task = -1;
    if (!ReadAll(from_parent, &task, sizeof task) || task < 0) ::_exit(0);
    const std::string msg = work(task, stage_slot);
    const std::uint64_t n = msg.size();
    if (!WriteAll(to_parent, &n, sizeof n) || !WriteAll(to_parent, msg.data(), msg.size())) ::_exit(3);
    std::strncpy(stage_slot, "idle", kStageSlotSize - 1);
  }
}

// A worker that dies must not take the parent with it through SIGPIPE.
// Restored also when the caller's callback throws (RAII).
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, &previous_);
  }
  ~IgnoreSigpipe() { ::sigaction(SIGPIPE, &previous_, nullptr); }

 private:
  struct sigaction previous_ {};
};

}  // namespace

struct WorkerPool::Worker {
  pid_t pid = -1;
  int to_child = -1;
  int from_child = -1;
  char* stage_slot = nullptr;
  int task = -1;  ///< -1 when idle
  Clock::time_point started;
  bool killed_for_budget = false;
  std::string inbox;  ///< bytes received for the current message

  // Reads what is available; false on EOF (the worker died).
  bool Receive() {
    char buf[1 << 16];
    const ssize_t r = ::read(from_child, buf, sizeof buf);
    if (r < 0 && errno == EINTR) return true;
    if (r <= 0) return false;
    inbox.append(buf, static_cast<std::size_t>(r));
    return true;
  }
  bool HasMessage() const {
    if (inbox.size() < sizeof(std::uint64_t)) return false;
    std::uint64_t n = 0;
    std::memcpy(&n, inbox.data(), sizeof n);
    return inbox.size() >= sizeof n + n;
  }
  std::string TakeMessage() {
    std::uint64_t n = 0;
    std::memcpy(&n, inbox.data(), sizeof n);
    std::string msg = inbox.substr(sizeof n, n);
    inbox.erase(0, sizeof n + n);
    return msg;
  }
};

WorkerPool::WorkerPool(int jobs, Work work, double budget_s, std::function<bool(int)> still_to_run)
    : work_(std::move(work)), budget_s_(budget_s), still_to_run_(std::move(still_to_run)) {
  TRACER_CHECK(jobs >= 1);
  const std::size_t bytes = static_cast<std::size_t>(jobs) * kStageSlotSize;
  void* mem = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  TRACER_CHECK_MSG(mem != MAP_FAILED, "mmap of worker stage slots failed: " << std::strerror(errno));
  slots_ = static_cast<char*>(mem);
  slots_bytes_ = bytes;
  std::memset(slots_, 0, bytes);
  workers_.resize(static_cast<std::size_t>(jobs));
  for (std::size_t i = 0; i < workers_.size(); ++i) workers_[i].stage_slot = slots_ + i * kStageSlotSize;
}

WorkerPool::~WorkerPool() {
  // Run returns only when every worker is idle; a busy worker here means
  // Run is unwinding (the caller's callback failed, e.g. disk full): kill it
  // instead of waiting for a task whose result would be lost anyway.
  IgnoreSigpipe ignore_sigpipe;  // Stop writes to pipes whose reader may be dead
  for (Worker& w : workers_) {
    if (w.pid >= 0 && w.task >= 0) ::kill(w.pid, SIGKILL);
    Stop(w);
  }
  ::munmap(slots_, slots_bytes_);
}

void WorkerPool::Run(std::deque<int> queue, const std::function<void(int, std::string)>& on_message,
                     const std::function<void(int, const WorkerCrash&)>& on_crash) {
  IgnoreSigpipe ignore_sigpipe;
  int next = -1;
  for (Worker& w : workers_)
    if (Next(queue, next)) {
      Spawn(w);
      Assign(w, next);
    }
  for (;;) {
    std::vector<pollfd> fds;
    std::vector<Worker*> owners;
    for (Worker& w : workers_)
      if (w.task >= 0) {
        fds.push_back({w.from_child, POLLIN, 0});
        owners.push_back(&w);
      }
    if (fds.empty()) break;
    const int ready = ::poll(fds.data(), fds.size(), 500);
    if (ready < 0 && errno != EINTR) TRACER_CHECK_MSG(false, "poll failed: " << std::strerror(errno));
    for (std::size_t i = 0; i < fds.size(); ++i) {
      Worker& w = *owners[i];
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
        if (!w.Receive()) {
          const int task = w.task;
          const WorkerCrash crash = Reap(w);
          on_crash(task, crash);
          if (Next(queue, next)) {
            Spawn(w);
            Assign(w, next);
          }
          continue;
        }
        if (w.HasMessage()) {
          const int task = w.task;
          std::string msg = w.TakeMessage();
          w.task = -1;
          on_message(task, std::move(msg));
          if (Next(queue, next)) Assign(w, next);
        }
      }
      Watch(w);
    }
  }
}

// Watchdog: a plugin that hangs cannot check the clock itself.
void WorkerPool::Watch(Worker& w) {
  if (w.task >= 0 && !w.killed_for_budget &&
      std::chrono::duration<double>(Clock::now() - w.started).count() > budget_s_ + kWatchdogGrace_s) {
    ::kill(w.pid, SIGKILL);
    w.killed_for_budget = true;
  }
}

void WorkerPool::Spawn(Worker& w) {
  Stop(w);
  int down[2], up[2];
  TRACER_CHECK(::pipe2(down, O_CLOEXEC) == 0 && ::pipe2(up, O_CLOEXEC) == 0);
  const pid_t pid = ::fork();
  TRACER_CHECK_MSG(pid >= 0, "fork failed: " << std::strerror(errno));
  if (pid == 0) {
    ::close(down[1]);
    ::close(up[0]);
    WorkerMain(down[0], up[1], work_, w.stage_slot);
  }
  ::close(down[0]);
  ::close(up[1]);
  w.pid = pid;
  w.to_child = down[1];
  w.from_child = up[0];
  w.inbox.clear();
}

void WorkerPool::Stop(Worker& w) {
  if (w.pid < 0) return;
  const std::int32_t quit = -1;
  WriteAll(w.to_child, &quit, sizeof quit);
  ::close(w.to_child);
  ::close(w.from_child);
  int status = 0;
  ::waitpid(w.pid, &status, 0);
  w.pid = -1;
}

// Pops the next task that is still to run; false when none is left.
bool WorkerPool::Next(std::deque<int>& queue, int& out) {
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    if (!still_to_run_ || still_to_run_(i)) {
      out = i;
      return true;
    }
  }
  return false;
}

void WorkerPool::Assign(Worker& w, int task) {
  w.task = task;
  w.started = Clock::now();
  w.killed_for_budget = false;
  w.inbox.clear();
  std::strncpy(w.stage_slot, "starting", kStageSlotSize - 1);
  const std::int32_t index = task;
  WriteAll(w.to_child, &index, sizeof index);  // a dead child shows up as EOF on its pipe
}

WorkerCrash WorkerPool::Reap(Worker& w) {
  int status = 0;
  ::waitpid(w.pid, &status, 0);
  ::close(w.to_child);
  ::close(w.from_child);
  w.pid = -1;
  WorkerCrash crash;
  crash.killed_for_budget = w.killed_for_budget;
  crash.exit = DescribeExit(status);
  crash.stage = std::string(w.stage_slot);
  crash.wall_time_s = std::chrono::duration<double>(Clock::now() - w.started).count();
  w.task = -1;
  return crash;
}

}  // namespace tracer

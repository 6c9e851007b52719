#pragma once
// Forked worker processes for the trial engine. Each worker runs tasks the
// parent hands it over a pipe and sends one message back per task. A worker
// that dies (signal, exit) or overruns the wall-clock budget by more than a
// grace period (a hang inside a plugin) is reaped or killed, its task is
// reported as a crash with the stage it was in, and a fresh worker takes
// the next task. Pipes are EINTR-safe; SIGPIPE is ignored while the pool runs.

#include <chrono>
#include <deque>
#include <functional>
#include <string>
#include <vector>

namespace tracer {

/// How a task's worker ended when it sent no message.
struct WorkerCrash {
  bool killed_for_budget = false;  ///< the watchdog killed it
  std::string exit;                ///< e.g. "killed by signal SIGSEGV (Segmentation fault)"
  std::string stage;               ///< what the worker said it was doing
  double wall_time_s = 0.0;        ///< from hand-over to the crash
};

class WorkerPool {
 public:
  /// Runs in the worker: does task `task`, keeps `stage_slot` (shared
  /// memory, kStageSlotSize bytes) naming what runs, returns the message.
  using Work = std::function<std::string(int task, char* stage_slot)>;

  /// `still_to_run(i)` is asked before task i is handed to a worker; false
  /// drops it. The watchdog kills a worker after budget_s + a grace period.
  WorkerPool(int jobs, Work work, double budget_s, std::function<bool(int)> still_to_run = {});
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Runs every task in `queue`; returns when all have finished.
  void Run(std::deque<int> queue, const std::function<void(int, std::string)>& on_message,
           const std::function<void(int, const WorkerCrash&)>& on_crash);

 private:
  struct Worker;
  void Spawn(Worker& w);
  void Stop(Worker& w);
  bool Next(std::deque<int>& queue, int& out);
  void Assign(Worker& w, int task);
  WorkerCrash Reap(Worker& w);
  void Watch(Worker& w);

  Work work_;
  double budget_s_;
  std::function<bool(int)> still_to_run_;
  std::vector<Worker> workers_;
  char* slots_ = nullptr;
  std::size_t slots_bytes_ = 0;
};

}  // namespace tracer

// libtracer_nmpc_ipopt_clock.so: cheap replacements for Ipopt 3.11's
// process clocks.
//
// Ipopt times every algorithm component (TimedTask Start/End) with
// Ipopt::CpuTime() and Ipopt::SysTime(), which call getrusage(): a system
// call. On the project's virtual machines these calls took about a third of
// an NMPC solve (perf, cpu-clock samples: __getrusage + pvm_irq_enable).
// Ipopt 3.11 has no switch to turn the statistics off (`timing_statistics`
// arrived in 3.14), but it calls both functions through its PLT, so a
// definition loaded before libipopt takes their place.
//
// The replacements read CLOCK_MONOTONIC (served by the vDSO, no system call).
// Ipopt uses these clocks only for its timing statistics and for
// `max_cpu_time`, which this plugin leaves at its default (1e6 s) and guards
// solves with the wall clock instead; both therefore keep working, measuring
// wall-clock instead of CPU time. This library must precede libipopt in the
// link line (tracer_nmpc_core does that); CallCount() lets a test confirm
// that Ipopt's own calls arrive here.

#include <time.h>

#include <atomic>

namespace {
std::atomic<long> g_calls{0};

double MonotonicSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

namespace Ipopt {

__attribute__((visibility("default"))) double CpuTime() {
  g_calls.fetch_add(1, std::memory_order_relaxed);
  return MonotonicSeconds();
}

__attribute__((visibility("default"))) double SysTime() {
  g_calls.fetch_add(1, std::memory_order_relaxed);
  return 0.0;  // only ever reported in statistics
}

}  // namespace Ipopt

extern "C" __attribute__((visibility("default"))) long tracer_nmpc_ipopt_clock_calls() {
  return g_calls.load(std::memory_order_relaxed);
}

// The sweep of `tracer run` (LoadSpec + RunSweep, the library the command
// calls) with a commit window the kill-and-resume test can aim at: every
// episode's rows wait DELAY_MS between their inserts and their commit, and
// the file MARKER exists exactly while they wait (ResultStore::
// ObserveCommits). Test-only: the hook lives here, not in the store.
//   kill_resume_runner SPEC DB MARKER DELAY_MS [--resume] [--set a.b=V ...]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/experiment/runner.h"
#include "core/plugin/registry.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s SPEC DB MARKER DELAY_MS [--resume] [--set a.b=V ...]\n", argv[0]);
    return 2;
  }
  const fs::path marker = argv[3];
  const int delay_ms = std::atoi(argv[4]);
  tracer::RunOptions o;
  o.db = argv[2];
  o.jobs = 2;
  std::vector<std::string> sets;
  for (int i = 5; i < argc; ++i) {
    if (std::strcmp(argv[i], "--resume") == 0) o.resume = true;
    else if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) sets.push_back(argv[++i]);
  }
  o.commit_observer.before = [&] {
    std::ofstream(marker) << ::getpid() << "\n";
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  };
  o.commit_observer.after = [&] { fs::remove(marker); };
  try {
    tracer::PluginRegistry registry;
    const tracer::ExperimentSpec spec = tracer::LoadSpec(argv[1], sets, registry);
    const tracer::RunSummary s = tracer::RunSweep(spec, registry, o);
    return s.unfinished > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

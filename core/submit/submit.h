#pragma once
// `tracer submit slurm`: writes (and with `now` submits) a Slurm job array
// that runs a sweep as N shards (the shard contract of `tracer run
// --task-index/--task-count`, docs/scaling.md) plus a merge job that depends
// on it; `local` writes a plain script that runs the shards with xargs -P and
// merges them, for machines without Slurm. A training spec gets one array
// per ARS iteration and a driver job. The spec is validated first so that a
// bad spec never reaches the queue.

#include <filesystem>
#include <string>
#include <vector>

namespace tracer {
class PluginRegistry;
}

namespace tracer::submit {

struct SubmitOptions {
  std::filesystem::path spec, out;
  std::string partition, time;  ///< checked here: a partition name; [D-]HH:MM:SS
  std::vector<std::string> sets;
  int tasks = 0;
  int cpus_per_task = 1;
  int parallel = 0;  ///< local: shards at a time (0 = the script's machine's cores)
  bool now = false;
  bool local = false;
};

struct SubmitResult {
  std::vector<std::string> lines;  ///< what happened, for the console
  int exit_code = 0;               ///< of the local script when it ran (`now` with `local`)
};

/// Validates the spec (InputError/ValidationError otherwise), writes the
/// scripts and the manifest into the output folder, and with `now` submits
/// them (sbatch) or runs the local script. Throws InputError for a folder
/// holding another submission's shards, too many tasks, or sbatch failures.
SubmitResult Submit(const SubmitOptions& options, PluginRegistry& registry);

}  // namespace tracer::submit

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

/// The counterfactual episodes of `tracer diagnose` over a study's database,
/// as planned by the caller (its dry run), so that a database the diagnosis
/// refuses never reaches the queue.
struct DiagnosisSubmission {
  std::filesystem::path db;            ///< the study's database
  std::vector<std::string> arguments;  ///< options every `tracer diagnose` of the scripts gets (the selection)
  std::string experiment, spec_hash;   ///< the diagnosed experiment
  int episodes = 0;                    ///< counterfactual episodes planned
};

/// As Submit, for a diagnosis (`tracer submit slurm --diagnose DB`): the
/// array's task I runs `tracer diagnose --task-index I` into shard_I.sqlite;
/// the merge job merges the shards (`tracer merge --several-experiments`)
/// and attributes every case over merged.sqlite into report/.
SubmitResult SubmitDiagnosis(const SubmitOptions& options, const DiagnosisSubmission& diagnosis);

}  // namespace tracer::submit

#include "core/submit/submit.h"

#include <fmt/core.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/experiment/runner.h"
#include "core/experiment/spec.h"
#include "core/learning/trainer.h"
#include "core/submit/scripts.h"

namespace tracer::submit {

namespace fs = std::filesystem;

namespace {

void WriteScript(const fs::path& out, const std::string& name, const std::string& text) {
  WriteFileUnder(out, name, text, "the submission script");
  ::chmod((out / name).c_str(), 0755);
}

/// Refuses a folder that holds shards of another spec or shard count: their
/// episodes would be resumed into the wrong partition or fail at the merge.
void CheckManifest(const fs::path& file, const nlohmann::json& manifest) {
  if (!fs::exists(file)) return;
  const nlohmann::json old = nlohmann::json::parse(json_io::ReadText(file, "the job manifest"), nullptr, false);
  if (old.is_discarded()) throw InputError(file.string() + ": unreadable; remove it or choose another --out");
  bool shards = false;
  for (const auto& e : fs::directory_iterator(file.parent_path()))
    if (e.path().extension() == ".sqlite") shards = true;
  if (!shards) return;
  if (old.value("spec_hash", "") != manifest["spec_hash"] || old.value("tasks", 0) != manifest["tasks"] ||
      old.value("kind", "sweep") != manifest["kind"])
    throw InputError(file.parent_path().string() + ": holds shards of another submission (spec " +
                     old.value("spec_hash", std::string("?")).substr(0, 12) + ", " +
                     std::to_string(old.value("tasks", 0)) + " tasks; now spec " +
                     manifest["spec_hash"].get<std::string>().substr(0, 12) + ", " +
                     std::to_string(manifest["tasks"].get<int>()) +
                     " tasks): choose another --out or remove its shards");
}

/// Runs a command through /bin/sh, returns its standard output; throws on a
/// non-zero exit. Every argument in `command` is ShellQuote'd by the caller.
std::string Capture(const std::string& command) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw InputError("cannot run: " + command);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = ::pclose(pipe);
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  if (rc == 127) throw InputError("sbatch not found on PATH (is Slurm installed? --local runs without it)");
  if (rc != 0) throw InputError("`" + command + "` failed (exit " + std::to_string(rc) + ")");
  return out;
}

/// `sbatch --parsable` prints "jobid" or "jobid;cluster".
std::string Sbatch(const std::string& args) {
  const std::string command = "sbatch --parsable " + args;
  const std::string output = Capture(command);
  std::smatch m;
  static const std::regex id(R"(^\s*([0-9]+)(;\S*)?\s*$)");
  if (!std::regex_match(output, m, id))
    throw InputError("`" + command + "`: expected a job id, found '" + output + "'");
  return m[1];
}

int RunLocal(const fs::path& script) {
  std::fflush(stdout);
  const int status = std::system(("/bin/bash " + ShellQuote(script.string())).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

void CheckSchedulerArguments(const SubmitOptions& o) {
  if (!o.partition.empty() && !std::regex_match(o.partition, std::regex(R"([A-Za-z0-9_.,-]+)")))
    throw InputError("--partition '" + o.partition + "': expected a partition name (letters, digits, _ . , -)");
  if (!o.time.empty() && !std::regex_match(o.time, std::regex(R"((\d+-)?\d+(:\d\d){0,2})")))
    throw InputError("--time '" + o.time + "': expected [D-]HH:MM:SS, MM:SS or minutes");
}

// What every plan shares: the scheduler settings, the tracer executable, the
// output folder (absolute) and the task count checked against `trials`.
void CompletePlan(const SubmitOptions& o, const std::string& noun, const std::string& unit, ScriptPlan& p) {
  p.tasks = o.tasks;
  p.cpus_per_task = o.cpus_per_task;
  p.partition = o.partition;
  p.time = o.time;
  p.parallel = o.parallel;
  if (const char* env = std::getenv("TRACER_PLUGIN_PATH")) p.plugin_path = env;
  if (p.tasks < 1 || p.tasks > p.trials)
    throw InputError(fmt::format("--tasks {}: the {} has only {} {}; use 1 to {} tasks", p.tasks, noun, p.trials,
                                 unit, std::max(p.trials, 1)));
  std::error_code ec;
  p.tracer = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("cannot find the tracer executable (/proc/self/exe): " + ec.message());
  const fs::path out =
      o.out.empty() ? fs::path("results") / ((o.local ? "local_" : "slurm_") + Slug(p.name)) : o.out;
  p.out = fs::absolute(out).lexically_normal();
  if (p.out.filename().empty()) p.out = p.out.parent_path();  // "dir/" -> "dir"
  // #SBATCH lines are not shell-parsed and '%' is a file-name pattern there.
  if (!o.local && std::regex_search(p.out.string(), std::regex(R"([\s%\x01-\x1f\x7f])")))
    throw InputError("--out " + p.out.string() + ": a Slurm output folder must not contain spaces, '%' or control characters");
}

// The plan of the submission: spec validated, sizes known, paths absolute.
ScriptPlan MakePlan(const SubmitOptions& o, PluginRegistry& registry, bool& training) {
  training = DetectSpecKind(o.spec) == SpecKind::kTraining;
  const ExperimentSpec spec = LoadSpec(o.spec, o.sets, registry, training ? SpecKind::kTraining : SpecKind::kExperiment);
  ScriptPlan p;
  p.name = spec.name;
  p.hash = spec.hash;
  p.sets = o.sets;
  if (training) {
    const learning::TrainingOptions t = learning::ParseTrainingOptions(spec);
    p.trials = static_cast<int>(2 * t.directions * t.episodes_per_direction);
    p.iterations = static_cast<int>(t.iterations);
  } else {
    p.trials = static_cast<int>(ExpandTrials(spec, {}, {}).size());
  }
  p.spec = fs::canonical(o.spec);
  CompletePlan(o, training ? "training population" : "sweep", training ? "rollouts per iteration" : "trials", p);
  return p;
}

// Writes the manifest and the scripts; with `now`, runs the local script or
// (Slurm) `submit_now`; without, prints `hint`. `what` says what the shards hold.
SubmitResult Launch(const SubmitOptions& o, const ScriptPlan& p, const nlohmann::json& manifest,
                    const std::map<std::string, std::string>& scripts, const std::string& what,
                    const std::string& hint, const std::function<void(SubmitResult&)>& submit_now) {
  fs::create_directories(p.out / "logs");
  const fs::path manifest_file = p.out / "submission.json";
  CheckManifest(manifest_file, manifest);
  WriteFileUnder(p.out, "submission.json", manifest.dump(2) + "\n", "the job manifest");
  for (const auto& [name, text] : scripts) WriteScript(p.out, name, text);

  SubmitResult r;
  std::string files;
  for (const auto& [name, text] : scripts) files += (files.empty() ? "" : ", ") + name;
  r.lines.push_back(fmt::format("wrote {} in {}: {}", files, p.out.string(), what));
  if (o.local) {
    const fs::path script = p.out / "run_local.sh";
    if (!o.now) {
      r.lines.push_back("run it with: " + script.string());
      return r;
    }
    r.exit_code = RunLocal(script);
    return r;
  }
  if (!o.now) {
    r.lines.push_back(hint);
    return r;
  }
  submit_now(r);
  return r;
}

// The sweep's and the diagnosis's Slurm submission: the array, then the
// merge as a job that starts when every task of the array has succeeded.
SubmitResult LaunchArray(const SubmitOptions& o, const ScriptPlan& p, const nlohmann::json& manifest,
                         const std::string& what) {
  return Launch(o, p, manifest, SweepScripts(p, o.local), what, "submit with: " + (p.out / "submit.sh").string(),
                [&](SubmitResult& r) {
                  const std::string array_id = Sbatch(ShellQuote((p.out / "array.sbatch").string()));
                  const std::string merge_id = Sbatch("--dependency=afterok:" + array_id + " " +
                                                      ShellQuote((p.out / "merge.sbatch").string()));
                  r.lines.push_back(fmt::format("submitted array job {} (tasks 0-{}) and merge job {} (afterok:{})",
                                                array_id, p.tasks - 1, merge_id, array_id));
                  r.lines.push_back("array_job_id=" + array_id);
                  r.lines.push_back("merge_job_id=" + merge_id);
                });
}

}  // namespace

SubmitResult Submit(const SubmitOptions& o, PluginRegistry& registry) {
  CheckSchedulerArguments(o);
  bool training = false;
  const ScriptPlan p = MakePlan(o, registry, training);
  const nlohmann::json manifest = {{"experiment", p.name},     {"spec", p.spec.string()}, {"spec_hash", p.hash},
                                   {"overrides", p.sets},      {"tasks", p.tasks},        {"trials", p.trials},
                                   {"tracer", p.tracer.string()}, {"mode", o.local ? "local" : "slurm"},
                                   {"kind", training ? "training" : "sweep"}};
  if (!training)
    return LaunchArray(o, p, manifest, fmt::format("{} trials of '{}' in {} shards", p.trials, p.name, p.tasks));
  const fs::path driver = p.out / "train_driver.sbatch";
  return Launch(o, p, manifest, TrainingScripts(p, o.local),
                fmt::format("{} iterations of '{}', each population of {} rollouts as {} tasks", p.iterations, p.name,
                            p.trials, p.tasks),
                "submit the driver with: sbatch " + driver.string() + "   (or run it: bash ...)",
                [&](SubmitResult& r) {
                  const std::string id = Sbatch(ShellQuote(driver.string()));
                  r.lines.push_back("submitted training driver job " + id);
                  r.lines.push_back("driver_job_id=" + id);
                });
}

SubmitResult SubmitDiagnosis(const SubmitOptions& o, const DiagnosisSubmission& d) {
  CheckSchedulerArguments(o);
  ScriptPlan p;
  p.name = d.experiment + ".diagnose";
  p.hash = d.spec_hash;
  p.trials = d.episodes;
  p.study_db = fs::canonical(d.db);
  p.diagnose_args = d.arguments;
  CompletePlan(o, "diagnosis",
               d.episodes > 0 ? "counterfactual episodes" : "counterfactual episodes (no preference was lost)", p);
  const nlohmann::json manifest = {{"experiment", d.experiment}, {"study_db", p.study_db.string()},
                                   {"spec_hash", p.hash},        {"diagnose_args", d.arguments},
                                   {"tasks", p.tasks},           {"trials", p.trials},
                                   {"tracer", p.tracer.string()}, {"mode", o.local ? "local" : "slurm"},
                                   {"kind", "diagnosis"}};
  return LaunchArray(o, p, manifest,
                     fmt::format("{} counterfactual episodes of the diagnosis of '{}' in {} shards", p.trials,
                                 d.experiment, p.tasks));
}

}  // namespace tracer::submit

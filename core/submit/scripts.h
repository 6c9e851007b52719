#pragma once
// The scripts `tracer submit slurm` writes, rendered from the templates in
// core/submit/templates/ (compiled in). Every value that comes from the
// user (paths, names, --set overrides) reaches a script only through
// ShellQuote (code) or CommentText (comments), so no byte of it can run.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tracer::submit {

/// Everything the generated scripts need, resolved to absolute paths.
struct ScriptPlan {
  std::filesystem::path tracer, spec, out;
  /// A diagnosis (SweepScripts with these set): the study's database and the
  /// options every `tracer diagnose` of the scripts gets; `spec` is unused.
  std::filesystem::path study_db;
  std::vector<std::string> diagnose_args;
  std::string name, hash;
  std::vector<std::string> sets;
  int tasks = 0;
  int trials = 0;      ///< a sweep's trials; a training iteration's rollouts
  int iterations = 0;  ///< a training spec's training.iterations (0 for a sweep)
  int cpus_per_task = 1;
  std::string partition, time;  ///< validated by the caller: [A-Za-z0-9_.,-]+ and [D-]HH:MM:SS
  int parallel = 0;             ///< --local: shards at a time (0 = the machine's cores)
  std::string plugin_path;      ///< TRACER_PLUGIN_PATH at submission (empty = unset)
};

/// POSIX-shell single quoting: safe for any byte string.
std::string ShellQuote(const std::string& s);
/// A value for a `#` comment line: single-quoted, with every control byte
/// (newline included) written as \xHH so that it cannot end the comment.
std::string CommentText(const std::string& s);
/// A name as it may appear in a folder or Slurm job name.
std::string Slug(const std::string& s);

/// Replaces each {{KEY}} of `text` by vars.at(KEY); an unknown key is an
/// InvariantError (a template and its caller disagree).
std::string Render(std::string_view text, const std::map<std::string, std::string>& vars);

/// File name -> text of the scripts of a sweep (array.sbatch, merge.sbatch,
/// submit.sh) or with `local` run_local.sh — of a diagnosis when
/// `p.study_db` is set (its shards run `tracer diagnose --task-index`, the
/// merge is followed by the attribution); of a training spec
/// (evaluate.sbatch, train_driver.sbatch) or with `local` run_local.sh.
std::map<std::string, std::string> SweepScripts(const ScriptPlan& p, bool local);
std::map<std::string, std::string> TrainingScripts(const ScriptPlan& p, bool local);

}  // namespace tracer::submit

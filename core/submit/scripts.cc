#include "core/submit/scripts.h"

#include <fmt/core.h>

#include <cctype>

#include "core/common/check.h"
#include "core/submit/templates.h"

namespace tracer::submit {

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string CommentText(const std::string& s) {
  std::string out;
  for (const char ch : ShellQuote(s)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02X}", c);
    else out += ch;
  }
  return out;
}

std::string Slug(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out.empty() ? "spec" : out;
}

std::string Render(std::string_view text, const std::map<std::string, std::string>& vars) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t open = text.find("{{", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = text.find("}}", open);
    TRACER_CHECK_MSG(close != std::string_view::npos, "unterminated {{ in a script template");
    const std::string key(text.substr(open + 2, close - open - 2));
    const auto it = vars.find(key);
    TRACER_CHECK_MSG(it != vars.end(), "script template needs {{" << key << "}}");
    out.append(text.substr(at, open - at));
    out += it->second;
    at = close + 2;
  }
  out.append(text.substr(at));
  return out;
}

namespace {

namespace t = templates;

// The variables every template may use.
std::map<std::string, std::string> Vars(const ScriptPlan& p) {
  std::string sets;
  for (const std::string& s : p.sets) sets += " --set " + ShellQuote(s);
  const bool diagnosis = !p.study_db.empty();
  std::string diagnose_args;
  for (const std::string& s : p.diagnose_args) diagnose_args += " " + ShellQuote(s);
  std::string sbatch_common;
  if (!p.partition.empty()) sbatch_common += "#SBATCH --partition=" + p.partition + "\n";
  if (!p.time.empty()) sbatch_common += "#SBATCH --time=" + p.time + "\n";
  sbatch_common += "#SBATCH --chdir=" + p.out.string() + "\n";
  std::map<std::string, std::string> v = {
      {"TRACER", ShellQuote(p.tracer.string())},
      {"SPEC", ShellQuote(p.spec.string())},
      {"INPUT_VARS", diagnosis ? "STUDY_DB=" + ShellQuote(p.study_db.string()) + "\nDIAGNOSE_ARGS=(" + diagnose_args +
                                     " )\n"
                               : "SPEC=" + ShellQuote(p.spec.string()) + "\nSETS=(" + sets + " )\n"},
      {"SHARD_FUNCTION", std::string(diagnosis ? t::k_shard_diagnose_sh : t::k_shard_sweep_sh)},
      {"SUBJECT", diagnosis ? "the diagnosis of experiment " + CommentText(p.name) + " in " +
                                  CommentText(p.study_db.string())
                            : "experiment " + CommentText(p.name) + " (spec " + p.hash.substr(0, 12) + ")"},
      {"UNITS", diagnosis ? "counterfactual episodes" : "trials"},
      {"MERGE_FLAGS", diagnosis ? "--several-experiments " : ""},
      {"AFTER_MERGE", diagnosis ? "  diagnose_merged\n" : ""},
      {"AFTER_MERGE_COMMENT", diagnosis ? ", then attributes every case over it into report/" : ""},
      {"OUT", ShellQuote(p.out.string())},
      {"OUT_RAW", p.out.string()},  // #SBATCH lines only; the caller refuses spaces, '%' and control bytes
      {"TASKS", std::to_string(p.tasks)},
      {"TASK_MAX", std::to_string(p.tasks - 1)},
      {"TRIALS", std::to_string(p.trials)},
      {"ITERATIONS", std::to_string(p.iterations)},
      {"CPUS", std::to_string(p.cpus_per_task)},
      {"SETS", sets},
      {"PLUGIN_PATH", p.plugin_path.empty() ? "" : "export TRACER_PLUGIN_PATH=" + ShellQuote(p.plugin_path)},
      {"NAME_COMMENT", CommentText(p.name)},
      {"HASH", p.hash.substr(0, 12)},
      {"JOB_NAME", "tracer-" + Slug(p.name)},
      {"SBATCH_COMMON", sbatch_common},
      {"PARALLEL_LINE", p.parallel > 0 ? fmt::format("PARALLEL=${{TRACER_PARALLEL:-{}}}", p.parallel)
                                       : "PARALLEL=${TRACER_PARALLEL:-$(nproc)}"},
  };
  v["HEADER"] = Render(t::k_header_sh, v);
  v["MERGE_FUNCTION"] = Render(t::k_merge_function_sh, v);
  v["TRAIN_FUNCTIONS"] = Render(t::k_train_functions_sh, v);
  return v;
}

std::string ArrayHeader(std::map<std::string, std::string> v, const std::string& job_name, const char* log_pattern) {
  v["JOB_NAME"] = job_name;
  v["LOG_PATTERN"] = log_pattern;
  return Render(t::k_array_header_sbatch, v);
}

}  // namespace

std::map<std::string, std::string> SweepScripts(const ScriptPlan& p, bool local) {
  auto v = Vars(p);
  if (local) return {{"run_local.sh", Render(t::k_run_local_sh, v)}};
  v["ARRAY_HEADER"] = ArrayHeader(v, v["JOB_NAME"], "shard_%a_job%A.out");
  return {{"array.sbatch", Render(t::k_array_sbatch, v)},
          {"merge.sbatch", Render(t::k_merge_sbatch, v)},
          {"submit.sh", Render(t::k_submit_sh, v)}};
}

std::map<std::string, std::string> TrainingScripts(const ScriptPlan& p, bool local) {
  auto v = Vars(p);
  if (local) return {{"run_local.sh", Render(t::k_train_run_local_sh, v)}};
  v["ARRAY_HEADER"] = ArrayHeader(v, v["JOB_NAME"] + "-eval", "eval_%a_job%A.out");
  return {{"evaluate.sbatch", Render(t::k_train_evaluate_sbatch, v)},
          {"train_driver.sbatch", Render(t::k_train_driver_sbatch, v)}};
}

}  // namespace tracer::submit

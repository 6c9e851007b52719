#include "core/experiment/fixed_baseline.h"


#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/common/sha256.h"
#include "core/experiment/spec.h"
#include "core/layers/theta.h"
#include "core/records/role.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer {

namespace fs = std::filesystem;
using nlohmann::json;

json FixedBaselineSpec(const json& training_spec, const fs::path& policy) {
  json doc = training_spec;
  // The same contexts, task and Execution as training; one condition with
  // the training spec's layers, Balanced preference and the policy.
  // Named after its role (the name keys the cache of rollouts: keep it).
  json condition = {{"name", RoleName(Role::kBalanced)}, {"preference", {1.0 / 3, 1.0 / 3, 1.0 / 3}}};
  for (const char* layer : {"objective", "interaction", "strategy"}) {
    if (doc.contains(layer)) condition[layer] = doc[layer];
    doc.erase(layer);
  }
  if (condition.contains("strategy") && condition["strategy"].is_object())
    condition["strategy"]["params"]["file"] = fs::absolute(policy).string();
  doc.erase("training");
  doc["name"] = doc.value("name", std::string("train")) + "_fixed_baseline";
  // The rollouts are cached in a database under this spec; naming the
  // policy's contents here keys the cache on them, so a retrained policy
  // gets its own rollouts instead of resuming another policy's.
  doc["description"] = "Balanced rollouts of the policy with sha256 " + Sha256FileHex(fs::absolute(policy)) +
                       " on the training contexts (tracer baseline fixed)";
  doc["conditions"] = json::array({condition});
  return doc;
}

std::string FixedCommandFileProblem(const fs::path& path) {
  if (const std::string p = InputFileProblem(path); !p.empty()) return p;
  const json j = json::parse(json_io::ReadText(path, "the Fixed command"), nullptr, false);
  for (const char* key : {"v_x_mps", "omega_z_radps", "body_height_m", "provenance"})
    if (!j.is_object() || !j.contains(key)) return std::string("not a Fixed command: no \"") + key + "\"";
  return {};
}

FixedCommand DeriveFixedCommand(const FixedBaselineOptions& o, PluginRegistry& registry) {
  const std::string spec_file = o.training_spec.string();
  const json training = json_io::ParseText(json_io::ReadText(o.training_spec, "the training spec"), spec_file, "a training spec");
  if (!training.is_object()) json_io::Bad(spec_file, "", "a JSON object (a training spec)", training);
  const fs::path db = o.db.empty() ? fs::path("results/fixed_baseline.sqlite") : o.db;
  const fs::path out_file = o.out.empty() ? fs::absolute(o.policy).parent_path() / "fixed_command.json" : o.out;
  // Before any rollout: the command may not replace an input or a file of
  // another kind.
  CheckOutputFile(out_file, {"the Fixed command", {o.training_spec, o.policy, db}, FixedCommandFileProblem});
  // Validated as if it were the training spec's file: relative paths resolve
  // against its folder and messages name it; nothing is written beside it.
  const ExperimentSpec spec = LoadSpecText(FixedBaselineSpec(training, o.policy).dump(2), o.training_spec, {}, registry);
  RunOptions run;
  run.db = db;
  run.jobs = o.jobs;
  run.resume = true;
  run.on_progress = o.on_progress;
  const RunSummary s = RunSweep(spec, registry, run);

  auto store = ResultStore::Open(run.db, ResultStore::Access::kReadOnly);
  const MeanAction mean = store->MeanActionOfFinishedEpisodes(s.experiment_id);
  if (mean.n_decisions == 0) throw InputError(run.db.string() + ": no finished Balanced episode to average");
  FixedCommand out;
  out.n_decisions = mean.n_decisions;
  out.out = out_file;
  out.file = {{"provenance",
               {{"definition", "mean Balanced command over every decision of the training contexts (paper IV-A)"},
                {"policy_file", o.policy.string()},
                {"policy_sha256", Sha256FileHex(fs::absolute(o.policy))},
                {"training_spec", o.training_spec.string()},
                {"rollout_spec_hash", spec.hash},
                {"database", run.db.string()},
                {"n_decisions", mean.n_decisions},
                {"n_episodes", mean.n_episodes},
                {"failed_episodes", s.unfinished},
                {"git_commit", TRACER_GIT_COMMIT}}}};
  // Every component the policy commands, the gait ones of a policy with
  // gait authority included, so the baseline differs from the policy only
  // in not adapting.
  for (const ThetaComponent& c : kThetaComponents)
    if (const std::optional<double> v = c.get(mean.theta)) out.file[std::string(c.name)] = *v;
  WriteFileAtomically(out.out, out.file.dump(2) + "\n", "the Fixed command");
  return out;
}

}  // namespace tracer

// `tracer baseline fixed`: the paper's Fixed baseline — a constant command
// equal to the mean Balanced command over the training contexts (IV-A). It
// runs the trained policy with β_bal on the training spec's contexts, takes
// the mean Θ over every decision of those episodes, and writes it with its
// provenance for the `constant` Strategy's `file` parameter.

#include <fmt/core.h>
#include <unistd.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/cli/commands.h"
#include "core/common/error.h"
#include "core/common/sha256.h"
#include "core/experiment/runner.h"
#include "core/plugin/registry.h"
#include "core/store/result_store.h"

namespace tracer::cli {

namespace fs = std::filesystem;
using nlohmann::json;

void AddBaselineCommand(CLI::App& app, Action& action) {
  auto* baseline = app.add_subcommand("baseline", "Compute baselines from trained policies");
  baseline->require_subcommand(1);
  auto* fixed = baseline->add_subcommand("fixed", "Mean Balanced command of a policy over the training contexts");
  struct Args {
    std::string training_spec, policy, out, db;
    int jobs = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  };
  auto a = std::make_shared<Args>();
  fixed->add_option("--spec", a->training_spec, "Training spec (its contexts, task, execution)")->required();
  fixed->add_option("--policy", a->policy, "Trained policy file")->required();
  fixed->add_option("--out", a->out, "Output JSON (default: fixed_command.json beside the policy)");
  fixed->add_option("--db", a->db, "Database of the Balanced rollouts (default results/fixed_baseline.sqlite)");
  fixed->add_option("-j,--jobs", a->jobs, "Worker processes")->check(CLI::Range(0, 256));
  fixed->callback([&action, a] {
    action = [a]() -> int {
      std::ifstream in(a->training_spec);
      if (!in) throw InputError(a->training_spec + ": cannot read training spec");
      json doc = json::parse(in, nullptr, false);
      if (doc.is_discarded() || !doc.is_object()) throw InputError(a->training_spec + ": not a JSON object");
      // The same contexts, task and Execution as training, one Balanced condition.
      doc.erase("training");
      doc["name"] = doc.value("name", std::string("train")) + "_fixed_baseline";
      const fs::path policy = fs::absolute(a->policy);
      doc["conditions"] = json::array(
          {{{"name", "balanced"},
            {"objective", {{"plugin", "anchor"}, {"params", {{"beta", {1.0 / 3, 1.0 / 3, 1.0 / 3}}}}}},
            {"strategy", {{"plugin", "policy"}, {"params", {{"file", policy.string()}}}}}}});
      const fs::path derived = fs::path(a->training_spec).parent_path() / ".fixed_baseline_spec.json";
      std::ofstream(derived) << doc.dump(2);
      PluginRegistry registry;
      const ExperimentSpec spec = LoadSpec(derived, {}, registry);
      fs::remove(derived);
      RunOptions opt;
      opt.db = a->db.empty() ? fs::path("results/fixed_baseline.sqlite") : fs::path(a->db);
      opt.jobs = a->jobs;
      opt.resume = true;
      const RunSummary s = RunSweep(spec, registry, opt);
      auto store = ResultStore::Open(opt.db, ResultStore::Access::kReadOnly);
      const QueryResult q = store->Query(
          "SELECT avg(d.v_x_mps), avg(d.omega_z_radps), avg(d.body_height_m), count(*), count(DISTINCT d.episode_id) "
          "FROM v_decision d JOIN v_episode e USING (episode_id) WHERE e.experiment = :e AND e.status = 'done'",
          {{":e", spec.name}});
      const auto& r = q.rows.at(0);
      if (std::get<std::int64_t>(r[3]) == 0) throw InputError("no completed Balanced episode to average");
      json out = {{"v_x_mps", std::get<double>(r[0])},
                  {"omega_z_radps", std::get<double>(r[1])},
                  {"body_height_m", std::get<double>(r[2])},
                  {"provenance",
                   {{"definition", "mean Balanced command over every decision of the training contexts (paper IV-A)"},
                    {"policy_file", a->policy},
                    {"policy_sha256", Sha256FileHex(policy)},
                    {"training_spec", a->training_spec},
                    {"rollout_spec_hash", spec.hash},
                    {"database", opt.db.string()},
                    {"n_decisions", std::get<std::int64_t>(r[3])},
                    {"n_episodes", std::get<std::int64_t>(r[4])},
                    {"failed_episodes", s.failed},
                    {"git_commit", TRACER_GIT_COMMIT}}}};
      const fs::path out_file = a->out.empty() ? policy.parent_path() / "fixed_command.json" : fs::path(a->out);
      std::ofstream(out_file) << out.dump(2) << "\n";
      fmt::print("Fixed command v_x = {:.4f} m/s, omega_z = {:.4f} rad/s, h_body = {:.4f} m over {} decisions -> {}\n",
                 out["v_x_mps"].get<double>(), out["omega_z_radps"].get<double>(), out["body_height_m"].get<double>(),
                 std::get<std::int64_t>(r[3]), out_file.string());
      return 0;
    };
  });
}

}  // namespace tracer::cli

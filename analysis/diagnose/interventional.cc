#include "analysis/diagnose/interventional.h"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "analysis/calibration/calibration.h"
#include "analysis/common/cells.h"
#include "analysis/common/rows.h"
#include "analysis/common/stored_run.h"
#include "analysis/common/text.h"
#include "analysis/diagnose/diagnose.h"
#include "analysis/sql_sources.h"
#include "core/calibration/outcome.h"
#include "core/common/error.h"
#include "core/experiment/runner.h"
#include "core/layers/messages.h"
#include "core/store/result_store.h"

namespace tracer::analysis {

namespace {

using nlohmann::json;
using Key = std::pair<std::string, std::string>;  // (condition, context)

// The preference a condition stands for: its η when that is not Balanced,
// else the anchor β of its anchor role (the Table I anchors leave η
// Balanced and put the objective in β); none for the reference and baselines.
std::optional<std::array<double, 3>> PreferenceOf(const Study& study, const std::string& condition) {
  if (const auto it = study.eta.find(condition); it != study.eta.end() && !IsBalanced(it->second))
    return it->second;
  switch (study.RoleOf(condition)) {
    case Role::kMotion: return kConditioningAnchors[1];
    case Role::kStability: return kConditioningAnchors[2];
    case Role::kEnergy: return kConditioningAnchors[3];
    default: return std::nullopt;
  }
}

struct CellEpisodes {
  std::vector<std::int64_t> ids;
  int failed = 0;
  std::string failure;  ///< the first failed episode's reason
};

std::map<Key, CellEpisodes> EpisodesOf(ResultStore& store, std::int64_t experiment_id) {
  std::map<Key, CellEpisodes> out;
  for (const QueryRows::Row row : RunQuery(store, sql::k_cell_episodes_sql, {{":experiment_id", experiment_id}})) {
    CellEpisodes& c = out[{row.Text("condition"), row.Text("context")}];
    c.ids.push_back(row.Int("episode_id"));
    if (row.Text("status") != "done") {
      ++c.failed;
      if (c.failure.empty()) c.failure = row.Text("status") + ": " + row.Text("failure_reason");
    }
  }
  return out;
}

const ConditionSpec& ConditionNamed(const ExperimentSpec& spec, const std::string& name) {
  return *std::find_if(spec.conditions.begin(), spec.conditions.end(),
                       [&](const ConditionSpec& k) { return k.name == name; });
}

// A counterfactual of condition `c`: its JSON with `layer` replaced by
// `choice`, renamed, without a role, drawing its episode seeds as `c` does.
json SwappedCondition(const ConditionSpec& c, const std::string& name, const std::string& layer, const json& choice) {
  json k = c.json;
  k["name"] = name;
  k.erase("role");
  k["seed_as"] = c.seed_name;
  k[layer] = choice;
  return k;
}

// The Execution reference: the nmpc with a longer horizon and a higher
// re-solve rate over the spec's nmpc parameters.
json ReferenceExecution(const ExperimentSpec& spec, const InterventionOptions& o) {
  json params = spec.execution.plugin == "nmpc" && spec.execution.params.is_object() ? spec.execution.params
                                                                                     : json::object();
  params["horizon_stages"] = o.reference_horizon_stages;
  params["mpc_rate_hz"] = o.reference_mpc_rate_hz;
  return {{"plugin", "nmpc"}, {"params", params}};
}

std::string JoinIds(const std::vector<std::int64_t>& ids) {
  std::string o;
  for (std::size_t i = 0; i < ids.size(); ++i) o += (i ? ", " : "") + std::to_string(ids[i]);
  return o.empty() ? "—" : o;
}

// What a counterfactual condition is to be: its name, what it stands for,
// and the layer choice that replaces the case's.
struct Planned {
  std::string name, description;
  json choice;
};

struct PlannedSwap {
  Swap swap;
  std::vector<Planned> planned;
};

std::vector<PlannedSwap> PlanSwaps(const ExperimentSpec& spec, const ConditionSpec& c, const std::array<double, 3>& eta,
                                   const InterventionOptions& o) {
  std::vector<PlannedSwap> out;
  const std::string base = c.name + ".";
  {  // Objective: the best β for η among η and the four anchors.
    PlannedSwap p;
    p.swap.layer = "objective";
    p.swap.reference = "the best β for η among η, β_bal, β_M, β_S, β_E (anchor)";
    std::vector<std::array<double, 3>> betas = {eta};
    for (const auto& a : kConditioningAnchors)
      if (std::find(betas.begin(), betas.end(), a) == betas.end()) betas.push_back(a);
    for (std::size_t k = 0; k < betas.size(); ++k)
      p.planned.push_back({base + "objective." + std::to_string(k), "β = " + FormatTriple(betas[k]),
                           {{"plugin", "anchor"}, {"params", {{"beta", betas[k]}}}}});
    out.push_back(std::move(p));
  }
  {  // Interaction: the history model of the condition's own model file.
    PlannedSwap p;
    p.swap.layer = "interaction";
    const std::string file = c.interaction.params.value("file", "");
    p.swap.reference = "the history plugin over the condition's model file";
    const json reference = {{"plugin", "history"}, {"params", {{"file", file}}}};
    if (file.empty()) {
      p.swap.applicable = false;
      p.swap.not_applicable = "the condition's Interaction (" + c.interaction.plugin + ") reads no model file";
    } else if (c.interaction.plugin == "history" && c.interaction.params == reference["params"]) {
      p.swap.applicable = false;
      p.swap.not_applicable = "the condition runs the reference Interaction already";
    } else {
      p.swap.reference = "history over " + file;
      p.planned.push_back({base + "interaction.0", "history over " + file, reference});
    }
    out.push_back(std::move(p));
  }
  {  // Strategy: the best steered constant command of the grid.
    PlannedSwap p;
    p.swap.layer = "strategy";
    p.swap.reference = "the best steered constant command of v_x × swing apex, h_body 0.28 m";
    int k = 0;
    for (double v : o.grid_v_x_mps)
      for (double s : o.grid_swing_height_m)
        p.planned.push_back(
            {base + "strategy." + std::to_string(k++), fmt::format("steered v_x {:.2f} m/s, swing apex {:.2f} m", v, s),
             {{"plugin", "steered"},
              {"params", {{"v_x_mps", v}, {"swing_height_m", s}, {"body_height_m", 0.28}}}}});
    out.push_back(std::move(p));
  }
  {  // Execution: the nmpc with a longer horizon and a higher re-solve rate.
    PlannedSwap p;
    p.swap.layer = "execution";
    const json reference = ReferenceExecution(spec, o);
    p.swap.reference = fmt::format("nmpc, {} stages at {:g} Hz", o.reference_horizon_stages, o.reference_mpc_rate_hz);
    if (c.execution.plugin == "nmpc" && c.execution.params == reference["params"]) {
      p.swap.applicable = false;
      p.swap.not_applicable = "the condition runs the reference Execution already";
    } else {
      p.planned.push_back({base + "execution.0", p.swap.reference, reference});
    }
    out.push_back(std::move(p));
  }
  return out;
}

struct PlannedCase {
  InterventionCase result;
  std::vector<PlannedSwap> swaps;
};

// The counterfactual experiment of one context: the run's spec with that
// context alone and, for each case there, one condition per candidate —
// the case's condition with one layer replaced, no role, drawing its
// episode seeds as the case's condition does.
json CounterfactualSpec(const ExperimentSpec& spec, const std::string& context,
                        const std::vector<const PlannedCase*>& cases) {
  json doc = spec.effective;
  doc["name"] = spec.name + ".diagnose." + context;
  doc["description"] = "Counterfactual episodes of tracer diagnose: the lost cases of experiment '" + spec.name +
                       "' on context '" + context + "', one layer swapped per condition.";
  json contexts = json::array();
  for (const json& c : spec.effective.at("contexts"))
    if (c.value("name", "") == context) contexts.push_back(c);
  doc["contexts"] = contexts;
  doc.erase("condition_defaults");
  json conditions = json::array();
  for (const PlannedCase* pc : cases) {
    const ConditionSpec& c = ConditionNamed(spec, pc->result.condition);
    for (const PlannedSwap& s : pc->swaps)
      for (const Planned& p : s.planned) conditions.push_back(SwappedCondition(c, p.name, s.swap.layer, p.choice));
  }
  doc["conditions"] = conditions;
  return doc;
}

// The layer whose plugin is an injected fault (plugins/*/fault_*), or "".
std::string InjectedLayer(const ConditionSpec& c) {
  const std::pair<const char*, const PluginChoice*> layers[] = {
      {"objective", &c.objective}, {"interaction", &c.interaction}, {"strategy", &c.strategy},
      {"execution", &c.execution}};
  for (const auto& [layer, choice] : layers)
    if (choice->plugin.rfind("fault_", 0) == 0) return layer;
  return "";
}

// Attribution: the highest layer whose swap alone recovered the preference;
// a failed counterfactual episode anywhere leaves the case undecided.
std::string Attribute(const std::vector<Swap>& swaps) {
  for (const Swap& s : swaps)
    if (s.undecided) return "undecided";
  for (const Swap& s : swaps)
    if (s.recovered) return s.layer;
  return "none";
}

}  // namespace

const std::vector<std::string>& DiagnosedLayers() {
  static const std::vector<std::string> kLayers = {"objective", "interaction", "strategy", "execution"};
  return kLayers;
}

InterventionalDiagnosis RunInterventionalDiagnosis(const InterventionOptions& options, PluginRegistry& registry) {
  InterventionalDiagnosis out;
  out.db = options.db.string();
  out.out_db = options.out_db.string();
  out.dry_run = options.dry_run;
  out.task_index = options.task_index;
  out.task_count = options.task_count;
  const bool sharded = options.task_count > 1;
  if (options.task_index < 0 || options.task_index >= options.task_count)
    throw InputError(fmt::format("--task-index {}: expected 0 to {} (--task-count {})", options.task_index,
                                 options.task_count - 1, options.task_count));
  auto store = ResultStore::Open(options.db, ResultStore::Access::kReadOnly);
  out.experiment = SelectExperiment(*store, options.selector);
  const Study study = LoadStudy(*store, out.experiment);
  const std::string& balanced =
      study.RequireRole(Role::kBalanced, "the diagnosis measures every preference against it");
  for (const std::string& c : options.conditions)
    if (std::find(study.conditions.begin(), study.conditions.end(), c) == study.conditions.end())
      throw InputError(fmt::format("{}: experiment '{}' has no condition '{}'", out.db, out.experiment.name, c));
  for (const std::string& c : options.contexts)
    if (std::find(study.contexts.begin(), study.contexts.end(), c) == study.contexts.end())
      throw InputError(fmt::format("{}: experiment '{}' has no context '{}'", out.db, out.experiment.name, c));
  const StoredRun run = LoadStoredRun(*store, out.db, out.experiment.id);
  const ExperimentSpec spec = LoadRunSpec(*store, out.db, run, options.spec, registry);
  const std::map<Key, CellEpisodes> episodes = EpisodesOf(*store, out.experiment.id);
  const auto wanted = [](const std::vector<std::string>& subset, const std::string& name) {
    return subset.empty() || std::find(subset.begin(), subset.end(), name) != subset.end();
  };

  // The lost cases; and, by (condition, context), whether each examined
  // cell kept its preference (the injected-fault validation reads it).
  std::vector<PlannedCase> planned;
  std::map<Key, bool> kept;
  bool any_preference = false;
  for (const std::string& condition : study.conditions) {
    if (condition == balanced || !wanted(options.conditions, condition)) continue;
    const std::optional<std::array<double, 3>> eta = PreferenceOf(study, condition);
    if (!eta) continue;
    any_preference = true;
    const ConditionSpec& cspec = ConditionNamed(spec, condition);
    for (const std::string& context : study.contexts) {
      if (!wanted(options.contexts, context)) continue;
      const auto& row = study.cells.at(context);
      const auto cell = row.find(condition), bal = row.find(balanced);
      if (cell == row.end()) continue;
      if (bal == row.end() || !bal->second.AllReachedGoal()) {
        out.skipped.push_back(condition + " on " + context + ": Balanced did not reach the goal in every episode");
        continue;
      }
      ++out.examined;
      const calibration::PhysicalOutcome ref = PhysicalOutcomeOf(bal->second);
      InterventionCase c;
      c.context = context;
      c.condition = condition;
      c.eta = *eta;
      c.reached_goal = cell->second.AllReachedGoal();
      c.omega = calibration::Omega(*eta, calibration::Normalise(PhysicalOutcomeOf(cell->second), ref));
      kept[{condition, context}] = BeatsBalanced(c.reached_goal, c.omega);
      if (kept[{condition, context}]) {
        ++out.preserved;
        continue;
      }
      if (const auto e = episodes.find({condition, context}); e != episodes.end()) c.episode_ids = e->second.ids;
      if (const auto e = episodes.find({balanced, context}); e != episodes.end()) c.balanced_episode_ids = e->second.ids;
      PlannedCase pc{c, PlanSwaps(spec, cspec, *eta, options)};
      for (const PlannedSwap& s : pc.swaps) out.episodes_planned += static_cast<int>(s.planned.size() * spec.repeats);
      planned.push_back(std::move(pc));
    }
  }
  if (!any_preference)
    throw InputError(fmt::format("{}: experiment '{}' has no condition with a preference to diagnose (a `preference` "
                                 "other than Balanced, or an anchor role)",
                                 out.db, out.experiment.name));

  // One counterfactual experiment per context; and, where an execution swap
  // runs, Balanced under the reference Execution as an experiment of its own.
  std::map<std::string, std::vector<PlannedCase*>> by_context;
  for (PlannedCase& pc : planned) by_context[pc.result.context].push_back(&pc);
  std::set<std::string> with_execution_swap;  // contexts
  for (auto& [context, cases] : by_context)
    for (const PlannedCase* pc : cases)
      for (const PlannedSwap& s : pc->swaps)
        if (s.swap.layer == "execution" && !s.planned.empty()) with_execution_swap.insert(context);
  out.episodes_planned += static_cast<int>(with_execution_swap.size() * spec.repeats);
  struct Ran {
    std::string name;
    std::int64_t experiment_id = 0;
    std::optional<Study> study;
    std::map<Key, CellEpisodes> episodes;
  };
  const auto run_counterfactual = [&](const json& doc) {
    const ExperimentSpec cf =
        LoadSpecText(doc.dump(2), SpecFileOf(run, options.spec), {}, registry, SpecKind::kExperiment);
    RunOptions ro;
    ro.db = options.out_db;
    ro.jobs = options.jobs;
    ro.resume = true;
    ro.task_index = options.task_index;
    ro.task_count = options.task_count;
    const RunSummary summary = RunSweep(cf, registry, ro);
    out.episodes_run += summary.ran + summary.rerun;
    out.episodes_rerun += summary.rerun;
    if (sharded) return Ran{cf.name, summary.experiment_id, std::nullopt, {}};  // attributed after the merge
    auto cf_store = ResultStore::Open(options.out_db, ResultStore::Access::kReadOnly);
    Ran r{cf.name, summary.experiment_id, std::nullopt, EpisodesOf(*cf_store, summary.experiment_id)};
    try {
      r.study = LoadStudy(*cf_store, SelectExperiment(*cf_store, ExperimentSelector::Id(summary.experiment_id)));
    } catch (const InputError&) {
      // no episode finished: every candidate is undecided below
    }
    return r;
  };
  const ConditionSpec& balanced_spec = ConditionNamed(spec, balanced);
  if (!options.dry_run) {
    for (auto& [context, cases] : by_context) {
      // Balanced under the reference Execution, the execution swap's yardstick.
      std::optional<calibration::PhysicalOutcome> ref_execution;
      std::vector<std::int64_t> ref_execution_ids;
      if (with_execution_swap.count(context)) {
        json doc = CounterfactualSpec(spec, context, {});
        doc["name"] = spec.name + ".diagnose." + context + ".reference_execution";
        doc["description"] = "Balanced of experiment '" + spec.name + "' on context '" + context +
                             "' under the reference Execution of tracer diagnose.";
        const std::string ref_name = balanced + ".execution.reference";
        doc["conditions"] =
            json::array({SwappedCondition(balanced_spec, ref_name, "execution", ReferenceExecution(spec, options))});
        const Ran r = run_counterfactual(doc);
        if (const auto ids = r.episodes.find({ref_name, context}); ids != r.episodes.end())
          ref_execution_ids = ids->second.ids;
        if (r.study)
          if (const auto cell = r.study->cells.at(context).find(ref_name);
              cell != r.study->cells.at(context).end() && cell->second.AllReachedGoal())
            ref_execution = PhysicalOutcomeOf(cell->second);
      }
      std::vector<const PlannedCase*> view(cases.begin(), cases.end());
      const Ran cfr = run_counterfactual(CounterfactualSpec(spec, context, view));
      if (sharded) continue;
      const std::optional<Study>& cf_study = cfr.study;
      const std::map<Key, CellEpisodes>& cf_episodes = cfr.episodes;
      const calibration::PhysicalOutcome balanced_as_stored = PhysicalOutcomeOf(study.cells.at(context).at(balanced));
      for (PlannedCase* pc : cases) {
        InterventionCase& c = pc->result;
        c.counterfactual_experiment = cfr.name;
        c.counterfactual_experiment_id = cfr.experiment_id;
        for (PlannedSwap& s : pc->swaps) {
          std::optional<calibration::PhysicalOutcome> ref = balanced_as_stored;
          if (s.swap.layer == "execution" && !s.planned.empty()) {
            s.swap.judged_against = "Balanced under the reference Execution";
            s.swap.reference_episode_ids = ref_execution_ids;
            ref = ref_execution;
            // No goal-reaching reference Balanced: nothing to judge against.
            s.swap.undecided = s.swap.undecided || !ref;
          }
          for (const Planned& p : s.planned) {
            SwapCandidate k;
            k.condition = p.name;
            k.description = p.description;
            if (const auto e = cf_episodes.find({p.name, context}); e != cf_episodes.end()) {
              k.episode_ids = e->second.ids;
              k.n_episodes = static_cast<int>(e->second.ids.size());
              k.n_failed = e->second.failed;
              k.failure = e->second.failure;
            }
            k.omega = calibration::kFailedComponent;
            if (cf_study) {
              const auto& cells = cf_study->cells.at(context);
              if (const auto cell = cells.find(p.name); cell != cells.end()) {
                k.n_goal = cell->second.n_goal;
                if (cell->second.AllReachedGoal() && ref)
                  k.omega = calibration::Omega(c.eta, calibration::Normalise(PhysicalOutcomeOf(cell->second), *ref));
                k.recovered = ref && BeatsBalanced(cell->second.AllReachedGoal(), k.omega);
              }
            }
            s.swap.recovered = s.swap.recovered || k.recovered;
            s.swap.undecided = s.swap.undecided || k.n_failed > 0 || k.n_episodes == 0;
            s.swap.candidates.push_back(std::move(k));
          }
        }
      }
    }
  }
  std::map<Key, std::string> attributed;
  for (PlannedCase& pc : planned) {
    for (PlannedSwap& s : pc.swaps) pc.result.swaps.push_back(s.swap);
    pc.result.interface = options.dry_run || sharded ? "" : Attribute(pc.result.swaps);
    attributed[{pc.result.condition, pc.result.context}] = pc.result.interface;
    out.cases.push_back(std::move(pc.result));
  }

  // Injected faults: each against its healthy counterpart, with both diagnoses.
  std::map<Key, std::string> rule_list;
  bool any_fault = false;
  for (const ConditionSpec& c : spec.conditions) any_fault = any_fault || !InjectedLayer(c).empty();
  if (options.dry_run || sharded) return out;  // nothing attributed to compare
  if (any_fault) {
    try {
      for (const DiagnosisEntry& e : ComputeDiagnosis(*store, study).entries) rule_list[{e.objective, e.context}] = e.interface;
    } catch (const InputError&) {
      // the rule list examines nothing here: its column stays empty
    }
  }
  for (const ConditionSpec& c : spec.conditions) {
    const std::string injected = InjectedLayer(c);
    if (injected.empty() || !wanted(options.conditions, c.name)) continue;
    const std::optional<std::array<double, 3>> eta = PreferenceOf(study, c.name);
    const ConditionSpec* healthy = nullptr;
    for (const ConditionSpec& h : spec.conditions)
      if (h.name != balanced && InjectedLayer(h).empty() && eta && PreferenceOf(study, h.name) == eta) healthy = &h;
    for (const std::string& context : study.contexts) {
      if (!wanted(options.contexts, context)) continue;
      FaultCase f{context, c.name, injected, "no reference", "", ""};
      const auto mine = kept.find({c.name, context});
      const auto theirs = healthy ? kept.find({healthy->name, context}) : kept.end();
      if (mine != kept.end() && theirs != kept.end()) {
        f.status = mine->second ? "not lost" : !theirs->second ? "healthy lost" : "lost";
        if (const auto a = attributed.find({c.name, context}); a != attributed.end()) f.attributed = a->second;
        if (const auto r = rule_list.find({c.name, context}); r != rule_list.end()) f.rule_list = r->second;
      }
      out.faults.push_back(f);
    }
  }
  return out;
}

namespace {

std::string SwapCell(const Swap& s) {
  if (!s.applicable) return "n/a";
  if (s.candidates.empty()) return "—";
  const auto best = std::min_element(s.candidates.begin(), s.candidates.end(),
                                     [](const SwapCandidate& a, const SwapCandidate& b) { return a.omega < b.omega; });
  std::string o = s.undecided ? "undecided" : s.recovered ? "**recovers**" : "no";
  o += fmt::format(" (best Ω {:.3f}: {})", best->omega, best->description);
  return o;
}

// The confusion matrix of injected layer × attributed layer over the lost
// cases, the share correct per layer, for `attributed_of` (the
// interventional diagnosis, or the rule list).
std::string ConfusionMatrix(const std::vector<FaultCase>& faults, std::string FaultCase::*attributed_of,
                            const std::vector<std::string>& columns) {
  std::string o = "| injected \\ attributed |";
  for (const std::string& c : columns) o += " " + c + " |";
  o += " correct |\n|---|";
  for (std::size_t i = 0; i <= columns.size(); ++i) o += "---|";
  o += "\n";
  for (const std::string& layer : DiagnosedLayers()) {
    std::map<std::string, int> n;
    int total = 0;
    for (const FaultCase& f : faults)
      if (f.status == "lost" && f.injected == layer) ++n[(f.*attributed_of).empty() ? "not listed" : f.*attributed_of], ++total;
    o += "| " + layer + " |";
    for (const std::string& c : columns) o += fmt::format(" {} |", n[c]);
    o += total > 0 ? fmt::format(" {}/{} ({:.0f} %) |\n", n[layer], total, 100.0 * n[layer] / total) : " — |\n";
  }
  return o;
}

std::string RenderFaultValidation(const std::vector<FaultCase>& faults) {
  std::map<std::string, int> by_status;
  for (const FaultCase& f : faults) ++by_status[f.status];
  std::string o = fmt::format(
      "\n## Injected faults\n\n{} (context, fault condition) pairs: {} lost where the healthy counterpart kept the "
      "preference (counted below), {} not lost (the fault did not cost the preference), {} where the healthy "
      "counterpart lost it too (no known cause), {} without a reference.\n\n",
      faults.size(), by_status["lost"], by_status["not lost"], by_status["healthy lost"], by_status["no reference"]);
  o += "Interventional diagnosis:\n\n";
  o += ConfusionMatrix(faults, &FaultCase::attributed,
                       {"objective", "interaction", "strategy", "execution", "none", "undecided"});
  o += "\nThe rule list (`tracer report diagnose`) on the same cases:\n\n";
  o += ConfusionMatrix(faults, &FaultCase::rule_list,
                       {"objective", "interaction", "strategy", "execution", "not listed"});
  return o;
}

}  // namespace

std::string RenderInterventionMarkdown(const InterventionalDiagnosis& d) {
  std::string o = "# Interventional diagnosis: " + d.experiment.name + "\n\n";
  o += fmt::format(
      "{} (context, condition) pairs examined against Balanced; the preference was preserved in {}, lost in {}.\n\n",
      d.examined, d.preserved, d.cases.size());
  if (d.dry_run) {
    o += fmt::format("Dry run: {} counterfactual episodes would run into {}.\n", d.episodes_planned, d.out_db);
    return o;
  }
  if (d.task_count > 1) {
    o += fmt::format(
        "Shard {} of {}: {} of the {} counterfactual episodes run now into {}. Nothing is attributed until every "
        "shard is merged (`tracer merge --several-experiments`) and `tracer diagnose` runs over the merged "
        "database.\n",
        d.task_index, d.task_count, d.episodes_run, d.episodes_planned, d.out_db);
    return o;
  }
  o += fmt::format("{} counterfactual episodes planned, {} run now (the rest were stored{}), in {}.\n\n",
                   d.episodes_planned, d.episodes_run,
                   d.episodes_rerun > 0 ? fmt::format("; {} of those run had been stored failed and ran again",
                                                      d.episodes_rerun)
                                        : "",
                   d.out_db);
  if (!d.cases.empty()) {
    std::map<std::string, int> by;
    for (const InterventionCase& c : d.cases) ++by[c.interface];
    o += "| attributed to | cases |\n|---|---|\n";
    for (const std::string& i : DiagnosedLayers()) o += fmt::format("| {} | {} |\n", i, by[i]);
    o += fmt::format("| none (no single swap recovers) | {} |\n| undecided (a counterfactual failed) | {} |\n\n",
                     by["none"], by["undecided"]);
    o += "| context | condition | η | Ω_η as run | interface | objective swap | interaction swap | strategy swap | "
         "execution swap | episodes (case; counterfactuals) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const InterventionCase& c : d.cases) {
      o += fmt::format("| {} | {} | {} | {} | **{}** |", c.context, c.condition, FormatTriple(c.eta),
                       c.reached_goal ? fmt::format("{:.3f}", c.omega) : std::string("goal missed"), c.interface);
      for (const Swap& s : c.swaps) o += " " + SwapCell(s) + " |";
      o += fmt::format(" {}; experiment {} of the counterfactual database |\n", JoinIds(c.episode_ids),
                       c.counterfactual_experiment_id);
    }
  }
  if (!d.faults.empty()) o += RenderFaultValidation(d.faults);
  if (!d.skipped.empty()) {
    o += "\nNot examined:\n\n";
    for (const std::string& s : d.skipped) o += "- " + s + "\n";
  }
  o += fmt::format(
      "\nRule: the highest layer whose swap alone recovers the preference (every episode reaches the goal and "
      "Ω_η(J / J_Balanced) < 1 − {:g}, a numerical tie with Balanced counting as neither); docs/analysis.md, "
      "\"Interventional diagnosis\".\n",
      kOmegaTie);
  return o;
}

std::string RenderInterventionJson(const InterventionalDiagnosis& d) {
  if (d.dry_run || d.task_count > 1)
    return json{{"experiment", d.experiment.name},     {"examined", d.examined},
                {"lost", d.cases.size()},               {"episodes_planned", d.episodes_planned},
                {"episodes_run", d.episodes_run},       {"counterfactual_db", d.out_db},
                {"dry_run", d.dry_run},                 {"task_index", d.task_index},
                {"task_count", d.task_count}}
        .dump(1);
  std::map<Key, const FaultCase*> injected;
  for (const FaultCase& f : d.faults) injected[{f.condition, f.context}] = &f;
  json entries = json::array();
  for (const InterventionCase& c : d.cases) {
    json swaps = json::array();
    for (const Swap& s : c.swaps) {
      json candidates = json::array();
      for (const SwapCandidate& k : s.candidates)
        candidates.push_back({{"condition", k.condition}, {"description", k.description}, {"episodes", k.n_episodes},
                              {"goals", k.n_goal}, {"failed", k.n_failed}, {"omega", k.omega},
                              {"recovered", k.recovered}, {"episode_ids", k.episode_ids}, {"failure", k.failure}});
      swaps.push_back({{"layer", s.layer}, {"reference", s.reference}, {"applicable", s.applicable},
                       {"not_applicable", s.not_applicable}, {"recovered", s.recovered}, {"undecided", s.undecided},
                       {"judged_against", s.judged_against}, {"reference_episode_ids", s.reference_episode_ids},
                       {"candidates", candidates}});
    }
    entries.push_back({{"context", c.context},
                       {"condition", c.condition},
                       {"preference", c.eta},
                       {"interface", c.interface},
                       {"swaps", swaps},
                       {"evidence",
                        {{"episode_ids", c.episode_ids},
                         {"balanced_episode_ids", c.balanced_episode_ids},
                         {"omega", c.omega},
                         {"reached_goal", c.reached_goal},
                         {"counterfactual_experiment", c.counterfactual_experiment},
                         {"counterfactual_experiment_id", c.counterfactual_experiment_id},
                         {"counterfactual_db", d.out_db}}}});
    if (const auto f = injected.find({c.condition, c.context}); f != injected.end()) {
      entries.back()["injected"] = f->second->injected;
      entries.back()["injected_status"] = f->second->status;
      entries.back()["rule_list"] = f->second->rule_list;
    }
  }
  return entries.dump(1);
}

}  // namespace tracer::analysis

#include "analysis/diagnose/diagnose.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "analysis/calibration/calibration.h"
#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "analysis/strategy/strategy.h"
#include "analysis/common/text.h"
#include "core/calibration/outcome.h"
#include "core/common/error.h"
#include "core/layers/theta.h"
#include "core/learning/policy_network.h"

namespace tracer::analysis {

namespace {

using Key = std::pair<std::string, std::string>;  // (condition, context)

struct CellDecisions {
  std::array<double, 3> beta_sum{};
  std::vector<double> theta_sum = std::vector<double>(6, 0.0);
  std::vector<int> theta_n = std::vector<int>(6, 0);
  long n = 0, at_bound = 0;
  double tracking_sum = 0.0;
  long tracking_n = 0;
  double response_sum = 0.0;
  long response_n = 0;
  std::vector<double> MeanTheta() const {
    std::vector<double> m(6, std::nan(""));
    for (int k = 0; k < 6; ++k)
      if (theta_n[k] > 0) m[k] = theta_sum[k] / theta_n[k];
    return m;
  }
};

std::array<double, 3> Corner(const std::array<double, 3>& w) {
  const auto k = std::max_element(w.begin(), w.end()) - w.begin();
  std::array<double, 3> c{0, 0, 0};
  c[static_cast<std::size_t>(k)] = 1.0;
  return c;
}

// The interface and the reason, by the rules of diagnose.h in order.
std::pair<std::string, std::string> Attribute(const DiagnosisEvidence& e, const DiagnosisThresholds& t) {
  if (e.n_fall > 0) return {"execution", fmt::format("{} episode(s) fell", e.n_fall)};
  if (e.solver_failure_share > t.solver_failure_share)
    return {"execution", fmt::format("the NMPC failed on {:.1f} % of its solves (> {:.1f} %)",
                                     100 * e.solver_failure_share, 100 * t.solver_failure_share)};
  if (e.theta_shift < t.theta_shift)
    return {"strategy", fmt::format("Θ did not move from Balanced's (shift {:.3f} < {:.3f} of the bound ranges)",
                                    e.theta_shift, t.theta_shift)};
  if (e.at_bound_share > t.at_bound_share)
    return {"strategy", fmt::format("Θ sat at a bound on {:.0f} % of the decisions (> {:.0f} %)",
                                    100 * e.at_bound_share, 100 * t.at_bound_share)};
  if (e.tracking_error_mps > t.tracking_error_mps)
    return {"execution", fmt::format("forward velocity missed the command by {:.3f} m/s on average (> {:.3f})",
                                     e.tracking_error_mps, t.tracking_error_mps)};
  if (e.response_error && *e.response_error > t.response_error)
    return {"interaction", fmt::format("the response prediction error is {:.3f} (> {:.3f})", *e.response_error,
                                       t.response_error)};
  return {"objective", fmt::format("Θ moved (shift {:.3f}) and was executed, but Ω_τ(J/J_Balanced) = {:.3f} ≥ 1",
                                   e.theta_shift, e.omega)};
}

nlohmann::json EvidenceJson(const DiagnosisEvidence& e) {
  nlohmann::json j = {{"target_preference", e.target},
                      {"mean_beta", e.beta},
                      {"omega", e.omega},
                      {"reached_goal", e.reached_goal},
                      {"n_fall", e.n_fall},
                      {"solver_failure_share", e.solver_failure_share},
                      {"theta_shift", e.theta_shift},
                      {"at_bound_share", e.at_bound_share},
                      {"tracking_error_mps", e.tracking_error_mps},
                      {"response_error", e.response_error ? nlohmann::json(*e.response_error) : nlohmann::json()}};
  j["normalised_outcome"] = e.normalised ? nlohmann::json(*e.normalised) : nlohmann::json();
  return j;
}

}  // namespace

Diagnosis ComputeDiagnosis(ResultStore& store, const Study& study, const DiagnosisThresholds& thresholds) {
  Diagnosis out;
  out.experiment = study.experiment;
  out.thresholds = thresholds;
  const std::string& balanced = study.RequireRole(Role::kBalanced, "the diagnosis compares every condition with it");

  const std::map<std::string, SqlValue> id = {{":experiment_id", study.experiment.id}};
  const std::vector<std::string> fields = ThetaColumnNames();
  std::map<Key, CellDecisions> decisions;
  for (const QueryRows::Row row : RunQuery(store, sql::k_strategy_actions_sql, id)) {
    CellDecisions& c = decisions[{row.Text("condition"), row.Text("context")}];
    ++c.n;
    c.beta_sum[0] += row.Double("beta_m");
    c.beta_sum[1] += row.Double("beta_s");
    c.beta_sum[2] += row.Double("beta_e");
    bool at_bound = false;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const double v = row.Double(fields[k]);
      if (!std::isfinite(v)) continue;
      c.theta_sum[k] += v;
      ++c.theta_n[k];
      const std::array<double, 2> b = study.BoundsOf(row.Text("condition"), fields[k]);
      at_bound = at_bound || AtBound(v, b[0], b[1]);
    }
    c.at_bound += at_bound ? 1 : 0;
    if (const double r = row.Double("r_v_forward_mps"); std::isfinite(r)) {
      c.tracking_sum += std::abs(row.Double("v_x_mps") - r);
      ++c.tracking_n;
    }
    if (const double r = row.Double("response_error"); std::isfinite(r)) {
      c.response_sum += r;
      ++c.response_n;
    }
  }
  std::map<Key, std::array<double, 3>> eta;
  std::map<Key, double> solver_failure;
  for (const QueryRows::Row row : RunQuery(store, sql::k_diagnose_conditions_sql, id)) {
    const Key key{row.Text("condition"), row.Text("context")};
    eta[key] = {row.Double("eta_m"), row.Double("eta_s"), row.Double("eta_e")};
    const double solves = row.Double("n_solves");
    solver_failure[key] = solves > 0 ? (row.Double("n_not_converged") + row.Double("n_fallbacks")) / solves : 0.0;
  }

  bool any_target = false;
  for (const std::string& condition : study.conditions) {
    if (condition == balanced) continue;
    for (const std::string& context : study.contexts) {
      const Key key{condition, context};
      const auto d = decisions.find(key);
      const auto bal_d = decisions.find({balanced, context});
      if (!eta.count(key)) continue;  // no stored episode of this cell
      if (d == decisions.end()) {
        out.skipped.push_back(condition + " on " + context +
                              ": no completed episode (a layer failed: v_episode.failure_reason says why)");
        continue;
      }
      DiagnosisEvidence e;
      for (int k = 0; k < 3; ++k) e.beta[k] = d->second.beta_sum[k] / static_cast<double>(d->second.n);
      if (!IsBalanced(eta[key])) e.target = eta[key];
      else if (!IsBalanced(e.beta)) e.target = Corner(e.beta);
      else continue;  // η and β Balanced: a reference or a baseline
      any_target = true;
      const CellMeans& cell = study.cells.at(context).at(condition);
      const auto bal = study.cells.at(context).find(balanced);
      if (bal == study.cells.at(context).end() || !bal->second.AllReachedGoal() || bal_d == decisions.end()) {
        out.skipped.push_back(condition + " on " + context + ": Balanced did not reach the goal in every episode");
        continue;
      }
      ++out.examined;
      const calibration::PhysicalOutcome ref = PhysicalOutcomeOf(bal->second);
      e.reached_goal = cell.AllReachedGoal();
      e.n_fall = cell.n_fall;
      const calibration::NormalisedOutcome j = calibration::Normalise(PhysicalOutcomeOf(cell), ref);
      if (e.reached_goal) e.normalised = j;
      e.omega = calibration::Omega(e.target, j);
      if (e.reached_goal && e.omega < 1.0) {
        ++out.preserved;
        continue;
      }
      e.solver_failure_share = solver_failure[key];
      const std::vector<double> mine = d->second.MeanTheta(), theirs = bal_d->second.MeanTheta();
      double sq = 0.0;
      int n = 0;
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (!std::isfinite(mine[k]) || !std::isfinite(theirs[k])) continue;
        const std::array<double, 2> b = study.BoundsOf(condition, fields[k]);
        const double diff = (mine[k] - theirs[k]) / (b[1] - b[0]);
        sq += diff * diff;
        ++n;
      }
      e.theta_shift = n > 0 ? std::sqrt(sq / n) : 0.0;
      e.at_bound_share = static_cast<double>(d->second.at_bound) / static_cast<double>(d->second.n);
      e.tracking_error_mps =
          d->second.tracking_n > 0 ? d->second.tracking_sum / static_cast<double>(d->second.tracking_n) : 0.0;
      if (d->second.response_n > 0) e.response_error = d->second.response_sum / static_cast<double>(d->second.response_n);
      auto [interface, reason] = Attribute(e, thresholds);
      out.entries.push_back({context, condition, interface, reason, e});
    }
  }
  if (!any_target)
    throw InputError("experiment '" + study.experiment.name +
                     "' has no condition with a preference other than Balanced (in η or in β) to diagnose");
  return out;
}

std::pair<std::string, std::string> AttributeRuleList(const DiagnosisEvidence& e, const DiagnosisThresholds& t) {
  return Attribute(e, t);
}

std::string RenderDiagnosisMarkdown(const Diagnosis& d) {
  std::string o = "# Where a preference is lost: " + d.experiment.name + "\n\n";
  o += fmt::format(
      "{} (context, condition) pairs examined against Balanced; the outcome followed the preference in {}, "
      "was lost in {}.\n\n",
      d.examined, d.preserved, d.entries.size());
  std::map<std::string, int> by_interface;
  for (const DiagnosisEntry& e : d.entries) ++by_interface[e.interface];
  if (!d.entries.empty()) {
    o += "| interface | lost outcomes |\n|---|---|\n";
    for (const char* i : {"objective", "interaction", "strategy", "execution"})
      o += fmt::format("| {} | {} |\n", i, by_interface[i]);
    o += "\n| context | condition | τ | interface | Ω_τ | J/J_bal (time, attitude, energy) | Θ shift | at bound | "
         "track. err. (m/s) | resp. err. | NMPC fail | reason |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const DiagnosisEntry& e : d.entries) {
      const DiagnosisEvidence& v = e.evidence;
      o += fmt::format("| {} | {} | {} | **{}** | {:.3f} | {} | {:.3f} | {:.0f} % | {:.3f} | {} | {:.1f} % | {} |\n",
                       e.context, e.objective, FormatTriple(v.target), e.interface, v.omega,
                       v.normalised ? FormatTriple(*v.normalised) : "did not reach the goal", v.theta_shift,
                       100 * v.at_bound_share, v.tracking_error_mps,
                       v.response_error ? FixedOrDash(*v.response_error, 3) : "—", 100 * v.solver_failure_share,
                       e.reason);
    }
  }
  const DiagnosisThresholds& t = d.thresholds;
  o += fmt::format(
      "\nThresholds: NMPC failures > {:.0f} % of solves; Θ shift < {:.2f} of the bound ranges; at a bound on > {:.0f} "
      "% of decisions; forward-velocity tracking error > {:.2f} m/s; response prediction error > {:.2f} "
      "(docs/analysis.md, \"Where a preference is lost\").\n",
      100 * t.solver_failure_share, t.theta_shift, 100 * t.at_bound_share, t.tracking_error_mps, t.response_error);
  if (!d.skipped.empty()) {
    o += "\nNot examined:\n\n";
    for (const std::string& s : d.skipped) o += "- " + s + "\n";
  }
  return o;
}

std::string RenderDiagnosisJson(const Diagnosis& d) {
  nlohmann::json entries = nlohmann::json::array();
  for (const DiagnosisEntry& e : d.entries)
    entries.push_back({{"context", e.context},
                       {"objective", e.objective},
                       {"interface", e.interface},
                       {"reason", e.reason},
                       {"evidence", EvidenceJson(e.evidence)}});
  const DiagnosisThresholds& t = d.thresholds;
  const nlohmann::json j = {
      {"experiment", d.experiment.name},
      {"thresholds",
       {{"solver_failure_share", t.solver_failure_share}, {"theta_shift", t.theta_shift},
        {"at_bound_share", t.at_bound_share}, {"tracking_error_mps", t.tracking_error_mps},
        {"response_error", t.response_error}}},
      {"examined", d.examined},
      {"preserved", d.preserved},
      {"skipped", d.skipped},
      {"entries", entries}};
  return j.dump(1);
}

}  // namespace tracer::analysis

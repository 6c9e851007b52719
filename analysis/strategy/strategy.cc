#include "analysis/strategy/strategy.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "analysis/common/rows.h"
#include "analysis/compare/compare.h"
#include "analysis/sql_sources.h"
#include "analysis/common/stats.h"
#include "analysis/common/text.h"
#include "analysis/table1/table1.h"
#include "core/common/error.h"
#include "core/layers/theta.h"
#include "core/learning/policy_network.h"

namespace tracer::analysis {

namespace {

struct Decision {
  std::string condition, context;
  std::vector<double> theta;  ///< all six fields, NaN where unset
};

bool IsAnchor(const Study& study, const std::string& condition) {
  const Role r = study.RoleOf(condition);
  return std::find(kAnchorRoles.begin(), kAnchorRoles.end(), r) != kAnchorRoles.end();
}

}  // namespace

double ParticipationRatio(const Eigen::VectorXd& explained_ratio) {
  const double sum_sq = explained_ratio.squaredNorm();
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

bool AtBound(double value, double lower, double upper) {
  const double band = 0.02 * (upper - lower);
  return value <= lower + band || value >= upper - band;
}

StrategyAuthority ComputeStrategyAuthority(ResultStore& store, const Study& study) {
  StrategyAuthority s;
  s.experiment = study.experiment;
  const std::vector<std::string> fields = ThetaColumnNames();
  std::vector<Decision> decisions;
  for (const QueryRows::Row row :
       RunQuery(store, sql::k_strategy_actions_sql, {{":experiment_id", study.experiment.id}})) {
    Decision d{row.Text("condition"), row.Text("context"), {}};
    for (const std::string& f : fields) d.theta.push_back(row.Double(f));
    decisions.push_back(std::move(d));
  }
  // The components: the fields every anchor decision carries.
  std::vector<int> used;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    bool all = true, any = false;
    for (const Decision& d : decisions)
      if (IsAnchor(study, d.condition)) {
        any = true;
        all = all && std::isfinite(d.theta[k]);
      }
    if (!any)
      throw InputError("experiment '" + study.experiment.name +
                       "' has no completed episode of a condition with an anchor role (balanced, anchor:motion, "
                       "anchor:stability, anchor:energy)");
    if (all) used.push_back(static_cast<int>(k));
  }
  for (int k : used) {
    const std::string& component = fields[static_cast<std::size_t>(k)];
    // Normalised over the bounds the Balanced condition's Strategy commands.
    const std::string* balanced = study.ConditionWith(Role::kBalanced);
    const std::array<double, 2> b = balanced ? study.BoundsOf(*balanced, component) : study.BoundsOf("", component);
    s.components.push_back(component);
    s.lower.push_back(b[0]);
    s.upper.push_back(b[1]);
  }
  const int n = static_cast<int>(used.size());
  auto normalised = [&](const std::vector<double>& theta) {
    Eigen::VectorXd a(n);
    for (int i = 0; i < n; ++i)
      a(i) = 2.0 * (theta[static_cast<std::size_t>(used[static_cast<std::size_t>(i)])] - s.lower[i]) /
                 (s.upper[i] - s.lower[i]) -
             1.0;
    return a;
  };

  // Use per condition, in spec order.
  for (const std::string& condition : study.conditions) {
    StrategyAuthority::ConditionUse u{condition, 0, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    for (const Decision& d : decisions) {
      if (d.condition != condition) continue;
      ++u.n_decisions;
      for (int i = 0; i < n; ++i) {
        const double v = d.theta[static_cast<std::size_t>(used[static_cast<std::size_t>(i)])];
        u.mean[i] += v;
        u.at_bound[i] += AtBound(v, s.lower[i], s.upper[i]) ? 1.0 : 0.0;
      }
    }
    if (u.n_decisions == 0) continue;
    for (int i = 0; i < n; ++i) {
      u.mean[i] /= u.n_decisions;
      u.at_bound[i] /= u.n_decisions;
    }
    s.use.push_back(std::move(u));
  }

  // Per (context, anchor) mean normalised actions: the PCA's points.
  std::map<std::string, std::map<std::string, std::pair<Eigen::VectorXd, long>>> cells;
  for (const Decision& d : decisions) {
    if (!IsAnchor(study, d.condition)) continue;
    auto& [sum, count] = cells[d.context][d.condition];
    if (count == 0) sum = Eigen::VectorXd::Zero(n);
    sum += normalised(d.theta);
    ++count;
  }
  std::vector<Eigen::VectorXd> points;
  std::vector<Eigen::MatrixXd> rows_by_context;
  for (const auto& [context, by_condition] : cells) {
    Eigen::MatrixXd rows(static_cast<Eigen::Index>(by_condition.size()), n);
    Eigen::Index r = 0;
    for (const auto& [condition, sum_count] : by_condition) {
      points.push_back(sum_count.first / sum_count.second);
      rows.row(r++) = points.back().transpose();
    }
    rows_by_context.push_back(std::move(rows));
  }
  s.n_points = static_cast<int>(points.size());
  if (s.n_points < 2) throw InputError("the Strategy PCA needs at least two (context, anchor) mean actions");
  Eigen::MatrixXd data(s.n_points, n);
  for (int i = 0; i < s.n_points; ++i) data.row(i) = points[static_cast<std::size_t>(i)].transpose();
  const PcaResult pca = Pca(data);
  s.explained_ratio = pca.explained_ratio;
  s.pc1 = pca.components.col(0);
  s.pc1_share_ci95 = BootstrapPc1ShareCi95(rows_by_context);
  // Like-for-like views: every component or the paper's three, pooled or
  // centred per context.
  std::vector<int> paper_columns;
  for (int i = 0; i < n; ++i)
    if (ThetaIndex(s.components[static_cast<std::size_t>(i)]) < kPaperThetaSize) paper_columns.push_back(i);
  std::vector<int> all_columns(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all_columns[static_cast<std::size_t>(i)] = i;
  for (const auto& [label, columns] : {std::pair{std::string("all"), all_columns},
                                       std::pair{std::string("v_x, ω_z, h_body"), paper_columns}}) {
    if (label != "all" && static_cast<int>(columns.size()) == n) continue;  // a 3-D Strategy: one set
    for (const bool per_context : {false, true}) {
      Eigen::MatrixXd x(s.n_points, static_cast<Eigen::Index>(columns.size()));
      Eigen::Index r = 0;
      for (const Eigen::MatrixXd& rows : rows_by_context) {
        Eigen::MatrixXd part(rows.rows(), x.cols());
        for (std::size_t c = 0; c < columns.size(); ++c) part.col(static_cast<Eigen::Index>(c)) = rows.col(columns[c]);
        if (per_context) part.rowwise() -= part.colwise().mean();
        x.middleRows(r, part.rows()) = part;
        r += part.rows();
      }
      const PcaResult view = Pca(x);
      const bool varies = view.explained_ratio.sum() > 0.0;  // else no direction to speak of
      s.views.push_back({label, per_context ? "per context" : "pooled", static_cast<int>(columns.size()),
                         varies ? view.explained_ratio(0) : std::nan(""),
                         varies ? ParticipationRatio(view.explained_ratio) : std::nan("")});
    }
  }
  const std::string* balanced = study.ConditionWith(Role::kBalanced);
  for (Role role : kObjectiveAnchors) {
    const std::string k = ObjectiveOf(role);
    const std::string* anchor = study.ConditionWith(role);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
    std::vector<std::vector<double>> per_context(static_cast<std::size_t>(n));
    int m = 0;
    for (const auto& [context, by_condition] : cells) {
      if (anchor == nullptr || balanced == nullptr) break;
      const auto a = by_condition.find(*anchor), b = by_condition.find(*balanced);
      if (a == by_condition.end() || b == by_condition.end()) continue;
      const Eigen::VectorXd d = a->second.first / a->second.second - b->second.first / b->second.second;
      sum += d;
      for (int i = 0; i < n; ++i) per_context[static_cast<std::size_t>(i)].push_back(d(i));
      ++m;
    }
    s.directions[k] = m > 0 ? Eigen::VectorXd(sum / m) : Eigen::VectorXd::Zero(n);
    for (const std::vector<double>& d : per_context) s.direction_stats[k].push_back(ComparePaired(d, 0.0));
  }
  std::vector<PairedComparison*> family;
  for (auto& [k, stats] : s.direction_stats)
    for (PairedComparison& c : stats) family.push_back(&c);
  ApplyHolm(family);
  s.cos_m_s = Cosine(s.directions[ObjectiveOf(Role::kMotion)], s.directions[ObjectiveOf(Role::kStability)]);
  s.cos_m_e = Cosine(s.directions[ObjectiveOf(Role::kMotion)], s.directions[ObjectiveOf(Role::kEnergy)]);
  s.cos_s_e = Cosine(s.directions[ObjectiveOf(Role::kStability)], s.directions[ObjectiveOf(Role::kEnergy)]);
  return s;
}

namespace {
std::string SignedInterval(const std::array<double, 2>& ci) {
  return std::isfinite(ci[0]) && std::isfinite(ci[1]) ? fmt::format("[{:+.3f}, {:+.3f}]", ci[0], ci[1]) : "—";
}

std::string Vector(const Eigen::VectorXd& v, int decimals) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i) out += fmt::format("{}{:.{}f}", i ? ", " : "", v(i), decimals);
  return out + "]";
}
}  // namespace

std::string RenderStrategyMarkdown(const StrategyAuthority& s) {
  std::string names, header, rule;
  for (const std::string& c : s.components) {
    names += (names.empty() ? "" : ", ") + c;
    header += " " + c + " |";
    rule += "---|";
  }
  std::string out = fmt::format("# Strategy authority over Θ = [{}]\n\n", names);
  out += fmt::format("Experiment '{}' (id {}). {} (context, anchor) points; each component normalised to [−1, 1] "
                     "over the bounds of the gait action space.\n\n",
                     s.experiment.name, s.experiment.id, s.n_points);
  out += "| PC | explained |\n|---|---|\n";
  for (int i = 0; i < s.explained_ratio.size(); ++i)
    out += fmt::format("| PC{} | {:.2f} %{} |\n", i + 1, 100 * s.explained_ratio(i),
                       i == 0 ? " (95 % CI over contexts " + FormatPercentInterval(s.pc1_share_ci95) + ")" : "");
  out += fmt::format("\nPC1 loading {}\n\n", Vector(s.pc1, 3));
  out += "Like for like (compare studies or policies only within a row; PR: participation ratio 1 / Σ r_k², from 1 "
         "to the dimension):\n\n| components | centring | dimension | PC1 share | PR | PR / dimension |\n"
         "|---|---|---|---|---|---|\n";
  for (const auto& v : s.views)
    out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", v.components, v.centring, v.dimension,
                       std::isfinite(v.pc1_share) ? fmt::format("{:.2f} %", 100 * v.pc1_share) : "— (no variance)",
                       FixedOrDash(v.participation_ratio, 2), FixedOrDash(v.participation_ratio / v.dimension, 2));
  out += "\n";
  out += "Objective-induced directions d_i (normalised units, vs Balanced, mean over contexts):\n\n| |" + header +
         "\n|---|" + rule + "\n";
  for (const std::string& k : ObjectiveNames()) {
    const Eigen::VectorXd& d = s.directions.at(k);
    out += fmt::format("| {} |", k);
    for (int i = 0; i < d.size(); ++i) out += fmt::format(" {:+.3f} |", d(i));
    out += "\n";
  }
  out += "\nEach d_i(component) with its 95 % cluster-bootstrap interval over contexts, Wilcoxon signed-rank p and "
         "Holm p over the table's tests (the unit is the context):\n\n| objective | component | d_i | 95 % CI | "
         "contexts | wilcoxon p | holm p | effect size |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& k : ObjectiveNames()) {
    const auto it = s.direction_stats.find(k);
    if (it == s.direction_stats.end()) continue;
    for (std::size_t i = 0; i < it->second.size() && i < s.components.size(); ++i) {
      const PairedComparison& c = it->second[i];
      out += fmt::format("| {} | {} | {:+.3f} | {} | {} | {} | {} | {} |\n", k, s.components[i], c.mean_difference,
                         SignedInterval(c.ci95), c.n, FormatP(c.wilcoxon_p), FormatP(c.holm_p),
                         FixedOrDash(c.effect_size, 2));
    }
  }
  out += fmt::format("\ncos(M, S) = {:.3f}, cos(M, E) = {:.3f}, cos(S, E) = {:.3f}\n\n", s.cos_m_s, s.cos_m_e,
                     s.cos_s_e);
  out += "Mean commanded value (share of decisions at a bound, within 2 % of the range):\n\n| condition | decisions |" +
         header + "\n|---|---|" + rule + "\n";
  for (const auto& u : s.use) {
    out += fmt::format("| {} | {} |", u.condition, u.n_decisions);
    for (std::size_t i = 0; i < u.mean.size(); ++i)
      out += fmt::format(" {:.3f} ({:.0f} %) |", u.mean[i], 100 * u.at_bound[i]);
    out += "\n";
  }
  return out;
}

std::string RenderStrategyJson(const StrategyAuthority& s) {
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json j;
  j["experiment"] = {{"id", s.experiment.id}, {"name", s.experiment.name}};
  j["components"] = s.components;
  j["bounds"] = {{"lower", s.lower}, {"upper", s.upper}};
  j["n_points"] = s.n_points;
  j["explained_ratio"] = vec(s.explained_ratio);
  j["pc1"] = vec(s.pc1);
  j["pc1_share_ci95"] = s.pc1_share_ci95;
  j["views"] = nlohmann::json::array();
  for (const auto& v : s.views)
    j["views"].push_back({{"components", v.components},
                          {"centring", v.centring},
                          {"dimension", v.dimension},
                          {"pc1_share", std::isfinite(v.pc1_share) ? nlohmann::json(v.pc1_share) : nlohmann::json()},
                          {"participation_ratio", std::isfinite(v.participation_ratio)
                                                      ? nlohmann::json(v.participation_ratio)
                                                      : nlohmann::json()}});
  for (const auto& [k, d] : s.directions) j["directions"][k] = vec(d);
  for (const auto& [k, stats] : s.direction_stats)
    for (std::size_t i = 0; i < stats.size() && i < s.components.size(); ++i) {
      nlohmann::json row = PairedComparisonJson(stats[i]);
      row["component"] = s.components[i];
      j["direction_stats"][k].push_back(std::move(row));
    }
  j["cos"] = {{"motion_stability", s.cos_m_s}, {"motion_energy", s.cos_m_e}, {"stability_energy", s.cos_s_e}};
  for (const auto& u : s.use)
    j["use"].push_back(
        {{"condition", u.condition}, {"n_decisions", u.n_decisions}, {"mean", u.mean}, {"at_bound_share", u.at_bound}});
  return j.dump(2);
}

}  // namespace tracer::analysis

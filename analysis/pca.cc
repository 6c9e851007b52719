#include "analysis/pca.h"

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "analysis/stats.h"
#include "core/common/error.h"

namespace tracer::analysis {

Eigen::Vector3d NormalizeAction(const Eigen::Vector3d& a, const ActionBounds& b) {
  return (2.0 * (a - b.lower).array() / (b.upper - b.lower).array() - 1.0).matrix();
}

PcaReport ComputePca(const Table1& t, const ActionBounds& bounds) {
  PcaReport p;
  p.conditions = kAnchorConditions;
  std::vector<Eigen::Vector3d> rows;
  for (const auto& ctx : t.contexts) {
    if (!t.cells.count(ctx)) continue;
    for (const auto& k : p.conditions) {
      auto it = t.cells.at(ctx).find(k);
      if (it == t.cells.at(ctx).end()) continue;
      const Eigen::Vector3d a = NormalizeAction(it->second.mean_action, bounds);
      rows.push_back(a);
      p.points.push_back({ctx, k, a, Eigen::Vector3d::Zero()});
    }
  }
  p.n_points = static_cast<int>(rows.size());
  if (rows.size() < 2) throw InputError("PCA needs at least two (context, condition) mean actions");
  Eigen::MatrixXd data(rows.size(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) data.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  const PcaResult r = Pca(data);
  p.explained_ratio = r.explained_ratio;
  p.components = r.components;
  p.pc1 = r.components.col(0);
  p.mean = r.mean;
  for (auto& pt : p.points) pt.scores = r.components.transpose() * (pt.action - r.mean);
  for (const auto& ctx : t.contexts)
    if (const CellMeans* c = FindCell(t.cells, ctx, kFixedCondition)) {
      const Eigen::Vector3d a = NormalizeAction(c->mean_action, ActionBounds{});
      p.projected.push_back({ctx, kFixedCondition, a, r.components.transpose() * (a - r.mean)});
    }

  for (const char* k : {"motion", "stability", "energy"}) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& ctx : t.contexts) {
      if (!t.cells.count(ctx)) continue;
      const auto& row = t.cells.at(ctx);
      if (!row.count(k) || !row.count("balanced")) continue;
      sum += NormalizeAction(row.at(k).mean_action, bounds) - NormalizeAction(row.at("balanced").mean_action, bounds);
      ++n;
    }
    p.directions[k] = n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
  }
  p.cos_m_s = Cosine(p.directions["motion"], p.directions["stability"]);
  p.cos_m_e = Cosine(p.directions["motion"], p.directions["energy"]);
  p.cos_s_e = Cosine(p.directions["stability"], p.directions["energy"]);
  return p;
}

std::string RenderPcaMarkdown(const PcaReport& p) {
  std::string out = "# PCA of mean normalised actions [v_x, ω_z, h_body] (paper IV-E)\n\n";
  out += fmt::format("{} (context, condition) points over conditions balanced, motion, stability, energy.\n\n",
                     p.n_points);
  out += fmt::format("| | PC1 | PC2 | PC3 |\n|---|---|---|---|\n| explained variance | {:.2f} % | {:.2f} % | {:.2f} % |\n",
                     100 * p.explained_ratio(0), 100 * p.explained_ratio(1), 100 * p.explained_ratio(2));
  out += fmt::format("\nPC1 loading: [{:.3f}, {:.3f}, {:.3f}] (sign: v_x component positive)\n\n", p.pc1(0), p.pc1(1),
                     p.pc1(2));
  out += fmt::format("Objective-induced directions (vs Balanced): cos(M, S) = {:.3f}, cos(M, E) = {:.3f}, cos(S, E) = "
                     "{:.3f}\n",
                     p.cos_m_s, p.cos_m_e, p.cos_s_e);
  return out;
}

std::string RenderPcaJson(const PcaReport& p) {
  nlohmann::json j;
  j["conditions"] = p.conditions;
  j["n_points"] = p.n_points;
  j["explained_ratio"] = {p.explained_ratio(0), p.explained_ratio(1), p.explained_ratio(2)};
  j["pc1"] = {p.pc1(0), p.pc1(1), p.pc1(2)};
  j["cos"] = {{"motion_stability", p.cos_m_s}, {"motion_energy", p.cos_m_e}, {"stability_energy", p.cos_s_e}};
  for (const auto& [k, d] : p.directions) j["directions"][k] = {d(0), d(1), d(2)};
  for (const auto& pt : p.points)
    j["points"].push_back({{"context", pt.context}, {"condition", pt.condition},
                           {"action", {pt.action(0), pt.action(1), pt.action(2)}},
                           {"scores", {pt.scores(0), pt.scores(1), pt.scores(2)}}});
  return j.dump(2);
}

}  // namespace tracer::analysis

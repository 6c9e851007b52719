#include "analysis/pca/pca.h"

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "analysis/common/stats.h"
#include "analysis/common/text.h"
#include "core/common/error.h"

namespace tracer::analysis {

namespace {

// The contexts that enter the fit, and each one's offset: zero when pooled,
// the mean normalised action of the four anchors when centred per context.
// The four anchors (Balanced and the objectives'), by condition name.
std::vector<std::string> Anchors(const Table1& t) {
  std::vector<std::string> out = {t.balanced};
  for (const ObjectiveRow& r : t.rows) out.push_back(r.condition);
  return out;
}

std::vector<std::pair<std::string, Eigen::Vector3d>> FitContexts(const Table1& t, PcaCentring centring,
                                                                 const ActionBounds& bounds) {
  const std::vector<std::string> anchors = Anchors(t);
  std::vector<std::pair<std::string, Eigen::Vector3d>> out;
  for (const auto& ctx : t.contexts) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& k : anchors)
      if (const CellMeans* c = FindCell(t.cells, ctx, k)) {
        sum += NormalizeAction(c->mean_action, bounds);
        ++n;
      }
    if (centring == PcaCentring::kPooled && n > 0) out.emplace_back(ctx, Eigen::Vector3d::Zero());
    if (centring == PcaCentring::kPerContext && n == static_cast<int>(anchors.size())) out.emplace_back(ctx, sum / n);
  }
  return out;
}

// d_i: the mean over the fit's contexts of (β^(i) − β_bal) in normalised
// action, and the cosines between them.
void Directions(const Table1& t, const std::vector<std::pair<std::string, Eigen::Vector3d>>& contexts,
                const ActionBounds& bounds, PcaReport& p) {
  for (const ObjectiveRow& row : t.rows) {
    const std::string& k = row.objective;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& [ctx, offset] : contexts) {
      const CellMeans* a = FindCell(t.cells, ctx, row.condition);
      const CellMeans* b = FindCell(t.cells, ctx, t.balanced);
      if (!a || !b) continue;
      sum += NormalizeAction(a->mean_action, bounds) - NormalizeAction(b->mean_action, bounds);
      ++n;
    }
    p.directions[k] = n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
  }
  p.cos_m_s = Cosine(p.directions[ObjectiveOf(Role::kMotion)], p.directions[ObjectiveOf(Role::kStability)]);
  p.cos_m_e = Cosine(p.directions[ObjectiveOf(Role::kMotion)], p.directions[ObjectiveOf(Role::kEnergy)]);
  p.cos_s_e = Cosine(p.directions[ObjectiveOf(Role::kStability)], p.directions[ObjectiveOf(Role::kEnergy)]);
}

const char* CentringName(PcaCentring c) { return c == PcaCentring::kPooled ? "pooled" : "per_context"; }

}  // namespace

ActionBounds PcaBounds(const Table1& t) {
  ActionBounds b;
  const char* names[] = {"v_x_mps", "omega_z_radps", "body_height_m"};
  for (int i = 0; i < 3; ++i)
    if (const auto it = t.theta_bounds.find(names[i]); it != t.theta_bounds.end() && it->second[1] > it->second[0]) {
      b.lower(i) = it->second[0];
      b.upper(i) = it->second[1];
    }
  return b;
}

Eigen::Vector3d NormalizeAction(const Eigen::Vector3d& a, const ActionBounds& b) {
  return (2.0 * (a - b.lower).array() / (b.upper - b.lower).array() - 1.0).matrix();
}

namespace {
// The fit's points as one block of rows per context, contexts in order of
// first appearance: the clusters of the PC1-share bootstrap.
std::vector<Eigen::MatrixXd> RowsByContext(const std::vector<PcaReport::Point>& points) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<Eigen::Vector3d>> rows;
  for (const PcaReport::Point& pt : points) {
    if (rows.find(pt.context) == rows.end()) order.push_back(pt.context);
    rows[pt.context].push_back(pt.action);
  }
  std::vector<Eigen::MatrixXd> out;
  for (const std::string& ctx : order) {
    const std::vector<Eigen::Vector3d>& r = rows[ctx];
    Eigen::MatrixXd m(static_cast<Eigen::Index>(r.size()), 3);
    for (std::size_t i = 0; i < r.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = r[i].transpose();
    out.push_back(std::move(m));
  }
  return out;
}
}  // namespace

PcaReport ComputePca(const Table1& t, PcaCentring centring, const ActionBounds& bounds) {
  PcaReport p;
  p.centring = centring;
  p.conditions = Anchors(t);
  p.bounds = bounds;
  p.fixed = t.fixed;
  for (const ObjectiveRow& row : t.rows) p.condition_of[row.objective] = row.condition;
  const auto contexts = FitContexts(t, centring, bounds);
  for (const auto& [ctx, offset] : contexts) {
    p.contexts.push_back(ctx);
    for (const auto& k : p.conditions)
      if (const CellMeans* c = FindCell(t.cells, ctx, k))
        p.points.push_back({ctx, k, NormalizeAction(c->mean_action, bounds) - offset, Eigen::Vector3d::Zero()});
  }
  p.n_points = static_cast<int>(p.points.size());
  if (p.n_points < 2)
    throw InputError(centring == PcaCentring::kPooled
                         ? "PCA needs at least two (context, condition) mean actions"
                         : "PCA centred per context needs a context where all four anchors have a completed episode");
  Eigen::MatrixXd data(p.n_points, 3);
  for (int i = 0; i < p.n_points; ++i) data.row(i) = p.points[static_cast<std::size_t>(i)].action.transpose();
  const PcaResult r = Pca(data);
  p.explained_ratio = r.explained_ratio;
  p.components = r.components;
  p.pc1 = r.components.col(0);
  p.mean = r.mean;
  for (auto& pt : p.points) pt.scores = r.components.transpose() * (pt.action - r.mean);
  p.pc1_share_ci95 = BootstrapPc1ShareCi95(RowsByContext(p.points));
  for (const auto& [ctx, offset] : contexts)
    if (const CellMeans* c = FindCell(t.cells, ctx, t.fixed)) {
      const Eigen::Vector3d a = NormalizeAction(c->mean_action, bounds) - offset;
      p.projected.push_back({ctx, t.fixed, a, r.components.transpose() * (a - r.mean)});
    }
  Directions(t, contexts, bounds, p);
  return p;
}

PcaAnalysis ComputePcaAnalysis(const Table1& t) {
  const ActionBounds bounds = PcaBounds(t);
  PcaAnalysis a{ComputePca(t, PcaCentring::kPooled, bounds), std::nullopt, ""};
  try {
    a.centred = ComputePca(t, PcaCentring::kPerContext, bounds);
  } catch (const InputError& e) {
    a.centred_note = e.what();
  }
  return a;
}

std::string RenderPcaMarkdown(const PcaAnalysis& a) {
  const PcaReport& p = a.pooled;
  std::string out = "# PCA of mean normalised actions [v_x, ω_z, h_body] (paper IV-E)\n\n";
  out += fmt::format("{} (context, condition) points over conditions balanced, motion, stability, energy.\n\n",
                     p.n_points);
  out += "| | PC1 | PC1 95 % CI | PC2 | PC3 | PC1 loading [v_x, ω_z, h_body] |\n|---|---|---|---|---|---|\n";
  auto row = [&](const char* label, const PcaReport& r) {
    out += fmt::format("| {} | {:.2f} % | {} | {:.2f} % | {:.2f} % | [{:.3f}, {:.3f}, {:.3f}] |\n", label,
                       100 * r.explained_ratio(0), FormatPercentInterval(r.pc1_share_ci95), 100 * r.explained_ratio(1),
                       100 * r.explained_ratio(2), r.pc1(0), r.pc1(1), r.pc1(2));
  };
  row("pooled (the paper's)", p);
  if (a.centred) row(fmt::format("centred per context ({} contexts)", a.centred->contexts.size()).c_str(), *a.centred);
  out += "\nExplained variance per component; PC1 95 % CI: cluster bootstrap over contexts (10 000 resamples, "
         "each context's points resampled together and the PCA refitted); loading sign: v_x component positive. Centred per context: each "
         "context's mean over the four anchors is subtracted before the fit, so context differences do not count as "
         "objective-induced variation.\n";
  if (!a.centred) out += "Centred per context: not computed (" + a.centred_note + ").\n";
  out += fmt::format("\nObjective-induced directions (vs Balanced): cos(M, S) = {:.3f}, cos(M, E) = {:.3f}, cos(S, E) = "
                     "{:.3f}\n",
                     p.cos_m_s, p.cos_m_e, p.cos_s_e);
  return out;
}

namespace {
nlohmann::json FitJson(const PcaReport& p) {
  nlohmann::json j;
  j["centring"] = CentringName(p.centring);
  j["conditions"] = p.conditions;
  j["contexts"] = p.contexts;
  j["n_points"] = p.n_points;
  j["explained_ratio"] = {p.explained_ratio(0), p.explained_ratio(1), p.explained_ratio(2)};
  j["pc1_share_ci95"] = p.pc1_share_ci95;
  j["pc1"] = {p.pc1(0), p.pc1(1), p.pc1(2)};
  j["cos"] = {{"motion_stability", p.cos_m_s}, {"motion_energy", p.cos_m_e}, {"stability_energy", p.cos_s_e}};
  for (const auto& [k, d] : p.directions) j["directions"][k] = {d(0), d(1), d(2)};
  for (const auto& pt : p.points)
    j["points"].push_back({{"context", pt.context}, {"condition", pt.condition},
                           {"action", {pt.action(0), pt.action(1), pt.action(2)}},
                           {"scores", {pt.scores(0), pt.scores(1), pt.scores(2)}}});
  return j;
}
}  // namespace

std::string RenderPcaJson(const PcaAnalysis& a) {
  nlohmann::json j = FitJson(a.pooled);
  j["centred_per_context"] = a.centred ? FitJson(*a.centred) : nlohmann::json(nullptr);
  if (!a.centred) j["centred_per_context_note"] = a.centred_note;
  return j.dump(2);
}

}  // namespace tracer::analysis

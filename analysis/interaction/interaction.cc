#include "analysis/interaction/interaction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <Eigen/Cholesky>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "analysis/common/context_spec.h"
#include "analysis/common/figure_kit.h"
#include "analysis/common/rows.h"
#include "analysis/common/stats.h"
#include "analysis/common/svg.h"
#include "analysis/common/text.h"
#include "analysis/compare/compare.h"
#include "core/common/error.h"
#include "core/model/perturbation.h"
#include "core/trial/trial.h"
#include "analysis/sql_sources.h"

namespace tracer::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Boundary window: decisions from 5 before to 10 after the crossing (−1 s to
// +2 s at the paper's 0.2 s).
constexpr int kBefore = 5, kAfter = 10;

struct Decision {
  std::string condition, context;
  std::int64_t episode_id = 0;
  double t_s = 0, x_m = 0, y_m = 0, error = 0;
  std::vector<double> z;
  std::int64_t perturbation_seed = 0;
  std::array<double, Response::kSize> abs_error{};  ///< |r̂ − r| per component
};

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Leave-one-context-out R² of a ridge probe z → y.
ProbeResult Probe(const std::string& name, const std::string& unit, const std::vector<const Decision*>& rows,
                  const std::vector<double>& y) {
  ProbeResult p{name, unit, kNaN, rows.size(), 0};
  if (rows.empty()) return p;
  const Eigen::Index d = static_cast<Eigen::Index>(rows[0]->z.size());
  std::map<std::string, std::vector<std::size_t>> by_context;
  for (std::size_t i = 0; i < rows.size(); ++i) by_context[rows[i]->context].push_back(i);
  // How many contexts differ from the most common per-context mean value.
  std::map<double, int> per_value;
  std::vector<double> means;
  for (const auto& [c, idx] : by_context) {
    double m = 0;
    for (std::size_t i : idx) m += y[i];
    means.push_back(m / static_cast<double>(idx.size()));
    ++per_value[means.back()];
  }
  const double common =
      std::max_element(per_value.begin(), per_value.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
  for (double v : means) p.contexts_varying += std::abs(v - common) > 1e-12 ? 1 : 0;
  std::vector<double> pred(rows.size(), kNaN);
  for (const auto& [held_out, test_idx] : by_context) {
    std::vector<std::size_t> train;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i]->context != held_out) train.push_back(i);
    if (train.empty()) continue;
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(d), sd = Eigen::VectorXd::Zero(d);
    for (std::size_t i : train) mu += Eigen::Map<const Eigen::VectorXd>(rows[i]->z.data(), d);
    mu /= static_cast<double>(train.size());
    for (std::size_t i : train)
      sd += (Eigen::Map<const Eigen::VectorXd>(rows[i]->z.data(), d) - mu).cwiseAbs2();
    sd = (sd / static_cast<double>(train.size())).cwiseSqrt().cwiseMax(1e-12);
    Eigen::MatrixXd x(static_cast<Eigen::Index>(train.size()), d + 1);
    Eigen::VectorXd t(static_cast<Eigen::Index>(train.size()));
    for (std::size_t r = 0; r < train.size(); ++r) {
      x(static_cast<Eigen::Index>(r), 0) = 1.0;
      x.row(static_cast<Eigen::Index>(r)).tail(d) =
          ((Eigen::Map<const Eigen::VectorXd>(rows[train[r]]->z.data(), d) - mu).cwiseQuotient(sd)).transpose();
      t(static_cast<Eigen::Index>(r)) = y[train[r]];
    }
    Eigen::MatrixXd a = x.transpose() * x;
    for (Eigen::Index k = 1; k < a.rows(); ++k) a(k, k) += 1.0;  // ridge λ = 1 on standardised z
    const Eigen::VectorXd w = a.ldlt().solve(x.transpose() * t);
    for (std::size_t i : test_idx) {
      const Eigen::VectorXd u = (Eigen::Map<const Eigen::VectorXd>(rows[i]->z.data(), d) - mu).cwiseQuotient(sd);
      pred[i] = w(0) + u.dot(w.tail(d));
    }
  }
  const double ybar = Mean(y);
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    ss_res += (y[i] - pred[i]) * (y[i] - pred[i]);
    ss_tot += (y[i] - ybar) * (y[i] - ybar);
  }
  p.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : kNaN;
  return p;
}


}  // namespace

InteractionReport ComputeInteraction(ResultStore& store, const Study& study) {
  const ExperimentSummary& experiment = study.experiment;
  InteractionReport r;
  r.experiment = experiment;
  r.palette = ConditionPalette(study);
  std::map<std::string, TerrainContext> contexts;
  for (const auto& [name, spec_json] : study.context_json) {
    TerrainContext c;
    if (ParseStoredContext(name, spec_json, c).empty()) contexts[name] = c;
  }
  std::array<std::string, Response::kSize> realised_columns, predicted_columns;
  for (int k = 0; k < Response::kSize; ++k) {
    realised_columns[k] = std::string("r_") + Response::kNames[k];
    predicted_columns[k] = std::string("rhat_") + Response::kNames[k];
  }
  std::vector<Decision> decisions;
  for (const QueryRows::Row row :
       RunQuery(store, sql::k_interaction_decisions_sql, {{":experiment_id", experiment.id}})) {
    Decision d{row.Text("condition"), row.Text("context"), row.Int("episode_id"), row.Double("t_s"),
               row.Double("base_x_m"), row.Double("base_y_m"), row.Double("response_error"), {}};
    for (const auto& v : nlohmann::json::parse(row.Text("z_json"), nullptr, false))
      if (v.is_number()) d.z.push_back(v.get<double>());
    d.perturbation_seed = row.OptInt("perturbation_seed").value_or(0);
    for (int k = 0; k < Response::kSize; ++k)
      d.abs_error[k] = std::abs(row.Double(predicted_columns[k]) - row.Double(realised_columns[k]));
    if (std::find(r.conditions.begin(), r.conditions.end(), d.condition) == r.conditions.end())
      r.conditions.push_back(d.condition);
    decisions.push_back(std::move(d));
  }
  if (decisions.empty())
    throw InputError("experiment '" + experiment.name + "' (id " + std::to_string(experiment.id) +
                     ") holds no decision with a response prediction: run an Interaction layer that predicts "
                     "(history, no_history)");
  // Mean error per condition and per (context, condition).
  std::map<std::string, std::vector<double>> by_condition;
  std::map<std::string, std::map<std::string, std::vector<double>>> by_context;
  std::vector<std::string> context_order;
  for (const Decision& d : decisions) {
    by_condition[d.condition].push_back(d.error);
    if (!by_context.count(d.context)) context_order.push_back(d.context);
    by_context[d.context][d.condition].push_back(d.error);
  }
  for (const auto& [c, v] : by_condition) r.mean_error[c] = Mean(v);
  for (const std::string& name : context_order) {
    InteractionContextRow row{name, {}};
    for (const auto& [c, v] : by_context[name]) row.mean_error[c] = Mean(v);
    r.contexts.push_back(row);
  }
  // Where the error comes from: each component's mean |r̂ − r|, and the
  // families' means of the context means.
  for (const char* name : Response::kNames) r.component_errors.components.push_back(name);
  {
    std::map<std::string, std::pair<std::array<double, Response::kSize>, int>> sums;
    for (const Decision& d : decisions) {
      auto& [sum, n] = sums[d.condition];
      for (int k = 0; k < Response::kSize; ++k) sum[k] += d.abs_error[k];
      ++n;
    }
    for (const auto& [c, sn] : sums) {
      std::vector<double> v;
      for (double x : sn.first) v.push_back(x / sn.second);
      r.component_errors.by_condition[c] = v;
    }
  }
  {
    std::map<std::string, std::map<std::string, std::vector<double>>> by_family;
    std::vector<std::string> order;
    for (const InteractionContextRow& row : r.contexts) {
      const auto spec = study.context_json.find(row.context);
      const std::string family =
          spec == study.context_json.end() ? "unknown" : DeriveDifficultyFromJson(row.context, spec->second).family;
      if (!by_family.count(family)) order.push_back(family);
      for (const auto& [c, v] : row.mean_error) by_family[family][c].push_back(v);
    }
    for (const std::string& f : order) {
      FamilyRow fr{f, 0, {}};
      for (const auto& [c, v] : by_family[f]) {
        fr.mean_error[c] = Mean(v);
        fr.contexts = static_cast<int>(v.size());
      }
      r.families.push_back(fr);
    }
  }
  for (std::size_t k = 1; k < r.conditions.size(); ++k) {
    BaselineComparison c;
    c.baseline = r.conditions[k];
    for (const InteractionContextRow& row : r.contexts) {
      if (!row.mean_error.count(r.conditions[0]) || !row.mean_error.count(c.baseline)) continue;
      const double a = row.mean_error.at(r.conditions[0]), b = row.mean_error.at(c.baseline);
      (a < b ? c.lower : a > b ? c.higher : c.ties)++;
      c.differences.push_back(a - b);
    }
    c.sign_p = SignTestTwoSided(c.lower, c.lower + c.higher);
    c.first_minus_baseline = ComparePaired(c.differences, 0.0);
    r.against.push_back(std::move(c));
  }
  // The ground each episode walked on: its context with the repeat's draw
  // applied (a patch given as a range sits where that repeat put it).
  std::map<std::int64_t, TerrainContext> walked;
  auto ground_of = [&](const Decision& d) -> const TerrainContext* {
    const auto ctx = contexts.find(d.context);
    if (ctx == contexts.end()) return nullptr;
    auto [it, fresh] = walked.try_emplace(d.episode_id);
    if (fresh)
      it->second = WalkedContext(ctx->second, DrawPerturbation(ctx->second.perturbation, d.perturbation_seed));
    return &it->second;
  };
  // Patch boundaries: per episode, the first decision whose interval ends
  // past the boundary is offset 0.
  std::map<std::string, std::vector<std::vector<double>>> bins;  // condition → offset → errors
  for (const std::string& c : r.conditions) bins[c].assign(kBefore + kAfter + 1, {});
  std::map<std::int64_t, std::vector<const Decision*>> episodes;
  for (const Decision& d : decisions) episodes[d.episode_id].push_back(&d);
  for (const auto& [id, rows] : episodes) {
    const TerrainContext* ground = ground_of(*rows[0]);
    if (ground == nullptr) continue;
    for (const GroundStrip& s : ground->GroundStrips())
      for (const double boundary : {s.x_from_m, s.x_to_m}) {
        std::size_t k = 0;
        while (k < rows.size() && rows[k]->x_m < boundary) ++k;
        if (k == rows.size()) continue;
        if (rows[0]->condition == r.conditions[0]) ++r.boundaries;
        for (int off = -kBefore; off <= kAfter; ++off) {
          const long j = static_cast<long>(k) + off;
          if (j >= 0 && j < static_cast<long>(rows.size())) bins[rows[0]->condition][off + kBefore].push_back(rows[j]->error);
        }
      }
  }
  const double dt = study.dt_decision_s;
  for (const std::string& c : r.conditions) {
    BoundaryCurve curve{c, {}, {}, {}};
    for (int off = -kBefore; off <= kAfter; ++off) {
      const std::vector<double>& v = bins[c][off + kBefore];
      curve.t_s.push_back(off * dt);
      curve.mean_error.push_back(Mean(v));
      curve.n.push_back(static_cast<int>(v.size()));
    }
    r.boundary.push_back(curve);
  }
  // Linear probe of the hidden properties from z.
  std::vector<const Decision*> probe_rows;
  for (const Decision& d : decisions)
    if (!d.z.empty() && (r.probe_condition.empty() || d.condition == r.probe_condition) && contexts.count(d.context)) {
      r.probe_condition = d.condition;
      probe_rows.push_back(&d);
    }
  if (!probe_rows.empty()) {
    std::vector<double> friction, compliance, payload;
    for (const Decision* d : probe_rows) {
      const TerrainContext& c = *ground_of(*d);
      const GroundMaterial g = c.GroundAt(d->x_m, d->y_m);
      friction.push_back(g.friction);
      compliance.push_back(g.rigid() ? 0.0 : 1e6 / g.contact_stiffness_Npm);
      payload.push_back(c.payload_kg);
    }
    r.probes.push_back(Probe("friction under the base", "1", probe_rows, friction));
    r.probes.push_back(Probe("compliance 1/k under the base", "mm/kN", probe_rows, compliance));
    r.probes.push_back(Probe("payload", "kg", probe_rows, payload));
  }
  return r;
}

std::string RenderInteractionMarkdown(const InteractionReport& r) {
  std::ostringstream o;
  o << "# Interaction — experiment '" << r.experiment.name << "' (id " << r.experiment.id << ")\n\n";
  o << "Mean normalised prediction error (RMS over the six response components of (r̂ − r)/σ, per decision):\n\n";
  o << "| context |";
  for (const std::string& c : r.conditions) o << " " << c << " |";
  if (r.conditions.size() >= 2) o << " ratio |";
  o << "\n|---|";
  for (std::size_t i = 0; i < r.conditions.size() + (r.conditions.size() >= 2 ? 1 : 0); ++i) o << "---|";
  o << "\n";
  auto ratio = [&](const std::map<std::string, double>& m) {
    if (r.conditions.size() < 2 || !m.count(r.conditions[0]) || !m.count(r.conditions[1])) return std::string();
    return " " + FixedOrDash(m.at(r.conditions[0]) / m.at(r.conditions[1]), 3) + " |";
  };
  for (const InteractionContextRow& row : r.contexts) {
    o << "| " << row.context << " |";
    for (const std::string& c : r.conditions) o << " " << FixedOrDash(row.mean_error.count(c) ? row.mean_error.at(c) : kNaN, 4) << " |";
    o << ratio(row.mean_error) << "\n";
  }
  o << "| **all decisions** |";
  for (const std::string& c : r.conditions) o << " **" << FixedOrDash(r.mean_error.at(c), 4) << "** |";
  o << ratio(r.mean_error) << "\n\n";
  for (const BaselineComparison& c : r.against)
    o << r.conditions[0] << " lower than " << c.baseline << " in " << c.lower << "/" << (c.lower + c.higher + c.ties)
      << " contexts (ties " << c.ties << "; sign test p " << FixedOrDash(c.sign_p, 4)
      << "). Mean difference of the context means (" << r.conditions[0] << " − " << c.baseline << ") "
      << FormatInterval(c.first_minus_baseline) << " (95 % cluster-bootstrap CI over contexts), Wilcoxon p "
      << FormatP(c.first_minus_baseline.wilcoxon_p) << ", effect size "
      << FixedOrDash(c.first_minus_baseline.effect_size, 2) << "; ratio of the means over all decisions "
      << FixedOrDash(r.mean_error.at(r.conditions[0]) / r.mean_error.at(c.baseline), 3) << ".\n\n";
  // A table's header: the leading columns, then one per condition.
  const auto header = [&](const std::vector<std::string>& leading) {
    o << "|";
    for (const std::string& l : leading) o << " " << l << " |";
    for (const std::string& c : r.conditions) o << " " << c << " |";
    o << "\n|";
    for (std::size_t i = 0; i < leading.size() + r.conditions.size(); ++i) o << "---|";
    o << "\n";
  };
  o << "## Where the error comes from\n\nMean |r̂ − r| per response component, in its unit, over all decisions:\n\n";
  header({"component"});
  for (std::size_t k = 0; k < r.component_errors.components.size(); ++k) {
    o << "| " << r.component_errors.components[k] << " |";
    for (const std::string& c : r.conditions) {
      const auto it = r.component_errors.by_condition.find(c);
      o << " " << FixedOrDash(it == r.component_errors.by_condition.end() ? kNaN : it->second[k], 4) << " |";
    }
    o << "\n";
  }
  o << "\nMean normalised error per family (the mean of its contexts' means):\n\n";
  header({"family", "contexts"});
  for (const FamilyRow& f : r.families) {
    o << "| " << f.family << " | " << f.contexts << " |";
    for (const std::string& c : r.conditions)
      o << " " << FixedOrDash(f.mean_error.count(c) ? f.mean_error.at(c) : kNaN, 4) << " |";
    o << "\n";
  }
  o << "\n## Around patch boundaries\n\n";
  if (r.boundaries == 0) {
    o << "No patch boundary was crossed.\n\n";
  } else {
    o << r.boundaries << " boundary crossings (" << r.conditions[0]
      << "); offset 0 is the decision interval in which the base passes the boundary.\n\n| t − t_cross [s] |";
    for (const BoundaryCurve& c : r.boundary) o << " " << c.condition << " |";
    o << "\n|---|";
    for (std::size_t i = 0; i < r.boundary.size(); ++i) o << "---|";
    o << "\n";
    for (std::size_t k = 0; k < r.boundary[0].t_s.size(); ++k) {
      o << "| " << FixedOrDash(r.boundary[0].t_s[k], 1) << " |";
      for (const BoundaryCurve& c : r.boundary) o << " " << FixedOrDash(c.mean_error[k], 4) << " (" << c.n[k] << ") |";
      o << "\n";
    }
    o << "\n";
  }
  o << "## Linear probe of the hidden properties from z\n\n";
  if (r.probes.empty()) {
    o << "No condition stores a non-empty z.\n";
  } else {
    o << "z of condition `" << r.probe_condition
      << "`; ridge probe (λ 1 on standardised z) fitted with each context left out in turn and evaluated on it.\n\n"
      << "| property | unit | R² (leave one context out) | decisions | contexts off the common value |\n"
      << "|---|---|---|---|---|\n";
    for (const ProbeResult& p : r.probes)
      o << "| " << p.property << " | " << p.unit << " | " << FixedOrDash(p.r2, 3) << " | " << p.rows << " | "
        << p.contexts_varying << " |\n";
  }
  return o.str();
}

std::string RenderInteractionJson(const InteractionReport& r) {
  nlohmann::json j;
  j["experiment"] = {{"id", r.experiment.id}, {"name", r.experiment.name}};
  j["conditions"] = r.conditions;
  j["mean_error"] = r.mean_error;
  nlohmann::json ctx = nlohmann::json::array();
  for (const InteractionContextRow& row : r.contexts) ctx.push_back({{"context", row.context}, {"mean_error", row.mean_error}});
  j["contexts"] = ctx;
  // The first comparison under its earlier keys, as before `against` existed.
  if (r.against.empty()) {
    j["first_lower"] = {{"lower", 0}, {"higher", 0}, {"ties", 0}, {"sign_p", 1.0}};
  } else {
    const BaselineComparison& second = r.against.front();
    j["first_lower"] = {
        {"lower", second.lower}, {"higher", second.higher}, {"ties", second.ties}, {"sign_p", second.sign_p}};
    j["first_minus_second"] = PairedComparisonJson(second.first_minus_baseline);
    j["first_minus_second"]["differences"] = second.differences;
  }
  nlohmann::json against = nlohmann::json::array();
  for (const BaselineComparison& c : r.against) {
    nlohmann::json e = {{"baseline", c.baseline}, {"lower", c.lower}, {"higher", c.higher}, {"ties", c.ties},
                        {"sign_p", c.sign_p},
                        {"ratio_of_means", r.mean_error.at(r.conditions[0]) / r.mean_error.at(c.baseline)}};
    e["first_minus_baseline"] = PairedComparisonJson(c.first_minus_baseline);
    e["first_minus_baseline"]["differences"] = c.differences;
    against.push_back(e);
  }
  j["against"] = against;
  j["component_errors"] = {{"components", r.component_errors.components},
                           {"mean_abs_error", r.component_errors.by_condition}};
  nlohmann::json families = nlohmann::json::array();
  for (const FamilyRow& f : r.families)
    families.push_back({{"family", f.family}, {"contexts", f.contexts}, {"mean_error", f.mean_error}});
  j["families"] = families;
  nlohmann::json b = nlohmann::json::array();
  for (const BoundaryCurve& c : r.boundary) {
    nlohmann::json e = nlohmann::json::array();
    for (double v : c.mean_error) e.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
    b.push_back({{"condition", c.condition}, {"t_s", c.t_s}, {"mean_error", e}, {"n", c.n}});
  }
  j["boundary"] = {{"crossings", r.boundaries}, {"curves", b}};
  nlohmann::json p = nlohmann::json::array();
  for (const ProbeResult& x : r.probes)
    p.push_back({{"property", x.property}, {"unit", x.unit},
                 {"r2", std::isfinite(x.r2) ? nlohmann::json(x.r2) : nlohmann::json()}, {"decisions", x.rows},
                 {"contexts_varying", x.contexts_varying}});
  j["probe"] = {{"condition", r.probe_condition}, {"results", p}};
  return j.dump(2);
}

std::string RenderBoundaryFigure(const InteractionReport& r) {
  constexpr double kW = 560, kH = 300, kLeft = 60, kRight = 20, kTop = 44, kBottom = 50;
  double hi = 0;
  for (const BoundaryCurve& c : r.boundary)
    for (double v : c.mean_error)
      if (std::isfinite(v)) hi = std::max(hi, v);
  const auto [ya, yb] = svg::NiceRange(0.0, hi > 0 ? hi : 1.0, 4);
  const std::vector<double>& t = r.boundary.empty() ? std::vector<double>{} : r.boundary[0].t_s;
  const double t0 = t.empty() ? -1.0 : t.front(), t1 = t.empty() ? 2.0 : t.back();
  const svg::LinearScale x{t0, t1, kLeft, kW - kRight}, y{ya, yb, kH - kBottom, kTop};
  svg::Writer w(kW, kH, "fig-interaction-boundaries", "Prediction error around patch boundaries",
                "Mean normalised prediction error against the time since the base crossed a patch boundary, per "
                "condition");
  fig::Title(w, kLeft, 18, "Prediction error around patch boundaries (" + std::to_string(r.boundaries) + " crossings)");
  fig::Axis(w, true, y, svg::NiceTicks(ya, yb, 4), kLeft, kW - kRight, "mean error");
  fig::Axis(w, false, x, svg::NiceTicks(t0, t1, 6), kH - kBottom, kTop, "time since the crossing [s]");
  w.Element("line", {{"x1", x(0)}, {"x2", x(0)}, {"y1", kTop}, {"y2", kH - kBottom}, {"stroke", fig::kMuted},
                     {"stroke-dasharray", "4 3"}});
  for (const BoundaryCurve& c : r.boundary) {
    std::string pts;
    for (std::size_t k = 0; k < c.t_s.size(); ++k)
      if (std::isfinite(c.mean_error[k]))
        pts += (pts.empty() ? "" : " ") + svg::Num(x(c.t_s[k]), 1) + "," + svg::Num(y(c.mean_error[k]), 1);
    svg::Attrs a = {{"points", pts}, {"fill", "none"}, {"stroke", r.palette.Colour(c.condition)},
                    {"stroke-width", 2}, {"data-condition", c.condition}};
    if (!r.palette.Dash(c.condition).empty()) a.push_back({"stroke-dasharray", r.palette.Dash(c.condition)});
    w.Element("polyline", a);
  }
  fig::Legend(w, kLeft, 34, r.conditions, r.palette, fig::Swatch::kLine);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + w.Finish();
}

}  // namespace tracer::analysis

#include "core/calibration/fit.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <variant>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "core/calibration/context_descriptor.h"
#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/common/json_file.h"
#include "core/model/stored_context.h"
#include "core/records/role.h"
#include "core/model/terrain.h"
#include "core/store/result_store.h"
#include "core/store/sql_value.h"

namespace tracer::calibration {

using nlohmann::json;
using json_io::Bad;

namespace {

// The walk every episode makes: from the world origin (where the episode
// loop resets the robot) to the goal the experiment's task places.
Eigen::Vector2d GoalOf(const json& spec) {
  const json task = spec.value("task", json::object());
  const double distance = task.value("goal_distance_m", 3.0);  // TaskSpec's defaults
  const double bearing = task.value("goal_bearing_rad", 0.0);
  return distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
}

Eigen::VectorXd StandardisedRow(const RegretModel& m, const std::vector<double>& x) {
  Eigen::VectorXd row(m.feature_mean.size() + 1);
  row(0) = 1.0;
  for (Eigen::Index k = 0; k < m.feature_mean.size(); ++k)
    row(k + 1) = (x[static_cast<std::size_t>(k)] - m.feature_mean(k)) / m.feature_scale(k);
  return row;
}

std::size_t Nearest(const std::vector<Candidate>& candidates, const std::array<double, 3>& beta) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < candidates.size(); ++b) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (candidates[b].beta[k] - beta[k]) * (candidates[b].beta[k] - beta[k]);
    if (d < best_d - 1e-12) best_d = d, best = b;
  }
  return best;
}

// Mean regret on `table` of a picking rule pick(context, preference index).
template <class Pick>
MethodRegret Score(const std::string& method, const CalibrationTable& table,
                   const std::vector<std::array<double, 3>>& preferences, Pick pick) {
  MethodRegret r;
  r.method = method;
  for (std::size_t p = 0; p < preferences.size(); ++p) {
    double sum = 0;
    for (std::size_t c = 0; c < table.contexts.size(); ++c) sum += table.Regret(c, pick(c, p), preferences[p]);
    r.per_preference.push_back(sum / static_cast<double>(table.contexts.size()));
  }
  for (double x : r.per_preference) r.mean += x / static_cast<double>(r.per_preference.size());
  return r;
}

void SameCandidates(const CalibrationTable& a, const CalibrationTable& b, const std::filesystem::path& db) {
  bool same = a.candidates.size() == b.candidates.size();
  for (std::size_t i = 0; same && i < a.candidates.size(); ++i)
    for (int k = 0; k < 3; ++k) same = same && std::abs(a.candidates[i].beta[k] - b.candidates[i].beta[k]) < 1e-9;
  if (!same)
    throw InputError(db.string() + ": the validation sweep's candidate β (its conditions, in order) differ from "
                     "the training sweep's");
}

json RegretJson(const MethodRegret& r) { return {{"method", r.method}, {"mean", r.mean}, {"per_preference", r.per_preference}}; }

}  // namespace

CalibrationTable LoadCalibrationTable(const std::filesystem::path& db) {
  if (const std::string problem = DatabaseFileProblem(db); !problem.empty())
    throw InputError(db.string() + ": expected a calibration sweep's result database (tracer run), found " + problem);
  const std::string label = db.string();
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  const QueryResult experiments =
      store->Query("SELECT experiment_id, name, coalesce(identity_hash, spec_hash), spec_json FROM experiment");
  if (experiments.rows.size() != 1)
    throw InputError(label + ": expected exactly one experiment (a calibration sweep), found " +
                     std::to_string(experiments.rows.size()));
  const auto& x = experiments.rows.front();
  const std::map<std::string, SqlValue> id = {{":x", x[0]}};
  CalibrationTable t;
  t.experiment = SqlText(x[1]);
  t.identity_hash = SqlText(x[2]);
  const Eigen::Vector2d goal = GoalOf(json::parse(SqlText(x[3]), nullptr, false));

  // Each condition is a candidate β: the β its Objective chose, which a
  // calibration sweep holds fixed over every decision (min = max).
  std::map<std::string, std::size_t> cand_index;
  std::optional<std::size_t> balanced;
  for (const auto& row : store->Query(
           "SELECT k.name, coalesce(k.role, ''), min(d.beta_m), min(d.beta_s), min(d.beta_e), "
           "max(d.beta_m) - min(d.beta_m) + max(d.beta_s) - min(d.beta_s) + max(d.beta_e) - min(d.beta_e) "
           "FROM condition k LEFT JOIN episode e ON e.condition_id = k.condition_id "
           "LEFT JOIN decision d ON d.episode_id = e.episode_id WHERE k.experiment_id = :x "
           "GROUP BY k.condition_id ORDER BY k.condition_id",
           id).rows) {
    const std::string name = SqlText(row[0]);
    if (std::holds_alternative<std::monostate>(row[2]))
      throw InputError(label + ": condition '" + name + "' has no stored decision, so its candidate β is unknown");
    if (SqlReal(row[5]) != 0.0)
      throw InputError(label + ": condition '" + name +
                       "': the β its Objective chose varies across decisions; a calibration sweep's conditions hold β "
                       "fixed (the anchor Objective)");
    if (SqlText(row[1]) == RoleName(Role::kBalanced)) balanced = t.candidates.size();
    cand_index[name] = t.candidates.size();
    t.candidates.push_back({name, {SqlReal(row[2]), SqlReal(row[3]), SqlReal(row[4])}});
  }
  if (t.candidates.empty()) throw InputError(label + ": the experiment has no conditions");

  // Outcomes [context][candidate]; an episode that is missing or did not
  // complete counts as not reaching the goal.
  std::map<std::string, std::vector<PhysicalOutcome>> outcomes;
  std::map<std::string, std::vector<double>> features;
  std::vector<std::string> order;
  for (const auto& row : store->Query("SELECT name, spec_json FROM context WHERE experiment_id = :x ORDER BY context_id", id).rows) {
    const std::string name = SqlText(row[0]);
    TerrainContext ctx;
    if (const std::string why = ParseStoredContext(name, SqlText(row[1]), ctx); !why.empty())
      throw InputError(label + ": context '" + name + "': " + why);
    features[name] = ContextDescriptor(TerrainMap::FromContext(ctx), ctx.Features(), Eigen::Vector2d::Zero(), goal);
    outcomes[name].assign(t.candidates.size(), PhysicalOutcome{});
    order.push_back(name);
  }
  const QueryResult episodes = store->Query(
      "SELECT context, condition, status, outcome, completion_time_s, attitude_rms_rad, energy_J, episode_id "
      "FROM v_episode WHERE experiment_id = :x AND repeat_index = 0", id);
  for (const auto& row : episodes.rows) {
    PhysicalOutcome& j = outcomes.at(SqlText(row[0])).at(cand_index.at(SqlText(row[1])));
    j.reached_goal = SqlText(row[2]) == "done" && SqlText(row[3]) == "goal";
    j.completion_time_s = SqlReal(row[4]);
    j.attitude_rms_rad = SqlReal(row[5]);
    j.energy_J = SqlReal(row[6]);
    // A goal-reaching episode must have its three outcomes: a NULL or
    // non-finite one would make the normalised outcomes meaningless.
    for (std::size_t k = 4; j.reached_goal && k <= 6; ++k)
      if (!(std::isfinite(SqlReal(row[k])) && SqlReal(row[k]) >= 0.0))
        throw InputError(label + ": episode " + std::to_string(SqlInt(row[7])) + " (" + SqlText(row[1]) + " in " +
                         SqlText(row[0]) + "): " + episodes.columns[k] + ": expected a finite number >= 0, found " +
                         DescribeStored(row[k]));
  }
  for (const std::string& name : order) {
    const std::vector<PhysicalOutcome>& js = outcomes[name];
    const std::optional<PhysicalOutcome> ref =
        ContextReference(balanced ? std::optional<PhysicalOutcome>(js[*balanced]) : std::nullopt, js);
    if (!ref) continue;
    std::vector<NormalisedOutcome> row;
    for (const PhysicalOutcome& j : js) row.push_back(Normalise(j, *ref));
    t.contexts.push_back(name);
    t.features.push_back(features[name]);
    t.outcome.push_back(row);
    t.reference.push_back(*ref);
  }
  if (t.contexts.empty()) throw InputError(label + ": no context has an episode that reached the goal");
  return t;
}

ObjectiveFitSpec LoadObjectiveFitSpec(const std::filesystem::path& path) {
  const std::string file = path.string();
  const FitSpecHeader h =
      ReadFitSpecHeader(path, "an objective fit spec", {"preferences", "candidates"}, kRegretModelFormat);
  const json& j = h.json;
  ObjectiveFitSpec s;
  static_cast<FitSpecPaths&>(s) = h.paths;

  const json prefs = j.value("preferences", json());
  if (!prefs.is_array() || prefs.empty()) Bad(file, "/preferences", "a non-empty array of [η_M, η_S, η_E]", prefs);
  for (std::size_t i = 0; i < prefs.size(); ++i) {
    const json& e = prefs[i];
    const std::string p = "/preferences/" + std::to_string(i);
    bool ok = e.is_array() && e.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) ok = e[k].is_number() && e[k].get<double>() >= 0.0 && std::isfinite(e[k].get<double>());
    if (ok) ok = std::abs(e[0].get<double>() + e[1].get<double>() + e[2].get<double>() - 1.0) <= 1e-6;
    if (!ok) Bad(file, p, "3 non-negative numbers summing to 1", e);
    s.preferences.push_back({e[0].get<double>(), e[1].get<double>(), e[2].get<double>()});
  }

  const json c = j.value("candidates", json::object());
  if (!c.is_object()) Bad(file, "/candidates", "an object", c);
  for (const auto& [key, value] : c.items())
    if (key != "model_class" && key != "ridge_lambda" && key != "neighbours" && key != "min_success")
      Bad(file, "/candidates/" + key, "one of model_class, ridge_lambda, neighbours, min_success",
          json("unknown key '" + key + "'"));
  auto list = [&](const char* key, const json& fallback) {
    const json v = c.value(key, fallback);
    if (!v.is_array() || v.empty()) Bad(file, std::string("/candidates/") + key, "a non-empty array", v);
    return v;
  };
  const json classes = list("model_class", json::array({"ridge"}));
  const json lambdas = list("ridge_lambda", json::array({1.0}));
  const json ks = list("neighbours", json::array({3}));
  const json shares = list("min_success", json::array({0.0}));
  for (std::size_t i = 0; i < shares.size(); ++i)
    if (!shares[i].is_number() || shares[i].get<double>() < 0.0 || shares[i].get<double>() > 1.0)
      Bad(file, "/candidates/min_success/" + std::to_string(i), "a share in [0, 1]", shares[i]);
  for (std::size_t i = 0; i < lambdas.size(); ++i)
    if (!lambdas[i].is_number() || !(lambdas[i].get<double>() > 0.0) || !std::isfinite(lambdas[i].get<double>()))
      Bad(file, "/candidates/ridge_lambda/" + std::to_string(i), "a finite positive number", lambdas[i]);
  std::vector<int> neighbours;
  for (std::size_t i = 0; i < ks.size(); ++i)
    neighbours.push_back(static_cast<int>(
        json_io::Integer(ks[i], file, "/candidates/neighbours/" + std::to_string(i), 1, kMaxNeighbours)));
  for (const json& share : shares)
    for (std::size_t a = 0; a < classes.size(); ++a) {
      const json& cls = classes[a];
      const double m = share.get<double>();
      if (cls == "mean") {
        s.candidates.push_back({"mean", 0.0, 1, m});
      } else if (cls == "ridge") {
        for (const json& l : lambdas) s.candidates.push_back({"ridge", l.get<double>(), 1, m});
      } else if (cls == "knn") {
        for (const int k : neighbours) s.candidates.push_back({"knn", 0.0, k, m});
      } else {
        Bad(file, "/candidates/model_class/" + std::to_string(a), "\"mean\", \"ridge\" or \"knn\"", cls);
      }
    }
  return s;
}

std::size_t AnchorPick(const CalibrationTable& table, const std::array<double, 3>& eta) {
  return Nearest(table.candidates, eta);
}

DirectBetaRegression::DirectBetaRegression(const CalibrationTable& train,
                                           const std::vector<std::array<double, 3>>& preferences, double ridge_lambda)
    : candidates_(train.candidates), standardiser_(FitRegretModel(train, {"mean", 0.0, 1})) {
  const auto n = static_cast<Eigen::Index>(train.contexts.size());
  const Eigen::Index f = standardiser_.feature_mean.size();
  Eigen::MatrixXd design(n, f + 1);
  for (Eigen::Index c = 0; c < n; ++c)
    design.row(c) = StandardisedRow(standardiser_, train.features[static_cast<std::size_t>(c)]).transpose();
  Eigen::MatrixXd a = design.transpose() * design;
  for (Eigen::Index k = 1; k <= f; ++k) a(k, k) += ridge_lambda;
  const Eigen::LDLT<Eigen::MatrixXd> solver(a);
  for (const auto& eta : preferences) {
    Eigen::MatrixXd y(n, 3);
    for (Eigen::Index c = 0; c < n; ++c) {
      const auto& beta = train.candidates[train.Oracle(static_cast<std::size_t>(c), eta)].beta;
      y.row(c) << beta[0], beta[1], beta[2];
    }
    weights_.push_back(solver.solve(design.transpose() * y));
  }
}

std::size_t DirectBetaRegression::Pick(const std::vector<double>& features, std::size_t preference) const {
  const Eigen::VectorXd y = weights_.at(preference).transpose() * StandardisedRow(standardiser_, features);
  std::array<double, 3> beta{};
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += beta[k] = std::max(0.0, y(k));
  if (sum <= 0) beta = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  else for (double& b : beta) b /= sum;
  return Nearest(candidates_, beta);
}

ObjectiveFitSummary FitObjective(const ObjectiveFitSpec& spec) {
  const CalibrationTable train = LoadCalibrationTable(spec.train_db);
  const CalibrationTable validation = LoadCalibrationTable(spec.validation_db);
  if (train.identity_hash == validation.identity_hash)
    throw InputError(spec.file.string() + ": /validation_db: expected another experiment than /train_db, found the same (" +
                     train.experiment + ")");
  SameCandidates(train, validation, spec.validation_db);
  const auto& prefs = spec.preferences;

  ObjectiveFitSummary summary;
  summary.train_contexts = train.contexts.size();
  summary.validation_contexts = validation.contexts.size();
  summary.n_candidates = train.candidates.size();
  std::vector<RegretModel> models;
  for (const RegretModelChoice& choice : spec.candidates) {
    models.push_back(FitRegretModel(train, choice));
    const RegretModel& m = models.back();
    summary.validation.emplace_back(choice, Score(choice.Label(), validation, prefs, [&](std::size_t c, std::size_t p) {
                                      return m.Select(validation.features[c], prefs[p]);
                                    }));
  }
  for (std::size_t i = 1; i < summary.validation.size(); ++i)
    if (summary.validation[i].second.mean < summary.validation[summary.chosen].second.mean - 1e-12) summary.chosen = i;

  summary.anchor = Score("anchor (β = η)", validation, prefs,
                         [&](std::size_t, std::size_t p) { return AnchorPick(validation, prefs[p]); });
  summary.oracle = Score("oracle", validation, prefs,
                         [&](std::size_t c, std::size_t p) { return validation.Oracle(c, prefs[p]); });
  bool first = true;
  for (const RegretModelChoice& choice : spec.candidates) {
    if (choice.model_class != "ridge") continue;
    const DirectBetaRegression direct(train, prefs, choice.ridge_lambda);
    MethodRegret r = Score(fmt::format("direct context→β, ridge λ={:g}", choice.ridge_lambda), validation, prefs,
                           [&](std::size_t c, std::size_t p) { return direct.Pick(validation.features[c], p); });
    if (first || r.mean < summary.direct.mean - 1e-12) summary.direct = r, summary.direct_lambda = choice.ridge_lambda;
    first = false;
  }

  json candidates = json::array();
  for (const auto& [choice, r] : summary.validation)
    candidates.push_back({{"model", choice.Label()}, {"validation_regret", r.mean}});
  RegretModelFile out;
  out.model = models[summary.chosen];
  out.provenance = {{"fit_spec", spec.file.filename().string()},
                    {"fit_spec_sha256", spec.sha256},
                    {"train", {{"experiment", train.experiment}, {"identity_hash", train.identity_hash},
                               {"contexts", train.contexts.size()}}},
                    {"validation", {{"experiment", validation.experiment}, {"identity_hash", validation.identity_hash},
                                    {"contexts", validation.contexts.size()}}},
                    {"preferences", prefs},
                    {"validation_regret", RegretJson(summary.validation[summary.chosen].second)},
                    {"baselines", json::array({RegretJson(summary.anchor), RegretJson(summary.direct)})},
                    {"candidates", candidates},
                    {"chosen", summary.chosen}};
  SaveRegretModel(out, spec.output);
  summary.output = spec.output;
  return summary;
}

std::string FormatObjectiveFit(const ObjectiveFitSummary& s) {
  std::string o = fmt::format("mean regret on validation ({} contexts x {} candidates of beta):\n", s.validation_contexts,
                              s.n_candidates);
  auto row = [&o](const MethodRegret& r, const char* mark) {
    o += fmt::format("  {:<32} {:>8.4f}  [", r.method, r.mean);
    for (double x : r.per_preference) o += fmt::format(" {:.4f}", x);
    o += fmt::format(" ]{}\n", mark);
  };
  for (std::size_t i = 0; i < s.validation.size(); ++i) row(s.validation[i].second, i == s.chosen ? "  <- chosen" : "");
  row(s.anchor, "");
  row(s.direct, "");
  row(s.oracle, "");
  return o + fmt::format("{} training contexts; wrote {}\n", s.train_contexts, s.output.string());
}

}  // namespace tracer::calibration

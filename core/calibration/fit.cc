#include "core/calibration/fit.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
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
  if (FirstCandidateDifference(a.candidates, b.candidates))
    throw InputError(db.string() + ": the validation sweep's candidate β (its conditions, in order) differ from "
                     "the training sweep's");
}

// The componentwise mean of the goal-reaching outcomes; nothing when none is.
std::optional<PhysicalOutcome> MeanOfGoals(const std::vector<PhysicalOutcome>& cell) {
  PhysicalOutcome mean{true, 0, 0, 0};
  int goals = 0;
  for (const PhysicalOutcome& j : cell) {
    if (!j.reached_goal) continue;
    ++goals;
    mean.completion_time_s += j.completion_time_s;
    mean.attitude_rms_rad += j.attitude_rms_rad;
    mean.energy_J += j.energy_J;
  }
  if (goals == 0) return std::nullopt;
  mean.completion_time_s /= goals;
  mean.attitude_rms_rad /= goals;
  mean.energy_J /= goals;
  return mean;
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
  const json spec = json::parse(SqlText(x[3]), nullptr, false);
  const Eigen::Vector2d goal = GoalOf(spec);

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
    t.candidates.push_back({name, {SqlReal(row[2]), SqlReal(row[3]), SqlReal(row[4])}, SqlText(row[1])});
  }
  if (t.candidates.empty()) throw InputError(label + ": the experiment has no conditions");

  // Outcomes [context][candidate][repeat]; an episode that is missing or
  // did not complete counts as not reaching the goal.
  t.repeats = spec.is_object() && spec.value("repeats", json(1)).is_number_integer() ? spec.value("repeats", 1) : 1;
  if (t.repeats < 1) t.repeats = 1;
  const auto repeats = static_cast<std::size_t>(t.repeats);
  std::map<std::string, std::vector<std::vector<PhysicalOutcome>>> outcomes;
  std::map<std::string, std::vector<double>> features;
  std::vector<std::string> order;
  for (const auto& row : store->Query("SELECT name, spec_json FROM context WHERE experiment_id = :x ORDER BY context_id", id).rows) {
    const std::string name = SqlText(row[0]);
    TerrainContext ctx;
    if (const std::string why = ParseStoredContext(name, SqlText(row[1]), ctx); !why.empty())
      throw InputError(label + ": context '" + name + "': " + why);
    features[name] = ContextDescriptor(TerrainMap::FromContext(ctx), ctx.Features(), Eigen::Vector2d::Zero(), goal);
    outcomes[name].assign(t.candidates.size(), std::vector<PhysicalOutcome>(repeats));
    order.push_back(name);
  }
  const QueryResult episodes = store->Query(
      "SELECT context, condition, status, outcome, completion_time_s, attitude_rms_rad, energy_J, episode_id, repeat_index "
      "FROM v_episode WHERE experiment_id = :x", id);
  for (const auto& row : episodes.rows) {
    const auto r = static_cast<std::size_t>(SqlInt(row[8]));
    if (r >= repeats) continue;  // only the spec's repeats
    PhysicalOutcome& j = outcomes.at(SqlText(row[0])).at(cand_index.at(SqlText(row[1]))).at(r);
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
    const std::vector<std::vector<PhysicalOutcome>>& cells = outcomes[name];
    // The reference: Balanced's goal-reaching repeats averaged (with one
    // repeat: that episode), else the median of every goal-reaching episode.
    std::vector<PhysicalOutcome> all;
    for (const auto& cell : cells) all.insert(all.end(), cell.begin(), cell.end());
    std::optional<PhysicalOutcome> balanced_mean;
    if (balanced) balanced_mean = MeanOfGoals(cells[*balanced]);
    const std::optional<PhysicalOutcome> ref = ContextReference(balanced_mean, all);
    if (!ref) continue;
    std::vector<NormalisedOutcome> mean_row, goal_row;
    std::vector<double> share_row;
    for (const auto& cell : cells) {
      NormalisedOutcome mean{0, 0, 0}, goal_mean{0, 0, 0};
      int goals = 0;
      for (const PhysicalOutcome& j : cell) {
        const NormalisedOutcome n = Normalise(j, *ref);
        for (int k = 0; k < 3; ++k) mean[k] += n[k] / static_cast<double>(cell.size());
        if (!j.reached_goal) continue;
        ++goals;
        for (int k = 0; k < 3; ++k) goal_mean[k] += n[k];
      }
      for (double& v : goal_mean) v = goals > 0 ? v / goals : std::numeric_limits<double>::quiet_NaN();
      mean_row.push_back(mean);
      goal_row.push_back(goal_mean);
      share_row.push_back(static_cast<double>(goals) / static_cast<double>(cell.size()));
    }
    t.contexts.push_back(name);
    t.features.push_back(features[name]);
    t.outcome.push_back(mean_row);
    t.goal_outcome.push_back(goal_row);
    t.goal_share.push_back(share_row);
    t.reference.push_back(*ref);
  }
  if (t.contexts.empty()) throw InputError(label + ": no context has an episode that reached the goal");
  return t;
}

ObjectiveFitSpec LoadObjectiveFitSpec(const std::filesystem::path& path) {
  const std::string file = path.string();
  const FitSpecHeader h =
      ReadFitSpecHeader(path, "an objective fit spec", {"preferences", "candidates", "selection"}, kRegretModelFormat);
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

  const json selection = j.value("selection", json(kSelectValidation));
  if (selection != kSelectValidation && selection != kSelectLeaveOneContextOut)
    Bad(file, "/selection", fmt::format("\"{}\" or \"{}\"", kSelectValidation, kSelectLeaveOneContextOut), selection);
  s.selection = selection.get<std::string>();

  const json c = j.value("candidates", json::object());
  if (!c.is_object()) Bad(file, "/candidates", "an object", c);
  for (const auto& [key, value] : c.items())
    if (key != "model_class" && key != "ridge_lambda" && key != "neighbours" && key != "min_success" &&
        key != "beta_degree" && key != "feasibility_lambda")
      Bad(file, "/candidates/" + key,
          "one of model_class, ridge_lambda, neighbours, min_success, beta_degree, feasibility_lambda",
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
  const json degrees = list("beta_degree", json::array({2}));
  const json goal_lambdas = list("feasibility_lambda", json::array({1.0}));
  for (std::size_t i = 0; i < goal_lambdas.size(); ++i)
    if (!goal_lambdas[i].is_number() || !(goal_lambdas[i].get<double>() >= 0.0) || !std::isfinite(goal_lambdas[i].get<double>()))
      Bad(file, "/candidates/feasibility_lambda/" + std::to_string(i), "a finite number >= 0 (0: no goal model)",
          goal_lambdas[i]);
  std::vector<int> beta_degrees;
  for (std::size_t i = 0; i < degrees.size(); ++i)
    beta_degrees.push_back(static_cast<int>(
        json_io::Integer(degrees[i], file, "/candidates/beta_degree/" + std::to_string(i), 1, kMaxBetaDegree)));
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
      } else if (cls == "joint") {
        for (const int degree : beta_degrees)
          for (const json& goal : goal_lambdas)
            for (const json& l : lambdas) s.candidates.push_back({"joint", l.get<double>(), 1, m, degree, goal.get<double>()});
      } else {
        Bad(file, "/candidates/model_class/" + std::to_string(a), "\"mean\", \"ridge\", \"knn\" or \"joint\"", cls);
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

namespace {

// A fitted picking rule: the candidate it picks for context features and
// preference index p, and its own predicted Ω_η of that pick (NaN for a rule
// without an outcome model).
using Picker = std::function<std::pair<std::size_t, double>(const std::vector<double>&, std::size_t)>;
using Fitter = std::function<Picker(const CalibrationTable&)>;

// The mean regret of a rule on `evaluated`, out of sample: fitted once on
// `train`, or (leave_one_out) for every context of `evaluated` on the others.
OutOfSampleScore ScoreOutOfSample(const std::string& method, const Fitter& fit, const CalibrationTable& train,
                        const CalibrationTable& evaluated, bool leave_one_out,
                        const std::vector<std::array<double, 3>>& prefs) {
  OutOfSampleScore out;
  out.regret.method = method;
  out.regret.per_preference.assign(prefs.size(), 0.0);
  std::vector<double> predicted, realised;
  const Picker once = leave_one_out ? Picker() : fit(train);
  const auto n = static_cast<double>(evaluated.contexts.size());
  for (std::size_t c = 0; c < evaluated.contexts.size(); ++c) {
    const Picker pick = leave_one_out ? fit(evaluated.Without(c)) : once;
    for (std::size_t p = 0; p < prefs.size(); ++p) {
      const auto [b, omega] = pick(evaluated.features[c], p);
      out.regret.per_preference[p] += evaluated.Regret(c, b, prefs[p]) / n;
      if (std::isnan(omega)) continue;
      predicted.push_back(omega);
      realised.push_back(Omega(prefs[p], evaluated.outcome[c][b]));
    }
  }
  for (double x : out.regret.per_preference) out.regret.mean += x / static_cast<double>(prefs.size());
  out.curse = CalibrationOfPicks(predicted, realised);
  return out;
}

Fitter RegretModelFitter(const RegretModelChoice& choice, const std::vector<std::array<double, 3>>& prefs) {
  return [choice, prefs](const CalibrationTable& t) -> Picker {
    auto m = std::make_shared<RegretModel>(FitRegretModel(t, choice));
    return [m, prefs](const std::vector<double>& x, std::size_t p) {
      const std::size_t b = m->Select(x, prefs[p]);
      return std::make_pair(b, Omega(prefs[p], m->Predict(x, b)));
    };
  };
}

json CurseJson(const PickCalibration& c) {
  return {{"pairs", c.n}, {"mean_predicted_omega", c.mean_predicted}, {"mean_realised_omega", c.mean_realised},
          {"pearson_r", c.pearson_r}};
}

}  // namespace

PickCalibration CalibrationOfPicks(const std::vector<double>& predicted, const std::vector<double>& realised) {
  PickCalibration c;
  c.n = static_cast<int>(predicted.size());
  if (predicted.empty() || predicted.size() != realised.size()) return c;
  const double n = static_cast<double>(predicted.size());
  double mp = 0, mr = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) mp += predicted[i] / n, mr += realised[i] / n;
  double spr = 0, spp = 0, srr = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    spr += (predicted[i] - mp) * (realised[i] - mr);
    spp += (predicted[i] - mp) * (predicted[i] - mp);
    srr += (realised[i] - mr) * (realised[i] - mr);
  }
  c.mean_predicted = mp;
  c.mean_realised = mr;
  if (spp > 0 && srr > 0) c.pearson_r = spr / std::sqrt(spp * srr);
  return c;
}

OutOfSampleScore LeaveOneContextOut(const RegretModelChoice& choice, const CalibrationTable& pool,
                                    const std::vector<std::array<double, 3>>& preferences) {
  return ScoreOutOfSample(choice.Label(), RegretModelFitter(choice, preferences), pool, pool, true, preferences);
}

ObjectiveFitSummary FitObjective(const ObjectiveFitSpec& spec) {
  const CalibrationTable train = LoadCalibrationTable(spec.train_db);
  const CalibrationTable validation = LoadCalibrationTable(spec.validation_db);
  if (train.identity_hash == validation.identity_hash)
    throw InputError(spec.file.string() + ": /validation_db: expected another experiment than /train_db, found the same (" +
                     train.experiment + ")");
  SameCandidates(train, validation, spec.validation_db);
  const auto& prefs = spec.preferences;
  const bool loco = spec.selection == kSelectLeaveOneContextOut;
  // Leave-one-context-out scores every context of both sweeps; the
  // validation selection scores the validation sweep with train's fit.
  const CalibrationTable pool = loco ? CalibrationTable::Pool(train, "train", validation, "validation") : validation;

  ObjectiveFitSummary summary;
  summary.selection = spec.selection;
  summary.train_contexts = train.contexts.size();
  summary.validation_contexts = validation.contexts.size();
  summary.n_candidates = train.candidates.size();
  for (const RegretModelChoice& choice : spec.candidates) {
    const OutOfSampleScore r = ScoreOutOfSample(choice.Label(), RegretModelFitter(choice, prefs), train, pool, loco, prefs);
    summary.validation.emplace_back(choice, r.regret);
    summary.curse.push_back(r.curse);
  }
  for (std::size_t i = 1; i < summary.validation.size(); ++i)
    if (summary.validation[i].second.mean < summary.validation[summary.chosen].second.mean - 1e-12) summary.chosen = i;
  for (std::size_t i = 0; i < summary.validation.size(); ++i)
    if (summary.validation[i].first.model_class == "mean" &&
        (!summary.context_free || summary.validation[i].second.mean <
                                      summary.validation[*summary.context_free].second.mean - 1e-12))
      summary.context_free = i;

  summary.anchor = Score("anchor (β = η)", pool, prefs,
                         [&](std::size_t, std::size_t p) { return AnchorPick(pool, prefs[p]); });
  summary.oracle = Score("oracle", pool, prefs,
                         [&](std::size_t c, std::size_t p) { return pool.Oracle(c, prefs[p]); });
  bool first = true;
  for (const RegretModelChoice& choice : spec.candidates) {
    if (choice.model_class != "ridge") continue;
    const double lambda = choice.ridge_lambda;
    const Fitter direct = [&prefs, lambda](const CalibrationTable& t) -> Picker {
      auto d = std::make_shared<DirectBetaRegression>(t, prefs, lambda);
      return [d](const std::vector<double>& x, std::size_t p) {
        return std::make_pair(d->Pick(x, p), std::numeric_limits<double>::quiet_NaN());
      };
    };
    const MethodRegret r =
        ScoreOutOfSample(fmt::format("direct context→β, ridge λ={:g}", lambda), direct, train, pool, loco, prefs).regret;
    if (first || r.mean < summary.direct.mean - 1e-12) summary.direct = r, summary.direct_lambda = lambda;
    first = false;
  }

  json candidates = json::array();
  for (const auto& [choice, r] : summary.validation)
    candidates.push_back({{"model", choice.Label()}, {"validation_regret", r.mean}});
  RegretModelFile out;
  const RegretModelChoice& chosen = summary.validation[summary.chosen].first;
  out.model = FitRegretModel(loco ? pool : train, chosen);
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
  if (loco) {
    // What a report on fresh contexts needs to rebuild the baselines as the
    // choice saw them, and the chosen model's optimism.
    out.provenance["selection"] = spec.selection;
    out.provenance["fitted_on"] = "train + validation";
    out.provenance["winners_curse"] = CurseJson(summary.curse[summary.chosen]);
    out.provenance["direct_lambda"] = summary.direct_lambda;
    if (summary.context_free) {
      const RegretModelChoice& cf = summary.validation[*summary.context_free].first;
      out.provenance["context_free"] = {{"model", cf.Label()}, {"min_success", cf.min_success}};
    }
  }
  SaveRegretModel(out, spec.output);
  summary.output = spec.output;
  return summary;
}

std::string FormatObjectiveFit(const ObjectiveFitSummary& s) {
  const bool loco = s.selection == kSelectLeaveOneContextOut;
  std::string o =
      loco ? fmt::format("mean regret, leave one context out over train + validation ({} + {} contexts x {} candidates "
                         "of beta):\n",
                         s.train_contexts, s.validation_contexts, s.n_candidates)
           : fmt::format("mean regret on validation ({} contexts x {} candidates of beta):\n", s.validation_contexts,
                         s.n_candidates);
  auto row = [&o](const MethodRegret& r, const char* mark) {
    o += fmt::format("  {:<40} {:>8.4f}  [", r.method, r.mean);
    for (double x : r.per_preference) o += fmt::format(" {:.4f}", x);
    o += fmt::format(" ]{}\n", mark);
  };
  for (std::size_t i = 0; i < s.validation.size(); ++i) row(s.validation[i].second, i == s.chosen ? "  <- chosen" : "");
  row(s.anchor, "");
  row(s.direct, "");
  row(s.oracle, "");
  const PickCalibration& c = s.curse.at(s.chosen);
  o += fmt::format("winner's curse of the chosen model ({} out-of-sample picks): predicted omega {:.4f}, realised {:.4f}, "
                   "Pearson r {:.3f}\n",
                   c.n, c.mean_predicted, c.mean_realised, c.pearson_r);
  return o + fmt::format("{} training contexts; wrote {}{}\n", s.train_contexts, s.output.string(),
                         loco ? " (fitted on train + validation)" : "");
}

}  // namespace tracer::calibration

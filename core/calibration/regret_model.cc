#include "core/calibration/regret_model.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>

#include <Eigen/Cholesky>

#include "core/calibration/context_descriptor.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"
#include "core/common/param.h"
#include "core/common/sha256.h"

namespace tracer::calibration {

using nlohmann::json;
using json_io::Bad;

namespace {


double Omega3(const std::array<double, 3>& eta, const NormalisedOutcome& j) { return Omega(eta, j); }

std::size_t ArgMin(const std::vector<double>& v) {
  return static_cast<std::size_t>(std::min_element(v.begin(), v.end()) - v.begin());
}

Eigen::VectorXd Standardised(const RegretModel& m, const std::vector<double>& x) {
  TRACER_CHECK_MSG(static_cast<Eigen::Index>(x.size()) == m.feature_mean.size(),
                   "the context descriptor has " << x.size() << " components, the model " << m.feature_mean.size());
  Eigen::VectorXd out(m.feature_mean.size());
  for (Eigen::Index k = 0; k < out.size(); ++k) out(k) = (x[static_cast<std::size_t>(k)] - m.feature_mean(k)) / m.feature_scale(k);
  return out;
}

NormalisedOutcome MeanOver(const std::vector<std::vector<NormalisedOutcome>>& rows, const std::vector<std::size_t>& which,
                           std::size_t b) {
  NormalisedOutcome sum{0, 0, 0};
  for (std::size_t c : which)
    for (int k = 0; k < 3; ++k) sum[k] += rows[c][b][k];
  for (double& x : sum) x /= static_cast<double>(which.size());
  return sum;
}

// Reading: every access names the file and the JSON pointer.
struct Reader {
  std::string file;

  const json& At(const json& j, const std::string& pointer, const char* key, const char* expected) const {
    if (!j.is_object() || !j.contains(key)) Bad(file, pointer + "/" + key, expected, json());
    return j.at(key);
  }
  double Number(const json& j, const std::string& pointer) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) Bad(file, pointer, "a finite number", j);
    return j.get<double>();
  }
  std::vector<double> Numbers(const json& j, const std::string& pointer, std::size_t n) const {
    return json_io::Numbers(j, file, pointer, n);
  }
  Eigen::MatrixXd Matrix(const json& j, const std::string& pointer, std::size_t rows, std::size_t cols) const {
    return json_io::MatrixFrom(j, file, pointer, static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  }
};

}  // namespace

double CalibrationTable::Regret(std::size_t c, std::size_t b, const std::array<double, 3>& eta) const {
  return Omega3(eta, outcome.at(c).at(b)) - Omega3(eta, outcome[c][Oracle(c, eta)]);
}

std::size_t CalibrationTable::Oracle(std::size_t c, const std::array<double, 3>& eta) const {
  std::vector<double> omega;
  for (const NormalisedOutcome& j : outcome.at(c)) omega.push_back(Omega3(eta, j));
  return ArgMin(omega);
}

std::string RegretModelChoice::Label() const {
  const std::string feasible = min_success > 0 ? fmt::format(", B ≥ {:g} %", 100 * min_success) : "";
  if (model_class == "ridge") return fmt::format("ridge λ={:g}", ridge_lambda) + feasible;
  if (model_class == "knn") return fmt::format("knn k={}", neighbours) + feasible;
  return model_class + feasible;
}

namespace {

// What every candidate's prediction in one context shares: [1, standardised
// φ] (ridge), or the training contexts averaged (mean: all; knn: the k
// nearest) — computed once per context, not once per candidate.
struct Prepared {
  Eigen::VectorXd row;
  std::vector<std::size_t> contexts;
};

Prepared Prepare(const RegretModel& m, const std::vector<double>& features) {
  const Eigen::VectorXd x = Standardised(m, features);
  Prepared p;
  if (m.choice.model_class == "ridge") {
    p.row.resize(x.size() + 1);
    p.row(0) = 1.0;
    p.row.tail(x.size()) = x;
    return p;
  }
  p.contexts.resize(static_cast<std::size_t>(m.train_features.rows()));
  std::iota(p.contexts.begin(), p.contexts.end(), 0);
  if (m.choice.model_class == "knn") {
    std::vector<double> dist(p.contexts.size());
    for (std::size_t c = 0; c < dist.size(); ++c)
      dist[c] = (m.train_features.row(static_cast<Eigen::Index>(c)).transpose() - x).squaredNorm();
    std::stable_sort(p.contexts.begin(), p.contexts.end(), [&](std::size_t a, std::size_t z) { return dist[a] < dist[z]; });
    p.contexts.resize(std::min(p.contexts.size(), static_cast<std::size_t>(std::max(1, m.choice.neighbours))));
  }
  return p;
}

NormalisedOutcome PredictPrepared(const RegretModel& m, const Prepared& p, std::size_t b) {
  TRACER_CHECK_MSG(b < m.candidates.size(), "candidate " << b << " of " << m.candidates.size());
  if (m.choice.model_class != "ridge") return MeanOver(m.train_outcome, p.contexts, b);
  const Eigen::VectorXd y = m.weights[b].transpose() * p.row;
  return {y(0), y(1), y(2)};
}

}  // namespace

NormalisedOutcome RegretModel::Predict(const std::vector<double>& features, std::size_t b) const {
  return PredictPrepared(*this, Prepare(*this, features), b);
}

std::vector<double> RegretModel::Regrets(const std::vector<double>& features, const std::array<double, 3>& eta) const {
  const Prepared p = Prepare(*this, features);
  std::vector<double> omega;
  for (std::size_t b = 0; b < candidates.size(); ++b)
    omega.push_back(feasible[b] ? Omega3(eta, PredictPrepared(*this, p, b)) : std::numeric_limits<double>::infinity());
  const double best = *std::min_element(omega.begin(), omega.end());
  for (double& r : omega) r -= best;
  return omega;
}

std::size_t RegretModel::Select(const std::vector<double>& features, const std::array<double, 3>& eta) const {
  return ArgMin(Regrets(features, eta));
}

RegretModel FitRegretModel(const CalibrationTable& train, const RegretModelChoice& choice) {
  if (train.contexts.empty() || train.candidates.empty())
    throw InputError("the calibration table has no contexts or no candidates");
  if (choice.model_class != "mean" && choice.model_class != "ridge" && choice.model_class != "knn")
    throw InputError("regret model class '" + choice.model_class + "': expected mean, ridge or knn");
  const auto n = static_cast<Eigen::Index>(train.contexts.size());
  const auto f = static_cast<Eigen::Index>(train.features.front().size());
  Eigen::MatrixXd x(n, f);
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index k = 0; k < f; ++k) x(c, k) = train.features[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];

  RegretModel m;
  m.choice = choice;
  m.candidates = train.candidates;
  m.feature_names = ContextDescriptorNames();
  if (static_cast<Eigen::Index>(m.feature_names.size()) != f) m.feature_names.resize(static_cast<std::size_t>(f), "");
  m.feature_mean = x.colwise().mean().transpose();
  m.feature_scale.resize(f);
  for (Eigen::Index k = 0; k < f; ++k) {
    const double var = (x.col(k).array() - m.feature_mean(k)).square().mean();
    m.feature_scale(k) = var > 1e-24 ? std::sqrt(var) : 1.0;  // a constant feature carries no information
  }
  const Eigen::MatrixXd xs = (x.rowwise() - m.feature_mean.transpose()).array().rowwise() / m.feature_scale.transpose().array();

  // B: the candidates that reached the goal often enough in training (a
  // failed episode's Ĵ is kFailedComponent in every component).
  std::size_t n_feasible = 0;
  for (std::size_t b = 0; b < train.candidates.size(); ++b) {
    int goals = 0;
    for (const auto& row : train.outcome) goals += row[b][0] != kFailedComponent || row[b][1] != kFailedComponent;
    m.feasible.push_back(goals >= choice.min_success * static_cast<double>(n));
    n_feasible += m.feasible.back();
  }
  if (n_feasible == 0)
    throw InputError(fmt::format("no candidate reached the goal in {:g} % of the training contexts", 100 * choice.min_success));

  if (choice.model_class == "ridge") {
    Eigen::MatrixXd design(n, f + 1);
    design.col(0).setOnes();
    design.rightCols(f) = xs;
    Eigen::MatrixXd a = design.transpose() * design;
    for (Eigen::Index k = 1; k <= f; ++k) a(k, k) += choice.ridge_lambda;  // the intercept is not penalised
    const Eigen::LDLT<Eigen::MatrixXd> solver(a);
    for (std::size_t b = 0; b < train.candidates.size(); ++b) {
      Eigen::MatrixXd y(n, 3);
      for (Eigen::Index c = 0; c < n; ++c)
        for (int k = 0; k < 3; ++k) y(c, k) = train.outcome[static_cast<std::size_t>(c)][b][k];
      m.weights.push_back(solver.solve(design.transpose() * y));
    }
  } else {
    m.train_features = xs;
    m.train_outcome = train.outcome;
  }
  return m;
}

void SaveRegretModel(const RegretModelFile& file_model, const std::filesystem::path& file) {
  const RegretModel& m = file_model.model;
  json candidates = json::array();
  for (const Candidate& c : m.candidates) candidates.push_back({{"name", c.name}, {"beta", c.beta}});
  json j = {{"format", kRegretModelFormat},
            {"model_class", m.choice.model_class},
            {"ridge_lambda", m.choice.ridge_lambda},
            {"neighbours", m.choice.neighbours},
            {"min_success", m.choice.min_success},
            {"feasible", m.feasible},
            {"candidates", candidates},
            {"feature_names", m.feature_names},
            {"feature_mean", std::vector<double>(m.feature_mean.data(), m.feature_mean.data() + m.feature_mean.size())},
            {"feature_scale", std::vector<double>(m.feature_scale.data(), m.feature_scale.data() + m.feature_scale.size())},
            {"provenance", file_model.provenance}};
  if (m.choice.model_class == "ridge") {
    json w = json::array();
    for (const Eigen::MatrixXd& wb : m.weights) w.push_back(json_io::MatrixJson(wb));
    j["weights"] = w;
  } else {
    j["train_features"] = json_io::MatrixJson(m.train_features);
    json out = json::array();
    for (const auto& row : m.train_outcome) out.push_back(row);
    j["train_outcome"] = out;
  }
  WriteFileAtomically(file, j.dump(1) + "\n", "the regret model");
}

RegretModelFile LoadRegretModel(const std::filesystem::path& path) {
  const std::string text = json_io::ReadText(path, "the regret model");
  const Reader r{path.string()};
  const json j = json_io::ParseText(text, r.file, "a regret model written by tracer fit objective");
  if (!j.is_object() || j.value("format", json()) != kRegretModelFormat)
    Bad(r.file, "/format", std::string("\"") + kRegretModelFormat + "\"", j.is_object() ? j.value("format", json()) : j);
  RegretModelFile out;
  RegretModel& m = out.model;
  const json& cls = r.At(j, "", "model_class", "mean, ridge or knn");
  if (!cls.is_string() || (cls != "mean" && cls != "ridge" && cls != "knn")) Bad(r.file, "/model_class", "mean, ridge or knn", cls);
  m.choice.model_class = cls.get<std::string>();
  m.choice.ridge_lambda = r.Number(r.At(j, "", "ridge_lambda", "a number"), "/ridge_lambda");
  if (!(m.choice.ridge_lambda >= 0.0)) Bad(r.file, "/ridge_lambda", "a finite number >= 0", j["ridge_lambda"]);
  m.choice.neighbours = static_cast<int>(
      json_io::Integer(r.At(j, "", "neighbours", "an integer >= 1"), r.file, "/neighbours", 1, kMaxNeighbours));

  const json& cands = r.At(j, "", "candidates", "a non-empty array of {name, beta}");
  if (!cands.is_array() || cands.empty()) Bad(r.file, "/candidates", "a non-empty array of {name, beta}", cands);
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const std::string p = "/candidates/" + std::to_string(i);
    const json& name = r.At(cands[i], p, "name", "a string");
    if (!name.is_string()) Bad(r.file, p + "/name", "a string", name);
    const std::vector<double> beta = r.Numbers(r.At(cands[i], p, "beta", "3 numbers on the simplex"), p + "/beta", 3);
    if (!SimplexViolation({beta[0], beta[1], beta[2]}).empty())  // the rule every β of a spec obeys
      Bad(r.file, p + "/beta", "3 non-negative numbers summing to 1", cands[i]["beta"]);
    m.candidates.push_back({name.get<std::string>(), {beta[0], beta[1], beta[2]}});
  }
  m.choice.min_success = r.Number(r.At(j, "", "min_success", "a share in [0, 1]"), "/min_success");
  if (!(m.choice.min_success >= 0.0 && m.choice.min_success <= 1.0))
    Bad(r.file, "/min_success", "a share in [0, 1]", j["min_success"]);
  const json& feasible = r.At(j, "", "feasible", "one flag per candidate");
  bool any = false;
  if (!feasible.is_array() || feasible.size() != m.candidates.size())
    Bad(r.file, "/feasible", fmt::format("{} booleans (one per candidate)", m.candidates.size()), feasible);
  for (std::size_t b = 0; b < feasible.size(); ++b) {
    if (!feasible[b].is_boolean()) Bad(r.file, "/feasible/" + std::to_string(b), "a boolean", feasible[b]);
    m.feasible.push_back(feasible[b].get<bool>());
    any = any || m.feasible.back();
  }
  if (!any) Bad(r.file, "/feasible", "at least one feasible candidate", feasible);
  const json& names = r.At(j, "", "feature_names", "the context descriptor's names");
  if (names != json(ContextDescriptorNames()))
    Bad(r.file, "/feature_names", json(ContextDescriptorNames()).dump() + " (this build's context descriptor)", names);
  m.feature_names = ContextDescriptorNames();
  const std::size_t f = m.feature_names.size();
  const std::vector<double> mean = r.Numbers(r.At(j, "", "feature_mean", "numbers"), "/feature_mean", f);
  const std::vector<double> scale = r.Numbers(r.At(j, "", "feature_scale", "numbers"), "/feature_scale", f);
  for (std::size_t i = 0; i < f; ++i)
    if (!(scale[i] >= json_io::kMinScale && scale[i] <= json_io::kMaxScale))
      Bad(r.file, "/feature_scale/" + std::to_string(i), json_io::kScaleRange, scale[i]);
  m.feature_mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(f));
  m.feature_scale = Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(f));

  if (m.choice.model_class == "ridge") {
    const json& w = r.At(j, "", "weights", "one matrix per candidate");
    if (!w.is_array() || w.size() != m.candidates.size())
      Bad(r.file, "/weights", fmt::format("{} matrices (one per candidate)", m.candidates.size()), w);
    for (std::size_t b = 0; b < w.size(); ++b) m.weights.push_back(r.Matrix(w[b], "/weights/" + std::to_string(b), f + 1, 3));
  } else {
    const json& tf = r.At(j, "", "train_features", "one row per training context");
    if (!tf.is_array() || tf.empty()) Bad(r.file, "/train_features", "a non-empty array of rows", tf);
    m.train_features = r.Matrix(tf, "/train_features", tf.size(), f);
    const json& to = r.At(j, "", "train_outcome", "one row per training context");
    if (!to.is_array() || to.size() != tf.size()) Bad(r.file, "/train_outcome", fmt::format("{} rows", tf.size()), to);
    for (std::size_t c = 0; c < to.size(); ++c) {
      const std::string p = "/train_outcome/" + std::to_string(c);
      if (!to[c].is_array() || to[c].size() != m.candidates.size())
        Bad(r.file, p, fmt::format("{} outcomes (one per candidate)", m.candidates.size()), to[c]);
      std::vector<NormalisedOutcome> row;
      for (std::size_t b = 0; b < to[c].size(); ++b) {
        const std::vector<double> v = r.Numbers(to[c][b], p + "/" + std::to_string(b), 3);
        row.push_back({v[0], v[1], v[2]});
      }
      m.train_outcome.push_back(row);
    }
  }
  out.provenance = j.value("provenance", json::object());
  out.sha256 = Sha256Hex(text);
  return out;
}

}  // namespace tracer::calibration

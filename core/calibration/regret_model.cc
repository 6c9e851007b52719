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

double CalibrationTable::GoalShare(std::size_t c, std::size_t b) const {
  if (!goal_share.empty()) return goal_share.at(c).at(b);
  const NormalisedOutcome& j = outcome.at(c).at(b);
  return j[0] == kFailedComponent && j[1] == kFailedComponent && j[2] == kFailedComponent ? 0.0 : 1.0;
}

NormalisedOutcome CalibrationTable::GoalOutcome(std::size_t c, std::size_t b) const {
  if (!goal_outcome.empty()) return goal_outcome.at(c).at(b);
  if (GoalShare(c, b) > 0.0) return outcome.at(c).at(b);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, nan};
}

std::optional<std::size_t> FirstCandidateDifference(const std::vector<Candidate>& a, const std::vector<Candidate>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (std::abs(a[i].beta[k] - b[i].beta[k]) >= 1e-9) return i;
  if (a.size() != b.size()) return n;
  return std::nullopt;
}

CalibrationTable CalibrationTable::Pool(const CalibrationTable& a, const std::string& a_prefix,
                                        const CalibrationTable& b, const std::string& b_prefix) {
  if (FirstCandidateDifference(a.candidates, b.candidates))
    throw InputError("the " + b_prefix + " sweep's candidate β (its conditions, in order) differ from the " + a_prefix +
                     " sweep's");
  CalibrationTable t;
  t.experiment = a.experiment + " + " + b.experiment;
  t.identity_hash = a.identity_hash + "+" + b.identity_hash;
  t.candidates = a.candidates;
  t.repeats = std::max(a.repeats, b.repeats);
  for (const auto* part : {&a, &b}) {
    const std::string& prefix = part == &a ? a_prefix : b_prefix;
    for (std::size_t c = 0; c < part->contexts.size(); ++c) {
      t.contexts.push_back(prefix + "/" + part->contexts[c]);
      t.features.push_back(part->features[c]);
      t.outcome.push_back(part->outcome[c]);
      t.reference.push_back(part->reference.empty() ? PhysicalOutcome{} : part->reference[c]);
      std::vector<double> share;
      std::vector<NormalisedOutcome> goal;
      for (std::size_t k = 0; k < t.candidates.size(); ++k) {
        share.push_back(part->GoalShare(c, k));
        goal.push_back(part->GoalOutcome(c, k));
      }
      t.goal_share.push_back(share);
      t.goal_outcome.push_back(goal);
    }
  }
  return t;
}

namespace {
template <class Keep>
CalibrationTable Select(const CalibrationTable& t, Keep keep) {
  CalibrationTable out;
  out.experiment = t.experiment;
  out.identity_hash = t.identity_hash;
  out.candidates = t.candidates;
  out.repeats = t.repeats;
  for (std::size_t c = 0; c < t.contexts.size(); ++c) {
    if (!keep(c)) continue;
    out.contexts.push_back(t.contexts[c]);
    out.features.push_back(t.features[c]);
    out.outcome.push_back(t.outcome[c]);
    if (!t.reference.empty()) out.reference.push_back(t.reference[c]);
    if (!t.goal_share.empty()) out.goal_share.push_back(t.goal_share[c]);
    if (!t.goal_outcome.empty()) out.goal_outcome.push_back(t.goal_outcome[c]);
  }
  return out;
}
}  // namespace

CalibrationTable CalibrationTable::Without(std::size_t c) const {
  return Select(*this, [c](std::size_t i) { return i != c; });
}

CalibrationTable CalibrationTable::Only(std::size_t c) const {
  return Select(*this, [c](std::size_t i) { return i == c; });
}

Eigen::VectorXd JointFeatures(const Eigen::VectorXd& phi, const std::array<double, 3>& beta, int beta_degree) {
  // Monomials of (β_M, β_S) up to the degree; β_E = 1 − β_M − β_S carries
  // nothing more on the simplex.
  std::vector<double> b;
  for (int total = 1; total <= beta_degree; ++total)
    for (int i = total; i >= 0; --i) b.push_back(std::pow(beta[0], i) * std::pow(beta[1], total - i));
  const auto nb = static_cast<Eigen::Index>(b.size());
  const Eigen::Index nf = phi.size();
  Eigen::VectorXd psi(1 + nf + nb + nf * nb);
  psi(0) = 1.0;
  psi.segment(1, nf) = phi;
  for (Eigen::Index i = 0; i < nb; ++i) psi(1 + nf + i) = b[static_cast<std::size_t>(i)];
  for (Eigen::Index k = 0; k < nf; ++k)
    for (Eigen::Index i = 0; i < nb; ++i) psi(1 + nf + nb + k * nb + i) = phi(k) * b[static_cast<std::size_t>(i)];
  return psi;
}

std::string RegretModelChoice::Label() const {
  const std::string feasible = min_success > 0 ? fmt::format(", B ≥ {:g} %", 100 * min_success) : "";
  if (model_class == "ridge") return fmt::format("ridge λ={:g}", ridge_lambda) + feasible;
  if (model_class == "knn") return fmt::format("knn k={}", neighbours) + feasible;
  if (model_class == "joint") {
    const std::string goal = feasibility_lambda > 0 ? fmt::format(", goal model λ={:g}", feasibility_lambda) : "";
    return fmt::format("joint deg {} λ={:g}", beta_degree, ridge_lambda) + goal + feasible;
  }
  return model_class + feasible;
}

namespace {

// What every candidate's prediction in one context shares: [1, standardised
// φ] (ridge), or the training contexts averaged (mean: all; knn: the k
// nearest) — computed once per context, not once per candidate.
struct Prepared {
  Eigen::VectorXd row;  // ridge: [1, standardised φ]; joint: standardised φ
  std::vector<std::size_t> contexts;
};

double Logistic(double logit) { return 1.0 / (1.0 + std::exp(-logit)); }

Prepared Prepare(const RegretModel& m, const std::vector<double>& features) {
  const Eigen::VectorXd x = Standardised(m, features);
  Prepared p;
  if (m.choice.model_class == "joint") {
    p.row = x;
    return p;
  }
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

double GoalProbabilityPrepared(const RegretModel& m, const Prepared& p, std::size_t b) {
  if (m.choice.model_class != "joint" || m.joint_feasibility.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return Logistic(m.joint_feasibility.dot(JointFeatures(p.row, m.candidates[b].beta, m.choice.beta_degree)));
}

NormalisedOutcome PredictPrepared(const RegretModel& m, const Prepared& p, std::size_t b) {
  TRACER_CHECK_MSG(b < m.candidates.size(), "candidate " << b << " of " << m.candidates.size());
  if (m.choice.model_class == "joint") {
    const Eigen::VectorXd psi = JointFeatures(p.row, m.candidates[b].beta, m.choice.beta_degree);
    const Eigen::VectorXd y = m.joint_outcome.transpose() * psi;
    NormalisedOutcome j{};
    // A goal-reaching Ĵ lies in [0, kFailedComponent]; so does the expectation.
    for (int k = 0; k < 3; ++k) j[k] = std::clamp(y(k), 0.0, kFailedComponent);
    if (m.joint_feasibility.size() == 0) return j;
    const double goal = Logistic(m.joint_feasibility.dot(psi));
    for (double& x : j) x = goal * x + (1.0 - goal) * kFailedComponent;
    return j;
  }
  if (m.choice.model_class != "ridge") return MeanOver(m.train_outcome, p.contexts, b);
  const Eigen::VectorXd y = m.weights[b].transpose() * p.row;
  return {y(0), y(1), y(2)};
}

}  // namespace

NormalisedOutcome RegretModel::Predict(const std::vector<double>& features, std::size_t b) const {
  return PredictPrepared(*this, Prepare(*this, features), b);
}

double RegretModel::GoalProbability(const std::vector<double>& features, std::size_t b) const {
  return GoalProbabilityPrepared(*this, Prepare(*this, features), b);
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

namespace {

// Weighted ridge regression: argmin Σ w_i |y_i − θᵀψ_i|² + λ |θ without the intercept|².
Eigen::MatrixXd WeightedRidge(const Eigen::MatrixXd& psi, const Eigen::VectorXd& w, const Eigen::MatrixXd& y,
                              double lambda) {
  Eigen::MatrixXd a = psi.transpose() * w.asDiagonal() * psi;
  for (Eigen::Index k = 1; k < a.rows(); ++k) a(k, k) += lambda;
  a.diagonal().array() += 1e-12;  // an intercept without any weighted row
  return Eigen::LDLT<Eigen::MatrixXd>(a).solve(psi.transpose() * w.asDiagonal() * y);
}

// Ridge-penalised logistic regression of the goal share y_i ∈ [0, 1] over
// w_i episodes (a binomial likelihood), by Newton's method from θ = 0. The
// penalty keeps the optimum finite when goals separate perfectly.
Eigen::VectorXd RidgeLogistic(const Eigen::MatrixXd& psi, const Eigen::VectorXd& w, const Eigen::VectorXd& y,
                              double lambda) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(psi.cols());
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(psi.cols(), lambda);
  penalty(0) = 0.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd p = (psi * theta).unaryExpr([](double z) { return Logistic(z); });
    const Eigen::VectorXd gradient = psi.transpose() * (w.array() * (p - y).array()).matrix() +
                                     (penalty.array() * theta.array()).matrix();
    const Eigen::VectorXd curvature = w.array() * p.array() * (1.0 - p.array());
    Eigen::MatrixXd hessian = psi.transpose() * curvature.asDiagonal() * psi;
    hessian.diagonal() += penalty;
    hessian.diagonal().array() += 1e-12;  // an unpenalised intercept with every p at 0 or 1
    const Eigen::VectorXd step = Eigen::LDLT<Eigen::MatrixXd>(hessian).solve(gradient);
    theta -= step;
    if (step.lpNorm<Eigen::Infinity>() < 1e-10) break;
  }
  return theta;
}

// The joint class: every (context, candidate) cell is one row of ψ.
void FitJoint(const CalibrationTable& train, const Eigen::MatrixXd& xs, RegretModel& m) {
  const std::size_t nc = train.contexts.size(), nb = train.candidates.size();
  const Eigen::Index d = JointFeatures(xs.row(0).transpose(), train.candidates[0].beta, m.choice.beta_degree).size();
  Eigen::MatrixXd psi(static_cast<Eigen::Index>(nc * nb), d);
  Eigen::VectorXd share(psi.rows());
  Eigen::MatrixXd mean(psi.rows(), 3), goal(psi.rows(), 3);
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t b = 0; b < nb; ++b) {
      const auto i = static_cast<Eigen::Index>(c * nb + b);
      psi.row(i) = JointFeatures(xs.row(static_cast<Eigen::Index>(c)).transpose(), train.candidates[b].beta,
                                 m.choice.beta_degree).transpose();
      share(i) = train.GoalShare(c, b);
      const NormalisedOutcome g = train.GoalOutcome(c, b);
      for (int k = 0; k < 3; ++k) {
        mean(i, k) = train.outcome[c][b][k];
        goal(i, k) = share(i) > 0 ? g[k] : 0.0;  // weight 0 below
      }
    }
  const double episodes = static_cast<double>(std::max(1, train.repeats));
  if (m.choice.feasibility_lambda <= 0) {
    m.joint_outcome = WeightedRidge(psi, Eigen::VectorXd::Ones(psi.rows()), mean, m.choice.ridge_lambda);
    return;
  }
  // Ĵ of goal-reaching episodes, each cell weighted by how many reached it.
  m.joint_outcome = WeightedRidge(psi, share * episodes, goal, m.choice.ridge_lambda);
  m.joint_feasibility =
      RidgeLogistic(psi, Eigen::VectorXd::Constant(psi.rows(), episodes), share, m.choice.feasibility_lambda);
}

}  // namespace

RegretModel FitRegretModel(const CalibrationTable& train, const RegretModelChoice& choice) {
  if (train.contexts.empty() || train.candidates.empty())
    throw InputError("the calibration table has no contexts or no candidates");
  if (choice.model_class != "mean" && choice.model_class != "ridge" && choice.model_class != "knn" &&
      choice.model_class != "joint")
    throw InputError("regret model class '" + choice.model_class + "': expected mean, ridge, knn or joint");
  if (choice.model_class == "joint" && (choice.beta_degree < 1 || choice.beta_degree > kMaxBetaDegree))
    throw InputError(fmt::format("joint regret model: beta_degree {} outside 1 … {}", choice.beta_degree, kMaxBetaDegree));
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
  } else if (choice.model_class == "joint") {
    FitJoint(train, xs, m);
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
  } else if (m.choice.model_class == "joint") {
    j["beta_degree"] = m.choice.beta_degree;
    j["feasibility_lambda"] = m.choice.feasibility_lambda;
    j["joint_outcome"] = json_io::MatrixJson(m.joint_outcome);
    if (m.joint_feasibility.size() > 0)
      j["joint_feasibility"] =
          std::vector<double>(m.joint_feasibility.data(), m.joint_feasibility.data() + m.joint_feasibility.size());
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
  const char* classes = "mean, ridge, knn or joint";
  const json& cls = r.At(j, "", "model_class", classes);
  if (!cls.is_string() || (cls != "mean" && cls != "ridge" && cls != "knn" && cls != "joint"))
    Bad(r.file, "/model_class", classes, cls);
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
    m.candidates.push_back({name.get<std::string>(), {beta[0], beta[1], beta[2]}, ""});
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
  } else if (m.choice.model_class == "joint") {
    m.choice.beta_degree = static_cast<int>(json_io::Integer(r.At(j, "", "beta_degree", "an integer from 1 to 4"),
                                                             r.file, "/beta_degree", 1, kMaxBetaDegree));
    m.choice.feasibility_lambda = r.Number(r.At(j, "", "feasibility_lambda", "a number >= 0"), "/feasibility_lambda");
    if (!(m.choice.feasibility_lambda >= 0.0)) Bad(r.file, "/feasibility_lambda", "a finite number >= 0", j["feasibility_lambda"]);
    const auto d = static_cast<std::size_t>(
        JointFeatures(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(f)), {1, 0, 0}, m.choice.beta_degree).size());
    m.joint_outcome = r.Matrix(r.At(j, "", "joint_outcome", "a matrix"), "/joint_outcome", d, 3);
    if (m.choice.feasibility_lambda > 0) {
      const std::vector<double> theta =
          r.Numbers(r.At(j, "", "joint_feasibility", "the goal model's weights"), "/joint_feasibility", d);
      m.joint_feasibility = Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(d));
    }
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

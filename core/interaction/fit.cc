#include "core/interaction/fit.h"

#include <optional>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/json_file.h"

namespace tracer {

using nlohmann::json;

namespace {

// Lower bounds of the response scales σ, so that a component that barely
// varies in the training data (sinkage on rigid ground) cannot turn
// numerical noise into a large normalised error: 5 mm/s, 5 mrad/s, 2 mm,
// 2 mm/s, 1 W, 0.5 mm.
constexpr std::array<double, Response::kSize> kSigmaFloor = {0.005, 0.005, 0.002, 0.002, 1.0, 0.0005};

struct Design {
  Eigen::MatrixXd now, hist, y;  // rows × features / responses
};

// φ_hist rows, or with `privileged` the context's true properties instead.
Design Build(const ResponseDataset& data, int intervals, bool privileged) {
  const std::size_t n = data.rows();
  Design d;
  d.now.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(CurrentFeatureNames().size()));
  d.hist.resize(static_cast<Eigen::Index>(n),
                static_cast<Eigen::Index>((privileged ? PrivilegedFeatureNames() : HistoryFeatureNames()).size()));
  d.y.resize(static_cast<Eigen::Index>(n), Response::kSize);
  Eigen::Index row = 0;
  for (const ResponseEpisode& e : data.episodes)
    for (std::size_t i = 0; i < e.rows.size(); ++i, ++row) {
      const std::vector<double> now = CurrentFeatures(e.rows[i].observation, e.rows[i].theta);
      const std::vector<double> hist =
          privileged ? e.rows[i].privileged : HistoryFeatures(e.HistoryAt(i, intervals), intervals);
      for (std::size_t k = 0; k < now.size(); ++k) d.now(row, static_cast<Eigen::Index>(k)) = now[k];
      for (std::size_t k = 0; k < hist.size(); ++k) d.hist(row, static_cast<Eigen::Index>(k)) = hist[k];
      for (int c = 0; c < Response::kSize; ++c) d.y(row, c) = e.rows[i].response.values[c];
    }
  return d;
}

// Column means and standard deviations (1 where a column is constant).
void Standardise(const Eigen::MatrixXd& x, Eigen::VectorXd& mean, Eigen::VectorXd& scale) {
  mean = x.colwise().mean().transpose();
  scale.resize(x.cols());
  for (Eigen::Index k = 0; k < x.cols(); ++k) {
    const double var = (x.col(k).array() - mean(k)).square().mean();
    scale(k) = var > 1e-24 ? std::sqrt(var) : 1.0;
  }
}

Eigen::MatrixXd Scaled(const Eigen::MatrixXd& x, const Eigen::VectorXd& mean, const Eigen::VectorXd& scale) {
  return (x.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array();
}

// argmin_W |X W − Y|² + λ |W without its first row|² (the intercept is not
// penalised when `intercept`).
Eigen::MatrixXd Ridge(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, double lambda, bool intercept) {
  Eigen::MatrixXd a = x.transpose() * x;
  for (Eigen::Index k = intercept ? 1 : 0; k < a.rows(); ++k) a(k, k) += lambda;
  return a.ldlt().solve(x.transpose() * y);
}

Eigen::MatrixXd WithOnes(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd out(x.rows(), x.cols() + 1);
  out.col(0).setOnes();
  out.rightCols(x.cols()) = x;
  return out;
}

Eigen::MatrixXd ZTheta(const Eigen::MatrixXd& z, const Eigen::MatrixXd& theta) {
  Eigen::MatrixXd out(z.rows(), z.cols() * 3);
  for (Eigen::Index i = 0; i < z.cols(); ++i)
    for (int t = 0; t < 3; ++t) out.col(3 * i + t) = z.col(i).cwiseProduct(theta.col(t));
  return out;
}

using json_io::Bad;

}  // namespace

ResponseModel FitResponseModel(const ResponseDataset& train, const ResponseModelChoice& choice,
                               const ResponseModel* scale) {
  TRACER_CHECK_MSG(choice.model_class == "linear" || choice.model_class == "bilinear" ||
                       choice.model_class == "privileged",
                   "unknown model class " << choice.model_class);
  const Design d = Build(train, choice.history_intervals, choice.model_class == "privileged");
  ResponseModel m;
  m.model_class = choice.model_class;
  m.history_intervals = choice.history_intervals;
  m.ridge_lambda = choice.ridge_lambda;
  Eigen::MatrixXd y(d.y.rows(), d.y.cols());
  for (int c = 0; c < Response::kSize; ++c) {
    const double mu = d.y.col(c).mean();
    const double sd = std::sqrt((d.y.col(c).array() - mu).square().mean());
    m.response_mean[c] = scale ? scale->response_mean[c] : mu;
    m.response_sigma[c] = scale ? scale->response_sigma[c] : std::max(sd, kSigmaFloor[c]);
    y.col(c) = (d.y.col(c).array() - m.response_mean[c]) / m.response_sigma[c];
  }
  Standardise(d.now, m.predictor.mean, m.predictor.scale);
  Standardise(d.hist, m.encoder.mean, m.encoder.scale);
  const Eigen::MatrixXd now = Scaled(d.now, m.predictor.mean, m.predictor.scale);
  const Eigen::MatrixXd hist = Scaled(d.hist, m.encoder.mean, m.encoder.scale);

  // Encoder and predictor together: one ridge regression on [1, φ_now, φ_hist];
  // the φ_hist block is the encoder (z = the history's shift of ŷ), the
  // rest the predictor.
  Eigen::MatrixXd x(now.rows(), 1 + now.cols() + hist.cols());
  x.col(0).setOnes();
  x.middleCols(1, now.cols()) = now;
  x.rightCols(hist.cols()) = hist;
  const Eigen::MatrixXd w = Ridge(x, y, choice.ridge_lambda, true);
  m.predictor.weights = w.topRows(1 + now.cols());
  m.encoder.weights = Eigen::MatrixXd::Zero(1 + hist.cols(), Response::kSize);
  m.encoder.weights.bottomRows(hist.cols()) = w.bottomRows(hist.cols());

  if (m.model_class == "bilinear") {
    // How z's effect scales with the command: z ⊗ θ̃ on the residual.
    const Eigen::MatrixXd z = hist * m.encoder.weights.bottomRows(hist.cols());
    const Eigen::MatrixXd theta_raw = d.now.middleCols(9, 3);  // Θ's v_x, ω_z, h (CurrentFeatureNames)
    Eigen::VectorXd tm, ts;
    Standardise(theta_raw, tm, ts);
    m.theta_mean = tm;
    m.theta_scale = ts;
    const Eigen::MatrixXd residual = y - x * w;
    m.coupling = Ridge(ZTheta(z, Scaled(theta_raw, tm, ts)), residual, choice.ridge_lambda, false);
  }
  // The no-history baseline: the same predictor features, z ≡ 0.
  m.baseline.mean = m.predictor.mean;
  m.baseline.scale = m.predictor.scale;
  m.baseline.weights = Ridge(WithOnes(now), y, choice.ridge_lambda, true);
  return m;
}

ResponseErrors EvaluateResponseModel(const ResponseModel& model, const ResponseDataset& data) {
  ResponseErrors e;
  for (const ResponseEpisode& ep : data.episodes)
    for (std::size_t i = 0; i < ep.rows.size(); ++i) {
      const ResponseSampleRow& r = ep.rows[i];
      const std::vector<double> z = model.privileged() ? model.EncodePrivileged(r.privileged)
                                                       : model.Encode(ep.HistoryAt(i, model.history_intervals));
      e.history += ResponseError(model.Predict(z, r.observation, r.theta), r.response);
      e.no_history += ResponseError(model.Predict({}, r.observation, r.theta), r.response);
      ++e.rows;
    }
  if (e.rows > 0) {
    e.history /= static_cast<double>(e.rows);
    e.no_history /= static_cast<double>(e.rows);
  }
  return e;
}

InteractionFitSpec LoadInteractionFitSpec(const std::filesystem::path& path) {
  const std::string file = path.string();
  const FitSpecHeader h =
      ReadFitSpecHeader(path, "an interaction fit spec", {"seed", "candidates", "response_scale_from"},
                        kResponseModelFormat);
  const json& j = h.json;
  InteractionFitSpec s;
  static_cast<FitSpecPaths&>(s) = h.paths;
  if (j.contains("seed")) s.seed = json_io::Integer(j["seed"], file, "/seed", INT64_MIN, INT64_MAX);
  if (j.contains("response_scale_from")) {
    const json& f = j["response_scale_from"];
    if (!f.is_string() || f.get<std::string>().empty())
      Bad(file, "/response_scale_from", "the path of an interaction model file", f);
    s.response_scale_from = path.parent_path() / f.get<std::string>();
  }
  const json c = j.value("candidates", json::object());
  if (!c.is_object()) Bad(file, "/candidates", "an object", c);
  auto list = [&](const char* key, const json& fallback) {
    const json v = c.value(key, fallback);
    if (!v.is_array() || v.empty()) Bad(file, std::string("/candidates/") + key, "a non-empty array", v);
    return v;
  };
  const json classes = list("model_class", json::array({"linear"}));
  const json ks = list("history_intervals", json::array({5}));
  const json lambdas = list("ridge_lambda", json::array({1.0}));
  for (std::size_t a = 0; a < classes.size(); ++a) {
    if (classes[a] != "linear" && classes[a] != "bilinear" && classes[a] != "privileged")
      Bad(file, "/candidates/model_class/" + std::to_string(a), "\"linear\", \"bilinear\" or \"privileged\"",
          classes[a]);
    for (std::size_t b = 0; b < ks.size(); ++b) {
      const int k = static_cast<int>(json_io::Integer(ks[b], file, "/candidates/history_intervals/" + std::to_string(b),
                                                      1, kMaxHistoryIntervals));
      for (std::size_t l = 0; l < lambdas.size(); ++l) {
        if (!lambdas[l].is_number() || !(lambdas[l].get<double>() > 0.0) || !std::isfinite(lambdas[l].get<double>()))
          Bad(file, "/candidates/ridge_lambda/" + std::to_string(l), "a finite positive number", lambdas[l]);
        s.candidates.push_back({classes[a].get<std::string>(), k, lambdas[l].get<double>()});
      }
    }
  }
  return s;
}

InteractionFitSummary FitInteraction(const InteractionFitSpec& spec) {
  auto load = [&](const std::filesystem::path& db, const char* pointer) {
    try {
      return LoadResponseDataset(db);
    } catch (const InputError& e) {
      throw InputError(spec.file.string() + ": " + pointer + ": " + e.what());
    }
  };
  const ResponseDataset train = load(spec.train_db, "/train_db");
  const ResponseDataset validation = load(spec.validation_db, "/validation_db");
  if (train.identity_hash == validation.identity_hash)
    throw InputError(spec.file.string() + ": /validation_db: expected another experiment than /train_db, found the same");
  std::optional<ResponseModelFile> scale;
  if (!spec.response_scale_from.empty()) scale = LoadResponseModel(spec.response_scale_from);
  InteractionFitSummary summary;
  summary.train_rows = train.rows();
  summary.output = spec.output;
  ResponseModel best;
  json candidates = json::array();
  for (std::size_t i = 0; i < spec.candidates.size(); ++i) {
    const ResponseModelChoice& c = spec.candidates[i];
    ResponseModel m = FitResponseModel(train, c, scale ? &scale->model : nullptr);
    const ResponseErrors e = EvaluateResponseModel(m, validation);
    summary.validation.push_back({c, e});
    candidates.push_back({{"model_class", c.model_class},
                          {"history_intervals", c.history_intervals},
                          {"ridge_lambda", c.ridge_lambda},
                          {"validation_error", e.history},
                          {"validation_error_no_history", e.no_history}});
    if (i == 0 || e.history < summary.validation[summary.chosen].second.history) {
      summary.chosen = i;
      best = std::move(m);
    }
  }
  ResponseModelFile out;
  out.model = best;
  const ResponseErrors& chosen = summary.validation[summary.chosen].second;
  out.provenance = {{"fit_spec", spec.file.filename().string()},
                    {"fit_spec_sha256", spec.sha256},
                    {"seed", spec.seed},
                    {"train", {{"experiment", train.experiment}, {"identity_hash", train.identity_hash},
                               {"decisions", train.rows()}, {"episodes", train.episodes.size()}}},
                    {"validation", {{"experiment", validation.experiment},
                                    {"identity_hash", validation.identity_hash},
                                    {"decisions", validation.rows()}}},
                    {"validation_error", chosen.history},
                    {"validation_error_no_history", chosen.no_history},
                    {"candidates", candidates},
                    {"chosen", summary.chosen}};
  if (scale)
    out.provenance["response_scale_from"] = {{"file", spec.response_scale_from.filename().string()},
                                             {"sha256", scale->sha256}};
  SaveResponseModel(out, spec.output);
  return summary;
}

std::string FormatInteractionFit(const InteractionFitSummary& s) {
  std::string o = fmt::format("{:<10} {:>3} {:>9}  {:>14} {:>14}\n", "class", "K", "lambda", "val. error", "no history");
  for (std::size_t i = 0; i < s.validation.size(); ++i) {
    const auto& [c, e] = s.validation[i];
    o += fmt::format("{:<10} {:>3} {:>9.3g}  {:>14.4f} {:>14.4f}{}\n", c.model_class, c.history_intervals, c.ridge_lambda,
                     e.history, e.no_history, i == s.chosen ? "  <- chosen" : "");
  }
  return o + fmt::format("{} training decisions; wrote {}\n", s.train_rows, s.output.string());
}

}  // namespace tracer

#include "core/interaction/response_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/sha256.h"
#include "core/common/json_file.h"
#include "core/common/output_file.h"

namespace tracer {

using nlohmann::json;

namespace {

// The scan is a 3 × 3 grid ahead of the robot (x rows 0.15/0.35/0.55 m, y
// columns −0.15/0/0.15 m, core/trial/episode.cc); its mean, fore-aft slope
// and range summarise the ground ahead in three numbers.
void ScanSummary(const std::vector<double>& scan, double& mean, double& slope, double& range) {
  mean = slope = range = 0.0;
  if (scan.empty()) return;
  double lo = scan[0], hi = scan[0];
  for (double v : scan) {
    mean += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  mean /= static_cast<double>(scan.size());
  range = hi - lo;
  if (scan.size() == 9) slope = ((scan[6] + scan[7] + scan[8]) - (scan[0] + scan[1] + scan[2])) / (3.0 * 0.4);
}

Eigen::VectorXd ToVector(const std::vector<double>& x) {
  return Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
}

using json_io::Bad;

using json_io::MatrixFrom;
using json_io::MatrixJson;
using json_io::Numbers;

const json& Member(const json& j, const char* key, const std::string& file, const std::string& pointer) {
  if (!j.is_object() || !j.contains(key)) Bad(file, pointer + "/" + key, "a value", json());
  return j.at(key);
}

}  // namespace

std::vector<std::string> CurrentFeatureNames() {
  return {"v_x_mps",     "v_y_mps",        "w_z_radps",     "roll_rad",       "pitch_rad",
          "base_height_m", "scan_mean_m",  "scan_slope",    "scan_range_m",   "theta_v_x_mps",
          "theta_omega_z_radps", "theta_body_height_m", "theta_v_x_sq", "theta_v_x_times_omega_z"};
}

std::vector<double> CurrentFeatures(const Observation& o, const StrategyAction& theta) {
  double mean = 0, slope = 0, range = 0;
  ScanSummary(o.height_scan_m, mean, slope, range);
  return {o.v_B_mps.x(), o.v_B_mps.y(),  o.w_B_radps.z(), o.roll_rad,
          o.pitch_rad,   o.base_height_m, mean,          slope,
          range,         theta.v_x_mps,  theta.omega_z_radps, theta.body_height_m,
          theta.v_x_mps * theta.v_x_mps, theta.v_x_mps * theta.omega_z_radps};
}

std::vector<std::string> HistoryFeatureNames() {
  std::vector<std::string> names;
  for (const char* r : Response::kNames) names.push_back(std::string("mean_") + r);
  for (const char* t : {"mean_theta_v_x_mps", "mean_theta_omega_z_radps", "mean_theta_body_height_m",
                        "mean_v_tracking_error_mps", "mean_yaw_tracking_error_radps", "mean_height_error_m"})
    names.push_back(t);
  for (const char* r : Response::kNames) names.push_back(std::string("last_") + r);
  names.push_back("history_fraction");
  return names;
}

std::vector<double> HistoryFeatures(const InteractionHistory& h, int intervals) {
  const int available = static_cast<int>(std::min(h.actions.size(), h.responses.size()));
  const int n = std::min(std::max(intervals, 1), available);
  std::vector<double> f(HistoryFeatureNames().size(), 0.0);
  if (n == 0) return f;
  const std::size_t first_action = h.actions.size() - n, first_response = h.responses.size() - n;
  for (int i = 0; i < n; ++i) {
    const Response& r = h.responses[first_response + i];
    const StrategyAction& a = h.actions[first_action + i];
    for (int c = 0; c < Response::kSize; ++c) f[c] += r.values[c] / n;
    f[6] += a.v_x_mps / n;
    f[7] += a.omega_z_radps / n;
    f[8] += a.body_height_m / n;
    f[9] += (r.values[0] - a.v_x_mps) / n;
    f[10] += (r.values[1] - a.omega_z_radps) / n;
    f[11] += (r.values[2] - a.body_height_m) / n;
  }
  const Response& last = h.responses.back();
  for (int c = 0; c < Response::kSize; ++c) f[12 + c] = last.values[c];
  f[18] = static_cast<double>(n) / std::max(intervals, 1);
  return f;
}

Eigen::VectorXd StandardisedLinear::Apply(const Eigen::VectorXd& x) const {
  Eigen::VectorXd u(1 + x.size());
  u(0) = 1.0;
  u.tail(x.size()) = (x - mean).cwiseQuotient(scale);
  return weights.transpose() * u;
}

Eigen::VectorXd StandardisedLinear::Apply(const std::vector<double>& x) const { return Apply(ToVector(x)); }

json StandardisedLinear::ToJson() const {
  return {{"mean", std::vector<double>(mean.data(), mean.data() + mean.size())},
          {"scale", std::vector<double>(scale.data(), scale.data() + scale.size())},
          {"weights", MatrixJson(weights)}};
}

StandardisedLinear StandardisedLinear::FromJson(const json& j, const std::string& file, const std::string& pointer) {
  StandardisedLinear m;
  m.mean = ToVector(Numbers(Member(j, "mean", file, pointer), file, pointer + "/mean", 0));
  m.scale = ToVector(Numbers(Member(j, "scale", file, pointer), file, pointer + "/scale", m.mean.size()));
  for (Eigen::Index i = 0; i < m.scale.size(); ++i)
    if (!(m.scale(i) >= json_io::kMinScale && m.scale(i) <= json_io::kMaxScale))
      Bad(file, pointer + "/scale/" + std::to_string(i), json_io::kScaleRange, m.scale(i));
  const json& w = Member(j, "weights", file, pointer);
  const Eigen::Index cols = w.is_array() && !w.empty() && w[0].is_array() ? static_cast<Eigen::Index>(w[0].size()) : 0;
  m.weights = MatrixFrom(w, file, pointer + "/weights", 1 + m.mean.size(), cols);
  return m;
}

std::vector<double> PrivilegedFeatures(const ContextFeatures& context) {
  return {context.min_friction, 1e3 * context.max_compliance_m_per_N, context.payload_kg};
}

std::vector<std::string> PrivilegedFeatureNames() { return {"min_friction", "max_compliance_mm_per_N", "payload_kg"}; }

std::vector<double> ResponseModel::EncodePrivileged(const std::vector<double>& privileged_features) const {
  TRACER_CHECK_MSG(privileged(), "EncodePrivileged of a " << model_class << " model");
  const Eigen::VectorXd z = encoder.Apply(privileged_features);
  return std::vector<double>(z.data(), z.data() + z.size());
}

std::vector<double> ResponseModel::Encode(const InteractionHistory& history) const {
  TRACER_CHECK_MSG(!privileged(), "a privileged model encodes the context, not the history");
  const Eigen::VectorXd z = encoder.Apply(HistoryFeatures(history, history_intervals));
  return std::vector<double>(z.data(), z.data() + z.size());
}

ResponsePrediction ResponseModel::Predict(const std::vector<double>& z, const Observation& o,
                                          const StrategyAction& theta) const {
  const std::vector<double> now = CurrentFeatures(o, theta);
  Eigen::VectorXd y;
  if (z.empty()) {
    y = baseline.Apply(now);
  } else {
    y = predictor.Apply(now) + ToVector(z);
    if (coupling.size() > 0) {
      const Eigen::Vector3d t =
          (Eigen::Vector3d(theta.v_x_mps, theta.omega_z_radps, theta.body_height_m) - theta_mean)
              .cwiseQuotient(theta_scale);
      Eigen::VectorXd zt(z.size() * 3);
      for (std::size_t i = 0; i < z.size(); ++i) zt.segment<3>(3 * i) = z[i] * t;
      y += coupling.transpose() * zt;
    }
  }
  ResponsePrediction p;
  for (int c = 0; c < Response::kSize; ++c) {
    p.r_hat[c] = response_mean[c] + response_sigma[c] * y(c);
    p.sigma[c] = response_sigma[c];
  }
  return p;
}

void SaveResponseModel(const ResponseModelFile& f, const std::filesystem::path& file) {
  const ResponseModel& m = f.model;
  json j = {{"format", kResponseModelFormat},
            {"model_class", m.model_class},
            {"history_intervals", m.history_intervals},
            {"ridge_lambda", m.ridge_lambda},
            {"z_dim", m.z_dim()},
            {"response_names", Response::kNames},
            {"response_mean", m.response_mean},
            {"response_sigma", m.response_sigma},
            {"current_features", CurrentFeatureNames()},
            {"encoder", m.encoder.ToJson()},
            {"predictor", m.predictor.ToJson()},
            {"baseline", m.baseline.ToJson()},
            {"provenance", f.provenance}};
  if (m.privileged()) j["privileged_features"] = PrivilegedFeatureNames();
  else j["history_features"] = HistoryFeatureNames();
  if (m.coupling.size() > 0) {
    j["coupling"] = MatrixJson(m.coupling);
    j["theta_mean"] = {m.theta_mean.x(), m.theta_mean.y(), m.theta_mean.z()};
    j["theta_scale"] = {m.theta_scale.x(), m.theta_scale.y(), m.theta_scale.z()};
  }
  WriteFileAtomically(file, j.dump(1) + "\n", "the interaction model");
}

ResponseModelFile LoadResponseModel(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = json_io::ReadText(path, "the interaction model file");
  const json j = json_io::ParseText(text, file, "an interaction model file written by tracer fit interaction");
  if (!j.is_object() || j.value("format", json()) != kResponseModelFormat)
    Bad(file, "/format", std::string("\"") + kResponseModelFormat + "\"", j.is_object() ? j.value("format", json()) : j);
  ResponseModelFile f;
  f.sha256 = Sha256Hex(text);
  ResponseModel& m = f.model;
  const json& cls = Member(j, "model_class", file, "");
  if (!cls.is_string() || (cls != "linear" && cls != "bilinear" && cls != "privileged"))
    Bad(file, "/model_class", "\"linear\", \"bilinear\" or \"privileged\"", cls);
  m.model_class = cls.get<std::string>();
  m.history_intervals = static_cast<int>(
      json_io::Integer(Member(j, "history_intervals", file, ""), file, "/history_intervals", 1, kMaxHistoryIntervals));
  if (j.contains("ridge_lambda")) {
    const json& l = j["ridge_lambda"];
    if (!l.is_number() || !(l.get<double>() >= 0.0) || !std::isfinite(l.get<double>()))
      Bad(file, "/ridge_lambda", "a finite number >= 0", l);
    m.ridge_lambda = l.get<double>();
  }
  const json& names = Member(j, "response_names", file, "");
  if (names != json(Response::kNames)) Bad(file, "/response_names", json(Response::kNames).dump(), names);
  if (Member(j, "current_features", file, "") != json(CurrentFeatureNames()))
    Bad(file, "/current_features", "the feature names of this build", j["current_features"]);
  const bool privileged = m.model_class == "privileged";
  const char* encoded = privileged ? "privileged_features" : "history_features";
  const std::vector<std::string> encoded_names = privileged ? PrivilegedFeatureNames() : HistoryFeatureNames();
  if (Member(j, encoded, file, "") != json(encoded_names))
    Bad(file, std::string("/") + encoded, "the feature names of this build", j[encoded]);
  const std::vector<double> mu = Numbers(Member(j, "response_mean", file, ""), file, "/response_mean", Response::kSize);
  const std::vector<double> sd = Numbers(Member(j, "response_sigma", file, ""), file, "/response_sigma", Response::kSize);
  for (int c = 0; c < Response::kSize; ++c) {
    if (!(sd[c] >= json_io::kMinScale && sd[c] <= json_io::kMaxScale))
      Bad(file, "/response_sigma/" + std::to_string(c), json_io::kScaleRange, sd[c]);
    m.response_mean[c] = mu[c];
    m.response_sigma[c] = sd[c];
  }
  m.encoder = StandardisedLinear::FromJson(Member(j, "encoder", file, ""), file, "/encoder");
  m.predictor = StandardisedLinear::FromJson(Member(j, "predictor", file, ""), file, "/predictor");
  m.baseline = StandardisedLinear::FromJson(Member(j, "baseline", file, ""), file, "/baseline");
  const Eigen::Index n_hist = static_cast<Eigen::Index>(encoded_names.size());
  const Eigen::Index n_now = static_cast<Eigen::Index>(CurrentFeatureNames().size());
  if (m.encoder.mean.size() != n_hist || m.encoder.weights.cols() != Response::kSize)
    Bad(file, "/encoder", std::to_string(n_hist) + " inputs and " + std::to_string(Response::kSize) + " outputs",
        json::array({m.encoder.mean.size(), m.encoder.weights.cols()}));
  for (const auto& [name, part] : {std::pair<const char*, const StandardisedLinear*>{"/predictor", &m.predictor},
                                   {"/baseline", &m.baseline}})
    if (part->mean.size() != n_now || part->weights.cols() != Response::kSize)
      Bad(file, name, std::to_string(n_now) + " inputs and " + std::to_string(Response::kSize) + " outputs",
          json::array({part->mean.size(), part->weights.cols()}));
  if (m.model_class == "bilinear") {
    m.coupling = MatrixFrom(Member(j, "coupling", file, ""), file, "/coupling", 3 * Response::kSize, Response::kSize);
    const std::vector<double> tm = Numbers(Member(j, "theta_mean", file, ""), file, "/theta_mean", 3);
    const std::vector<double> ts = Numbers(Member(j, "theta_scale", file, ""), file, "/theta_scale", 3);
    m.theta_mean = Eigen::Vector3d(tm[0], tm[1], tm[2]);
    m.theta_scale = Eigen::Vector3d(ts[0], ts[1], ts[2]);
    for (int i = 0; i < 3; ++i)
      if (!(ts[i] >= json_io::kMinScale && ts[i] <= json_io::kMaxScale))
        Bad(file, "/theta_scale/" + std::to_string(i), json_io::kScaleRange, ts[i]);
  }
  f.provenance = j.value("provenance", json::object());
  return f;
}

}  // namespace tracer

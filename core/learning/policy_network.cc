#include "core/learning/policy_network.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/layers/theta.h"
#include "core/common/json_file.h"

namespace tracer::policy {

using nlohmann::json;

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> kNames = {
      "goal_x_m", "goal_y_m", "goal_distance_m", "v_x_mps", "v_y_mps", "v_z_mps", "w_x_radps", "w_y_radps",
      "w_z_radps", "roll_rad", "pitch_rad", "base_height_m", "scan_0_m", "scan_1_m", "scan_2_m", "scan_3_m",
      "scan_4_m", "scan_5_m", "scan_6_m", "scan_7_m", "scan_8_m", "prev_v_x_mps", "prev_omega_z_radps",
      "prev_body_height_m", "beta_m", "beta_s", "beta_e"};
  return kNames;
}

Eigen::VectorXd Features(const Observation& o, const Conditioning& beta) {
  Eigen::VectorXd f(kNumFeatures);
  f << o.goal_B_m(0), o.goal_B_m(1), o.goal_distance_m, o.v_B_mps, o.w_B_radps, o.roll_rad, o.pitch_rad,
      o.base_height_m, Eigen::VectorXd::Zero(9), o.previous_action.v_x_mps, o.previous_action.omega_z_radps,
      o.previous_action.body_height_m, beta.motion(), beta.stability(), beta.energy();
  for (std::size_t i = 0; i < 9 && i < o.height_scan_m.size(); ++i) f(12 + static_cast<int>(i)) = o.height_scan_m[i];
  return f;
}

Eigen::VectorXd Features(const Observation& o, const Conditioning& beta, const std::vector<double>& z) {
  Eigen::VectorXd f(kNumFeatures + static_cast<int>(z.size()));
  f.head(kNumFeatures) = Features(o, beta);
  for (std::size_t i = 0; i < z.size(); ++i) f(kNumFeatures + static_cast<int>(i)) = z[i];
  return f;
}

std::string InteractionMismatch(const InteractionInput& input, const InteractionLatent& z) {
  if (input.z_dim == 0) return "";
  if (static_cast<int>(z.z.size()) == input.z_dim && z.model_sha256 == input.model_sha256) return "";
  auto describe = [](const std::string& sha, std::size_t n) {
    return (sha.empty() ? std::string("no model") : "model " + sha.substr(0, 12)) + " with z of " +
           std::to_string(n) + " numbers";
  };
  return "a policy trained with Interaction " + describe(input.model_sha256, static_cast<std::size_t>(input.z_dim)) +
         " cannot run with this condition's Interaction layer, which gives " + describe(z.model_sha256, z.z.size()) +
         " (use the Interaction layer and model file the policy was trained with)";
}

namespace {
std::vector<std::string> FeatureNamesWith(int z_dim) {
  std::vector<std::string> names = FeatureNames();
  for (int i = 0; i < z_dim; ++i) names.push_back("z_" + std::to_string(i));
  return names;
}
}  // namespace

ActionSpace ActionSpace::Paper() {
  return {{{"v_x_mps", 0.0, 0.5}, {"omega_z_radps", -0.5, 0.5}, {"body_height_m", 0.22, 0.32}}, std::nullopt};
}

ActionSpace ActionSpace::Gait() {
  // Each interval's ends walked, under a constant command on the gait
  // envelope sweep (experiments/hetero/gait_envelope.json), every context the
  // nominal gait walks; docs/training.md ("Action spaces") has the figures.
  ActionSpace a = Paper();
  a.components.push_back({"swing_height_m", 0.04, 0.16});
  a.components.push_back({"gait_period_s", 0.35, 0.65});
  a.components.push_back({"duty_factor", 0.55, 0.75});
  return a;
}

ActionSpace ActionSpace::Named(const std::string& name) {
  if (name == "paper") return Paper();
  if (name == "gait") return Gait();
  if (name == "residual")
    throw InputError("the residual action space needs its nominal command (training.nominal)");
  throw InputError("unknown action space '" + name + "' (expected \"paper\" or \"gait\")");
}

ActionSpace ActionSpace::ResidualAround(const StrategyAction& nominal, const std::string& source,
                                        double yaw_half_width_radps) {
  ActionSpace a = Gait();
  // A floor on v_x: whatever the weights, the robot walks (a residual policy
  // cannot learn to stand still, which a timeout-penalised mean-cost score
  // otherwise rewards).
  a.components[0].lower = 0.1;
  ResidualForm r;
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const std::string& name = a.components[i].name;
    if (name == "omega_z_radps") {
      r.nominal.push_back(0.0);  // steered: the heading term is the nominal
    } else {
      const std::optional<double> v = ActionValue(nominal, name);
      if (!v) throw InputError(source + ": /" + name + ": expected the nominal's " + name + ", found none");
      const ActionComponent& c = a.components[i];
      if (*v < c.lower || *v > c.upper)
        throw InputError(source + ": /" + name + ": expected a value in [" + FormatReal(c.lower) + ", " +
                         FormatReal(c.upper) + "] (the residual action's bounds), found " + FormatReal(*v));
      r.nominal.push_back(*v);
    }
    r.half_width.push_back(name == "omega_z_radps" ? yaw_half_width_radps : kResidualHalfWidths[i]);
  }
  a.residual = std::move(r);
  if (const std::string why = a.Violation(); !why.empty()) throw InputError(source + ": " + why);
  return a;
}

std::optional<double> ActionValue(const StrategyAction& a, const std::string& name) {
  const ThetaComponent* c = FindThetaComponent(name);
  TRACER_CHECK_MSG(c != nullptr, "not a component of Θ: " << name);
  return c->get(a);
}

std::vector<std::string> ActionSpace::names() const {
  std::vector<std::string> n;
  for (const ActionComponent& c : components) n.push_back(c.name);
  return n;
}

std::string ActionSpace::Violation() const {
  if (components.size() < kPaperThetaSize) return "at least the three components v_x_mps, omega_z_radps, body_height_m";
  std::size_t next = 0;  // components follow the order of kThetaComponents, each once
  for (std::size_t i = 0; i < components.size(); ++i) {
    const ActionComponent& c = components[i];
    const std::size_t index = ThetaIndex(c.name);
    if (index == std::string::npos) return "component " + std::to_string(i) + " '" + c.name + "' is not a component of Θ";
    if (i < kPaperThetaSize && index != i)
      return "component " + std::to_string(i) + " must be " + std::string(kThetaComponents[i].name);
    if (index < next)
      return "component '" + c.name + "' out of the order " + std::string(kThetaComponents.front().name) + ", ..., " +
             std::string(kThetaComponents.back().name) + " or repeated";
    next = index + 1;
    if (!std::isfinite(c.lower) || !std::isfinite(c.upper) || !(c.upper > c.lower))
      return "component '" + c.name + "' needs finite bounds with lower < upper";
  }
  // One valid range per component: a policy commands inside what every
  // Execution accepts.
  for (const ActionComponent& c : components) {
    const ThetaComponent& t = *FindThetaComponent(c.name);
    if (c.lower < t.min || c.upper > t.max)
      return "component '" + c.name + "' bounds [" + FormatReal(c.lower) + ", " + FormatReal(c.upper) +
             "] outside the range every Execution accepts [" + FormatReal(t.min) + ", " + FormatReal(t.max) + "]";
  }
  if (residual) {
    const ResidualForm& r = *residual;
    if (r.nominal.size() != components.size() || r.half_width.size() != components.size())
      return "a residual form with one nominal and one half width per component";
    for (std::size_t i = 0; i < components.size(); ++i) {
      const ActionComponent& c = components[i];
      const bool steered = c.name == "omega_z_radps";
      if (!std::isfinite(r.nominal[i]) || (!steered && (r.nominal[i] < c.lower || r.nominal[i] > c.upper)))
        return "residual nominal of '" + c.name + "' " + FormatReal(r.nominal[i]) + " outside its bounds [" +
               FormatReal(c.lower) + ", " + FormatReal(c.upper) + "]";
      if (!std::isfinite(r.half_width[i]) || !(r.half_width[i] >= 0) || r.half_width[i] > c.upper - c.lower)
        return "residual half width of '" + c.name + "' must be in [0, upper − lower]";
    }
    if (!(r.heading_gain_per_s >= 0 && r.heading_gain_per_s <= 5))
      return "residual heading gain must be in [0, 5] 1/s";
    if (!(r.max_yaw_rate_radps > 0 && r.max_yaw_rate_radps <= 2))
      return "residual yaw-rate limit must be in (0, 2] rad/s";
  }
  return "";
}

PolicyNetwork::PolicyNetwork(std::vector<int> hidden, ActionSpace action, InteractionInput interaction)
    : action_(std::move(action)), interaction_(std::move(interaction)) {
  const std::string why = action_.Violation();
  TRACER_CHECK_MSG(why.empty(), "invalid action space: " << why);
  const int inputs = kNumFeatures + interaction_.z_dim;
  sizes_.push_back(inputs);
  for (int h : hidden) sizes_.push_back(h);
  sizes_.push_back(action_.size());
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    W_.push_back(Eigen::MatrixXd::Zero(sizes_[l + 1], sizes_[l]));
    b_.push_back(Eigen::VectorXd::Zero(sizes_[l + 1]));
  }
  obs_mean_ = Eigen::VectorXd::Zero(inputs);
  obs_std_ = Eigen::VectorXd::Ones(inputs);
}

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void Fail(const std::string& pointer, const std::string& expected, const json& found) const {
    std::string f = found.dump();
    if (f.size() > 60) f = f.substr(0, 57) + "...";
    throw InputError(file_ + ": " + pointer + ": expected " + expected + ", found " + f);
  }
  const json& At(const json& j, const std::string& key, const std::string& pointer) const {
    if (!j.is_object() || !j.contains(key)) Fail(pointer + "/" + key, "required key '" + key + "'", json(nullptr));
    return j.at(key);
  }
  Eigen::VectorXd Vector(const json& j, int n, const std::string& pointer) const {
    if (!j.is_array() || static_cast<int>(j.size()) != n) Fail(pointer, "an array of " + std::to_string(n) + " numbers", j);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) {
      if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
        Fail(pointer + "/" + std::to_string(i), "a finite number", j[i]);
      v(i) = j[i].get<double>();
    }
    return v;
  }
  Eigen::MatrixXd Matrix(const json& j, int rows, int cols, const std::string& pointer) const {
    if (!j.is_array() || static_cast<int>(j.size()) != rows)
      Fail(pointer, "an array of " + std::to_string(rows) + " rows", j);
    Eigen::MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r) m.row(r) = Vector(j[r], cols, pointer + "/" + std::to_string(r)).transpose();
    return m;
  }

 private:
  std::string file_;
};

}  // namespace

PolicyNetwork PolicyNetwork::FromFile(const std::filesystem::path& file) {
  const json j = json::parse(json_io::ReadText(file, "the policy file"), nullptr, false);
  if (j.is_discarded()) throw InputError(file.string() + ": policy file is not valid JSON");
  return FromJson(j, file.string());
}

PolicyNetwork PolicyNetwork::FromJson(const json& j, const std::string& file) {
  const Reader r(file);
  if (!j.is_object()) r.Fail("", "a policy object", j);
  const json& format = r.At(j, "format", "");
  if (format != kPolicyFormat) r.Fail("/format", std::string("\"") + kPolicyFormat + "\"", format);
  const json& hidden = r.At(j, "hidden", "");
  if (!hidden.is_array()) r.Fail("/hidden", "an array of layer widths", hidden);
  std::vector<int> widths;
  // Read as int64: get<int>() would wrap 2^32 + 5 to an accepted 5.
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    if (!hidden[i].is_number_integer() || hidden[i].get<std::int64_t>() < 1 || hidden[i].get<std::int64_t>() > 4096)
      r.Fail("/hidden/" + std::to_string(i), "a width in [1, 4096]", hidden[i]);
    widths.push_back(static_cast<int>(hidden[i].get<std::int64_t>()));
  }
  // The network is allocated before its weights are read: bound its size
  // first, so that a short file ("hidden": [4096, 4096, ...]) is an error,
  // not gigabytes of zeros (docs/reliability.md, "Fuzzing").
  {
    constexpr double kMaxParameters = 1 << 24;
    double n = 0, previous = kNumFeatures + 64;
    for (int w : widths) {
      n += previous * w + w;
      previous = w;
    }
    n += previous * 6 + 6;
    if (n > kMaxParameters)
      r.Fail("/hidden",
             "layer widths giving at most 16777216 parameters (found " +
                 std::to_string(static_cast<long long>(n)) + ")",
             hidden);
  }
  InteractionInput interaction;
  if (j.contains("interaction")) {
    const json& in = j["interaction"];
    const json& n = r.At(in, "z_dim", "/interaction");
    if (!n.is_number_integer() || n.get<std::int64_t>() < 1 || n.get<std::int64_t>() > 64)
      r.Fail("/interaction/z_dim", "an integer in [1, 64]", n);
    interaction.z_dim = static_cast<int>(n.get<std::int64_t>());
    const json& sha = r.At(in, "model_sha256", "/interaction");
    if (!sha.is_string() || sha.get<std::string>().size() != 64)
      r.Fail("/interaction/model_sha256", "the SHA-256 (64 hex digits) of an Interaction model file", sha);
    interaction.model_sha256 = sha.get<std::string>();
  }
  const int inputs = kNumFeatures + interaction.z_dim;
  const json& features = r.At(j, "features", "");
  if (features != json(FeatureNamesWith(interaction.z_dim)))
    r.Fail("/features", "the " + std::to_string(inputs) + " feature names of this build", features);
  // "components" is absent from files written before policies could output
  // gait variables: those are the paper's 3-D action.
  const json& a = r.At(j, "action_bounds", "");
  std::vector<std::string> names = ActionSpace::Paper().names();
  if (a.is_object() && a.contains("components")) {
    const json& c = a["components"];
    if (!c.is_array() || c.size() < 3 || c.size() > 6 ||
        !std::all_of(c.begin(), c.end(), [](const json& e) { return e.is_string(); }))
      r.Fail("/action_bounds/components", "an array of 3 to 6 names of Θ fields", c);
    names = c.get<std::vector<std::string>>();
  }
  const int n_out = static_cast<int>(names.size());
  const Eigen::VectorXd lower = r.Vector(r.At(a, "lower", "/action_bounds"), n_out, "/action_bounds/lower");
  const Eigen::VectorXd upper = r.Vector(r.At(a, "upper", "/action_bounds"), n_out, "/action_bounds/upper");
  ActionSpace action;
  for (int i = 0; i < n_out; ++i) {
    if (!(upper(i) > lower(i))) r.Fail("/action_bounds/upper/" + std::to_string(i), "a value above lower", upper(i));
    action.components.push_back({names[i], lower(i), upper(i)});
  }
  if (a.contains("residual")) {
    const json& res = a["residual"];
    const std::string ptr = "/action_bounds/residual";
    if (!res.is_object()) r.Fail(ptr, "an object (nominal, half_width, heading_gain_per_s, max_yaw_rate_radps)", res);
    ResidualForm form;
    const Eigen::VectorXd nominal = r.Vector(r.At(res, "nominal", ptr), n_out, ptr + "/nominal");
    const Eigen::VectorXd width = r.Vector(r.At(res, "half_width", ptr), n_out, ptr + "/half_width");
    form.nominal.assign(nominal.data(), nominal.data() + n_out);
    form.half_width.assign(width.data(), width.data() + n_out);
    for (const char* key : {"heading_gain_per_s", "max_yaw_rate_radps"}) {
      const json& x = r.At(res, key, ptr);
      if (!x.is_number() || !std::isfinite(x.get<double>())) r.Fail(ptr + "/" + key, "a finite number", x);
    }
    form.heading_gain_per_s = res["heading_gain_per_s"].get<double>();
    form.max_yaw_rate_radps = res["max_yaw_rate_radps"].get<double>();
    action.residual = std::move(form);
  }
  if (const std::string why = action.Violation(); !why.empty())
    r.Fail("/action_bounds/components", "the Θ fields " + [] {
      std::string all;
      for (const ThetaComponent& c : kThetaComponents) all += (all.empty() ? "" : ", ") + std::string(c.name);
      return all;
    }() + " in this order, the first three required (" + why + ")", a.value("components", json(nullptr)));
  PolicyNetwork p(widths, action, interaction);
  const json& norm = r.At(j, "observation", "");
  p.obs_mean_ = r.Vector(r.At(norm, "mean", "/observation"), inputs, "/observation/mean");
  p.obs_std_ = r.Vector(r.At(norm, "std", "/observation"), inputs, "/observation/std");
  for (int i = 0; i < inputs; ++i)
    if (!(p.obs_std_(i) > 0)) r.Fail("/observation/std/" + std::to_string(i), "a positive number", p.obs_std_(i));
  const json& layers = r.At(j, "layers", "");
  if (!layers.is_array() || layers.size() != p.W_.size())
    r.Fail("/layers", "an array of " + std::to_string(p.W_.size()) + " layers", layers);
  for (std::size_t l = 0; l < p.W_.size(); ++l) {
    const std::string ptr = "/layers/" + std::to_string(l);
    p.W_[l] = r.Matrix(r.At(layers[l], "W", ptr), p.sizes_[l + 1], p.sizes_[l], ptr + "/W");
    p.b_[l] = r.Vector(r.At(layers[l], "b", ptr), p.sizes_[l + 1], ptr + "/b");
  }
  if (j.contains("metadata")) p.metadata_ = j["metadata"];
  return p;
}

json PolicyNetwork::ToJson() const {
  json j;
  j["format"] = kPolicyFormat;
  j["hidden"] = std::vector<int>(sizes_.begin() + 1, sizes_.end() - 1);
  j["features"] = FeatureNamesWith(interaction_.z_dim);
  if (interaction_.z_dim > 0)
    j["interaction"] = {{"z_dim", interaction_.z_dim}, {"model_sha256", interaction_.model_sha256}};
  json lower = json::array(), upper = json::array();
  for (const ActionComponent& c : action_.components) {
    lower.push_back(c.lower);
    upper.push_back(c.upper);
  }
  j["action_bounds"] = {{"components", action_.names()}, {"lower", lower}, {"upper", upper}};
  if (const std::optional<ResidualForm>& r = action_.residual)
    j["action_bounds"]["residual"] = {{"nominal", r->nominal},
                                      {"half_width", r->half_width},
                                      {"heading_gain_per_s", r->heading_gain_per_s},
                                      {"max_yaw_rate_radps", r->max_yaw_rate_radps}};
  j["observation"]["mean"] = std::vector<double>(obs_mean_.data(), obs_mean_.data() + obs_mean_.size());
  j["observation"]["std"] = std::vector<double>(obs_std_.data(), obs_std_.data() + obs_std_.size());
  for (std::size_t l = 0; l < W_.size(); ++l) {
    json W = json::array();
    for (int r = 0; r < W_[l].rows(); ++r) {
      json row = json::array();
      for (int c = 0; c < W_[l].cols(); ++c) row.push_back(W_[l](r, c));
      W.push_back(row);
    }
    j["layers"].push_back({{"W", W}, {"b", std::vector<double>(b_[l].data(), b_[l].data() + b_[l].size())}});
  }
  j["metadata"] = metadata_;
  return j;
}

Eigen::VectorXd PolicyNetwork::FeaturesFor(const Observation& o, const Conditioning& beta,
                                           const InteractionLatent& z) const {
  if (const std::string why = InteractionMismatch(interaction_, z); !why.empty()) throw InputError("policy: " + why);
  return interaction_.z_dim > 0 ? Features(o, beta, z.z) : Features(o, beta);
}

std::vector<ThetaBound> PolicyNetwork::ThetaBounds() const {
  std::vector<ThetaBound> out;
  for (const ActionComponent& c : action_.components) out.push_back({c.name, c.lower, c.upper});
  return out;
}

StrategyAction PolicyNetwork::Act(const Eigen::VectorXd& features) const {
  TRACER_CHECK(features.size() == num_inputs());
  Eigen::VectorXd h = (features - obs_mean_).cwiseQuotient(obs_std_);
  for (std::size_t l = 0; l < W_.size(); ++l) {
    h = W_[l] * h + b_[l];
    if (l + 1 < W_.size()) h = h.array().tanh().matrix();
  }
  StrategyAction a;
  const std::optional<ResidualForm>& residual = action_.residual;
  double heading = 0.0;  // the steered nominal's ω_z (residual form)
  if (residual && (features(0) != 0.0 || features(1) != 0.0))
    heading = std::clamp(residual->heading_gain_per_s * std::atan2(features(1), features(0)),
                         -residual->max_yaw_rate_radps, residual->max_yaw_rate_radps);
  for (int i = 0; i < action_.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const ActionComponent& c = action_.components[k];
    double value = c.lower + (std::tanh(h(i)) + 1.0) * 0.5 * (c.upper - c.lower);
    if (residual) {
      const double nominal = residual->nominal[k] + (c.name == "omega_z_radps" ? heading : 0.0);
      value = std::clamp(nominal + std::tanh(h(i)) * residual->half_width[k], c.lower, c.upper);
    }
    FindThetaComponent(c.name)->set(a, value);
  }
  return a;
}

int PolicyNetwork::num_parameters() const {
  int n = 0;
  for (std::size_t l = 0; l < W_.size(); ++l) n += static_cast<int>(W_[l].size() + b_[l].size());
  return n;
}

Eigen::VectorXd PolicyNetwork::Parameters() const {
  Eigen::VectorXd theta(num_parameters());
  int k = 0;
  for (std::size_t l = 0; l < W_.size(); ++l) {
    theta.segment(k, W_[l].size()) = Eigen::Map<const Eigen::VectorXd>(W_[l].data(), W_[l].size());
    k += static_cast<int>(W_[l].size());
    theta.segment(k, b_[l].size()) = b_[l];
    k += static_cast<int>(b_[l].size());
  }
  return theta;
}

void PolicyNetwork::SetParameters(const Eigen::VectorXd& theta) {
  TRACER_CHECK(theta.size() == num_parameters());
  int k = 0;
  for (std::size_t l = 0; l < W_.size(); ++l) {
    Eigen::Map<Eigen::VectorXd>(W_[l].data(), W_[l].size()) = theta.segment(k, W_[l].size());
    k += static_cast<int>(W_[l].size());
    b_[l] = theta.segment(k, b_[l].size());
    k += static_cast<int>(b_[l].size());
  }
}

}  // namespace tracer::policy

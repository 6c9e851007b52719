// Strategy plugin `constant`: Θ from parameters, ignoring the observation and
// β. With Θ set to the mean Balanced command over the training contexts it
// is the paper's Fixed baseline (IV-A).

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common/error.h"

#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class ConstantStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "v_x_mps", .unit = "m/s", .description = "forward velocity command", .min = -1.0, .max = 1.0},
            v_x_mps_);
    v.Visit({.name = "omega_z_radps", .unit = "rad/s", .description = "yaw-rate command", .min = -2.0, .max = 2.0},
            omega_z_radps_);
    v.Visit({.name = "body_height_m", .unit = "m", .description = "trunk height above terrain", .min = 0.1, .max = 0.6},
            body_height_m_);
    v.Visit({.name = "swing_height_m", .unit = "m",
             .description = "swing apex; 0 or absent = Execution's nominal", .min = 0.0, .max = 0.3},
            swing_height_m_);
    v.Visit({.name = "gait_period_s", .unit = "s",
             .description = "gait cycle; 0 = Execution's nominal", .min = 0.0, .max = 2.0},
            gait_period_s_);
    v.Visit({.name = "duty_factor", .unit = "1",
             .description = "stance fraction; 0 = Execution's nominal", .min = 0.0, .max = 0.95},
            duty_factor_);
    v.Visit({.name = "file", .unit = "",
             .description = "JSON with v_x_mps, omega_z_radps, body_height_m and optionally swing_height_m, "
                            "gait_period_s, duty_factor (e.g. `tracer baseline fixed`); overrides those params when set",
             .file = true},
            file_, {});
  }

  void DoConfigure(const LayerConfig& config) override {
    if (file_.empty()) return;
    const std::filesystem::path path = config.ResolveFile(file_);
    std::ifstream in(path);
    if (!in) throw InputError(path.string() + ": cannot read constant command file");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    auto read = [&](const char* key, double& field) {
      if (j.is_discarded() || !j.contains(key) || !j[key].is_number())
        throw InputError(path.string() + ": /" + key + ": expected a number, found " +
                         (j.is_discarded() ? std::string("invalid JSON") : j.value(key, nlohmann::json()).dump()));
      field = j[key].get<double>();
    };
    read("v_x_mps", v_x_mps_);
    read("omega_z_radps", omega_z_radps_);
    read("body_height_m", body_height_m_);
    // The gait variables are in the file when the policy it was derived from
    // commands them (a Fixed command of a 6-D policy).
    for (auto [key, field] : {std::pair{"swing_height_m", &swing_height_m_}, std::pair{"gait_period_s", &gait_period_s_},
                              std::pair{"duty_factor", &duty_factor_}})
      if (j.contains(key)) read(key, *field);
  }

  StrategyAction DoAct(const Observation&, const Task&, const Conditioning&, const InteractionLatent&) override {
    StrategyAction a;
    a.v_x_mps = v_x_mps_;
    a.omega_z_radps = omega_z_radps_;
    a.body_height_m = body_height_m_;
    // 0 means "not part of this action": the Execution layer holds its nominal.
    if (swing_height_m_ > 0.0) a.swing_height_m = swing_height_m_;
    if (gait_period_s_ > 0.0) a.gait_period_s = gait_period_s_;
    if (duty_factor_ > 0.0) a.duty_factor = duty_factor_;
    return a;
  }

  std::string file_;
  double v_x_mps_ = 0.3;
  double omega_z_radps_ = 0.0;
  double body_height_m_ = 0.28;
  double swing_height_m_ = 0.0;
  double gait_period_s_ = 0.0;
  double duty_factor_ = 0.0;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::ConstantStrategy, "constant", "1.0.0")

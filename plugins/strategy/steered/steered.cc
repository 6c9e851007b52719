// Strategy plugin `steered`: a constant command that steers towards the goal.
// v_x, h_body and the gait components are constant (parameters, or a
// constant command file such as the Fixed baseline's); the yaw rate is a
// proportional heading term,
//   ω_z = clip(k · bearing, ±ω_max),   bearing = atan2(goal_y, goal_x)
// in the yaw-aligned body frame of the observation. It is the strongest
// simple baseline a learned Strategy has to beat: what a constant command
// achieves once its heading error is corrected. With k = 0 it is the
// `constant` Strategy with ω_z = 0.

#include <algorithm>
#include <cmath>
#include <string>

#include "core/plugin/plugin_abi.h"
#include "core/layers/constant_command.h"

namespace tracer::plugins {

class SteeredStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    VisitThetaParams(v, theta_, "omega_z_radps");
    v.Visit({.name = "heading_gain_per_s", .unit = "1/s",
             .description = "k of ω_z = k · bearing to the goal (0 = no steering)", .min = 0.0, .max = 5.0},
            heading_gain_per_s_);
    v.Visit({.name = "max_yaw_rate_radps", .unit = "rad/s", .description = "|ω_z| limit of the heading term",
             .min = 0.01, .max = 2.0},
            max_yaw_rate_radps_);
    v.Visit({.name = "file", .unit = "",
             .description = "a constant command file (e.g. `tracer baseline fixed`): its v_x, h_body and gait "
                            "replace those parameters; its ω_z is not used (the heading term replaces it)",
             .file = true},
            file_, {});
  }

  void DoConfigure(const LayerConfig& config) override {
    if (!file_.empty()) ReadConstantCommandFile(config.ResolveFile(file_), theta_, "omega_z_radps");
  }

  std::vector<ThetaBound> DoThetaBounds() const override {
    std::vector<ThetaBound> out;
    for (const ThetaComponent& c : kThetaComponents) {
      if (c.name == "omega_z_radps") {
        out.push_back({std::string(c.name), -max_yaw_rate_radps_, max_yaw_rate_radps_});
      } else if (const std::optional<double>& v = theta_[ThetaIndex(c.name)]) {
        out.push_back({std::string(c.name), *v, *v});
      }
    }
    return out;
  }

  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning&, const InteractionLatent&) override {
    StrategyAction a = ActionOf(theta_);
    const double bearing = o.goal_B_m.squaredNorm() > 0.0 ? std::atan2(o.goal_B_m.y(), o.goal_B_m.x()) : 0.0;
    a.omega_z_radps = std::clamp(heading_gain_per_s_ * bearing, -max_yaw_rate_radps_, max_yaw_rate_radps_);
    return a;
  }

  ThetaValues theta_ = NominalTheta();
  double heading_gain_per_s_ = 1.0;
  double max_yaw_rate_radps_ = 0.5;
  std::string file_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::SteeredStrategy, "steered", "1.0.0")

// Strategy plugin `constant`: Θ from parameters, ignoring the observation and
// β. With Θ set to the mean Balanced command over the training contexts it
// is the paper's Fixed baseline (IV-A). Its parameters are the components of
// Θ (core/layers/theta.h), each with the range every Execution accepts; the
// optional ones are left to the Execution when not set.

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/json_file.h"
#include "core/common/param_list.h"
#include "core/layers/theta.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class ConstantStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    for (const ThetaComponent& c : kThetaComponents) {
      ParamSpec spec{.name = std::string(c.name), .unit = std::string(c.unit), .description = std::string(c.meaning),
                     .min = c.min, .max = c.max};
      std::optional<double>& value = theta_[ThetaIndex(c.name)];
      if (c.optional) {
        spec.description += "; not set = the Execution's nominal";
        v.Visit(spec, value);
      } else {
        double required = *value;
        v.Visit(spec, required);
        value = required;
      }
    }
    v.Visit({.name = "file", .unit = "",
             .description = "JSON with a value for each required component of Θ and optionally the optional ones "
                            "(e.g. `tracer baseline fixed`); its values replace those parameters",
             .file = true},
            file_, {});
  }

  void DoConfigure(const LayerConfig& config) override {
    if (file_.empty()) return;
    const std::filesystem::path path = config.ResolveFile(file_);
    const std::string file = path.string();
    const nlohmann::json j = json_io::ParseText(json_io::ReadText(path, "the constant command file"), file,
                                                "a constant command file");
    if (!j.is_object()) json_io::Bad(file, "", "an object of Θ components", j);
    // A Fixed command of a 6-D policy has the gait components too.
    for (const ThetaComponent& c : kThetaComponents) {
      const std::string key(c.name);
      if (!j.contains(key) && c.optional) continue;
      const nlohmann::json& x = j.contains(key) ? j[key] : nlohmann::json();
      if (!x.is_number() || !(x.get<double>() >= c.min && x.get<double>() <= c.max))
        json_io::Bad(file, "/" + key,
                     "a number in [" + FormatReal(c.min) + ", " + FormatReal(c.max) + "] " + std::string(c.unit), x);
      theta_[ThetaIndex(c.name)] = x.get<double>();
    }
  }

  std::vector<ThetaBound> DoThetaBounds() const override {
    std::vector<ThetaBound> out;
    for (const ThetaComponent& c : kThetaComponents)
      if (const std::optional<double>& v = theta_[ThetaIndex(c.name)]) out.push_back({std::string(c.name), *v, *v});
    return out;
  }

  StrategyAction DoAct(const Observation&, const Task&, const Conditioning&, const InteractionLatent&) override {
    StrategyAction a;
    for (const ThetaComponent& c : kThetaComponents) c.set(a, theta_[ThetaIndex(c.name)]);
    return a;
  }

  // Not set: an optional component the Execution holds at its nominal.
  std::array<std::optional<double>, kThetaComponents.size()> theta_ = [] {
    std::array<std::optional<double>, kThetaComponents.size()> t{};
    t[ThetaIndex("v_x_mps")] = 0.3;
    t[ThetaIndex("omega_z_radps")] = 0.0;
    t[ThetaIndex("body_height_m")] = 0.28;
    return t;
  }();
  std::string file_;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::ConstantStrategy, "constant", "1.1.0")

#pragma once
// A constant command: Θ's components as plugin parameters (each with the
// range every Execution accepts; the optional ones left to the Execution
// when not set) and the constant command file `tracer baseline fixed`
// writes. Shared by the `constant` and `steered` Strategies and by the
// trainer (the nominal of a residual policy, policy_network.h).
// Header-only: each plugin is its own shared object.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/common/json_file.h"
#include "core/common/param.h"
#include "core/common/param_list.h"
#include "core/layers/messages.h"
#include "core/layers/theta.h"

namespace tracer {

/// One value per component of Θ, in kThetaComponents order; an unset
/// optional component is held at the Execution's nominal.
using ThetaValues = std::array<std::optional<double>, kThetaComponents.size()>;

/// The paper's nominal command: 0.3 m/s straight ahead at 0.28 m, the
/// Execution's own gait.
inline ThetaValues NominalTheta() {
  ThetaValues t{};
  t[ThetaIndex("v_x_mps")] = 0.3;
  t[ThetaIndex("omega_z_radps")] = 0.0;
  t[ThetaIndex("body_height_m")] = 0.28;
  return t;
}

/// Visits every component of Θ but `skip` as a parameter named after it.
inline void VisitThetaParams(ParamVisitor& v, ThetaValues& theta, std::string_view skip = {}) {
  for (const ThetaComponent& c : kThetaComponents) {
    if (c.name == skip) continue;
    ParamSpec spec{.name = std::string(c.name), .unit = std::string(c.unit), .description = std::string(c.meaning),
                   .min = c.min, .max = c.max};
    std::optional<double>& value = theta[ThetaIndex(c.name)];
    if (c.optional) {
      spec.description += "; not set = the Execution's nominal";
      v.Visit(spec, value);
    } else {
      double required = *value;
      v.Visit(spec, required);
      value = required;
    }
  }
}

/// Reads a constant command file (an object with a number for each required
/// component of Θ, optionally the optional ones) into `theta`, each value
/// checked against its range; a bad file is an InputError naming the file
/// and the JSON pointer. Components in `skip` are not read (nor required).
inline void ReadConstantCommandFile(const std::filesystem::path& path, ThetaValues& theta,
                                    std::string_view skip = {}) {
  const std::string file = path.string();
  const nlohmann::json j =
      json_io::ParseText(json_io::ReadText(path, "the constant command file"), file, "a constant command file");
  if (!j.is_object()) json_io::Bad(file, "", "an object of Θ components", j);
  // A Fixed command of a 6-D policy has the gait components too.
  for (const ThetaComponent& c : kThetaComponents) {
    const std::string key(c.name);
    if (c.name == skip || (!j.contains(key) && c.optional)) continue;
    const nlohmann::json& x = j.contains(key) ? j[key] : nlohmann::json();
    if (!x.is_number() || !(x.get<double>() >= c.min && x.get<double>() <= c.max))
      json_io::Bad(file, "/" + key,
                   "a number in [" + FormatReal(c.min) + ", " + FormatReal(c.max) + "] " + std::string(c.unit), x);
    theta[ThetaIndex(c.name)] = x.get<double>();
  }
}

/// Θ with every component of `theta` that is set.
inline StrategyAction ActionOf(const ThetaValues& theta) {
  StrategyAction a;
  for (const ThetaComponent& c : kThetaComponents) c.set(a, theta[ThetaIndex(c.name)]);
  return a;
}

}  // namespace tracer

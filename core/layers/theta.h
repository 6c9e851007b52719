#pragma once
// Θ declared once. Every component of the Strategy action (paper Eq. 1) is a
// row of kThetaComponents: its name (the field, the SQL column, the JSON key
// and the spec parameter), unit, whether it is optional, the range every
// Execution accepts and its meaning. Everything that lists Θ derives from
// this table: the SQL columns and binds of `decision`, the worker codec, the
// policy's action mapping, the Fixed baseline's averaging and its file, the
// `constant` Strategy's parameters, the Interaction dataset, the replay's
// series. Adding a component is a field of StrategyAction, a row here, and
// the code that uses the new component (docs/writing_a_plugin.md, "Adding a
// component of Θ").

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/layers/messages.h"

namespace tracer {

/// One component of Θ.
struct ThetaComponent {
  std::string_view name;     ///< field of StrategyAction, SQL column, JSON key
  std::string_view unit;     ///< SI unit ("1": dimensionless)
  bool optional;             ///< an Execution holds its nominal value when absent
  double min, max;           ///< the range every Execution accepts (inclusive)
  std::string_view meaning;  ///< one line
  std::optional<double> (*get)(const StrategyAction&);
  /// Sets the component; nullopt clears an optional one (a required one
  /// must be given a value).
  void (*set)(StrategyAction&, std::optional<double>);
};

namespace theta_detail {
template <double StrategyAction::*M>
constexpr std::optional<double> GetRequired(const StrategyAction& a) { return a.*M; }
template <double StrategyAction::*M>
constexpr void SetRequired(StrategyAction& a, std::optional<double> v) { a.*M = v.value_or(a.*M); }
template <std::optional<double> StrategyAction::*M>
constexpr std::optional<double> GetOptional(const StrategyAction& a) { return a.*M; }
template <std::optional<double> StrategyAction::*M>
constexpr void SetOptional(StrategyAction& a, std::optional<double> v) { a.*M = v; }
}  // namespace theta_detail

/// Every component of Θ, in the order of the SQL columns and of a policy's
/// outputs. The first three are the paper's 3-D action.
inline constexpr std::array<ThetaComponent, 6> kThetaComponents = {{
    {"v_x_mps", "m/s", false, -1.0, 1.0, "forward velocity command, body frame",
     theta_detail::GetRequired<&StrategyAction::v_x_mps>, theta_detail::SetRequired<&StrategyAction::v_x_mps>},
    {"omega_z_radps", "rad/s", false, -2.0, 2.0, "yaw-rate command",
     theta_detail::GetRequired<&StrategyAction::omega_z_radps>,
     theta_detail::SetRequired<&StrategyAction::omega_z_radps>},
    {"body_height_m", "m", false, 0.1, 0.6, "trunk height above the terrain under it",
     theta_detail::GetRequired<&StrategyAction::body_height_m>,
     theta_detail::SetRequired<&StrategyAction::body_height_m>},
    {"swing_height_m", "m", true, 0.0, 0.3, "swing apex above the lift-off/touch-down line",
     theta_detail::GetOptional<&StrategyAction::swing_height_m>,
     theta_detail::SetOptional<&StrategyAction::swing_height_m>},
    {"gait_period_s", "s", true, 0.2, 2.0, "full gait cycle",
     theta_detail::GetOptional<&StrategyAction::gait_period_s>,
     theta_detail::SetOptional<&StrategyAction::gait_period_s>},
    {"duty_factor", "1", true, 0.3, 0.95, "stance fraction of the gait cycle",
     theta_detail::GetOptional<&StrategyAction::duty_factor>, theta_detail::SetOptional<&StrategyAction::duty_factor>},
}};

/// The number of components of the paper's 3-D action (the first rows).
inline constexpr std::size_t kPaperThetaSize = 3;

/// The names of every component, in table order (the SQL columns).
std::vector<std::string> ThetaColumnNames();

/// The components as an SQL column list, each name prefixed ("d." gives
/// "d.v_x_mps, d.omega_z_radps, ...").
std::string ThetaList(std::string_view prefix = "");

/// The row named `name`, or nullptr.
const ThetaComponent* FindThetaComponent(std::string_view name);
/// Its index in kThetaComponents; npos when there is none.
std::size_t ThetaIndex(std::string_view name);

/// Empty when every present component of `a` is finite and inside its
/// accepted range, else the first that is not, e.g. "duty_factor 0.99
/// outside [0.3, 0.95]".
std::string ThetaRangeViolation(const StrategyAction& a);

/// The bounds a Strategy commands one component within (a policy's action
/// space, a constant's value); a subset of the component's accepted range.
struct ThetaBound {
  std::string name;
  double lower = 0.0, upper = 0.0;
};

}  // namespace tracer

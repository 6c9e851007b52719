#pragma once
// The nmpc plugin's parameters: the struct the controller reads and the
// visitor that gives each its JSON key, unit, description and range
// (`tracer plugins`, stored param rows, spec validation).

#include <cstdint>
#include <optional>
#include <string>

#include "core/common/param.h"
#include "plugins/execution/nmpc/centroidal_nlp.h"
#include "plugins/execution/nmpc/foothold.h"
#include "plugins/execution/nmpc/leg_control.h"
#include "plugins/execution/nmpc/nmpc_solver.h"
#include "plugins/execution/nmpc/slip_estimator.h"
#include "plugins/execution/nmpc/terrain_plan.h"

namespace tracer::nmpc {

/// Every tunable of the plugin (VisitNmpcParams gives each its unit,
/// description and range).
struct NmpcParams {
  std::string gait = "trot";
  std::optional<double> gait_period_s;  ///< used when Θ has none; not set: the gait's nominal
  std::optional<double> duty_factor;    ///< used when Θ has none; not set: the gait's nominal
  double swing_height_m = 0.07; ///< used when Θ has none
  double mpc_rate_hz = 50.0;
  std::int64_t horizon_stages = 12;
  double stage_dt_s = 0.02;
  double friction_coefficient = 0.7;   ///< friction-cone μ planned with at most (inscribed pyramid: ≈ 0.5 per tangent), capped by the context's
  double friction_safety = 0.8;        ///< μ ≤ friction_safety · context friction
  bool inscribed_pyramid = true;       ///< the pyramid inside the cone: tangents ≤ μ/√2
  double max_normal_force_factor = 1.0;  ///< f_max = factor · m g
  bool use_context_payload = true;       ///< add the context's payload to the model mass
  CostWeights weights;
  FootholdParams foothold;
  SwingGains swing;
  std::string linear_solver = "ldlt";
  std::string swing_leg_forces = "zero_force_map";
  std::int64_t max_iterations = 25;
  double tolerance = 1e-3;
  double mu_init = 1e-5;
  double max_solve_time_ms = 1000.0;
  bool warm_start = true;
  bool warm_start_rollout = true;  ///< re-simulate the shifted forces from the new state
  bool tune_allocator = false;     ///< process-wide glibc mallopt, see nmpc_solver.cc
  std::string ldlt_library;        ///< path of libtracer_nmpc_ldlt.so; empty = found next to the build
  // Terrain awareness (terrain_plan.h, slip_estimator.h).
  FootholdSearchParams foothold_search;
  double search_freeze_progress = 0.5;  ///< a swing keeps its search offset after this share of the swing
  SwingClearanceParams swing_clearance;
  double trunk_pitch_gain = 1.0;        ///< trunk pitch reference = gain × the ground plane's incline (0 = level)
  double max_trunk_pitch_rad = 0.35;
  SlipParams slip;
};

/// Visits every member of `p` in the order of `tracer plugins` and of the
/// stored param rows (keep it): the gait, horizon and contact settings, then
/// the groups weights, foothold, swing, solver, foothold_search,
/// swing_clearance, trunk and slip.
void VisitNmpcParams(ParamVisitor& v, NmpcParams& p);

/// Solver settings of `params` (shared by the controller and the benchmarks).
SolverOptions SolverOptionsFor(const NmpcParams& params);

}  // namespace tracer::nmpc

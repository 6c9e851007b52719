#include "plugins/execution/nmpc/nmpc_params.h"

#include "core/layers/theta.h"

namespace tracer::nmpc {
namespace {

// VisitNmpcParams in its groups, one function each. The visiting order is
// the order of `tracer plugins` and of the stored param rows: keep it. The last
// four groups are sub-objects (BeginGroup) so that their JSON paths nest.

// The periodic gait and the swing apex used when Θ does not set them.
void VisitGaitParams(ParamVisitor& v, NmpcParams& p) {
  v.Visit({.name = "gait", .unit = "", .description = "periodic gait"}, p.gait, {"trot", "pace", "crawl"});
  // The ranges are Θ's (core/layers/theta.h): one valid range per component.
  auto theta = [](const char* name) { return *FindThetaComponent(name); };
  v.Visit({.name = "gait_period_s", .unit = "s", .description = "cycle when Θ has none; not set = the gait's nominal",
           .min = theta("gait_period_s").min, .max = theta("gait_period_s").max},
          p.gait_period_s);
  v.Visit({.name = "duty_factor", .unit = "1", .description = "stance fraction when Θ has none; not set = nominal",
           .min = theta("duty_factor").min, .max = theta("duty_factor").max},
          p.duty_factor);
  v.Visit({.name = "swing_height_m", .unit = "m", .description = "swing apex when Θ has none",
           .min = theta("swing_height_m").min, .max = theta("swing_height_m").max},
          p.swing_height_m);
}

// How often the NMPC re-solves and how far and how finely it looks ahead.
void VisitHorizonParams(ParamVisitor& v, NmpcParams& p) {
  v.Visit({.name = "mpc_rate_hz", .unit = "Hz", .description = "NMPC re-solve rate", .min = 10.0, .max = 500.0},
          p.mpc_rate_hz);
  v.Visit({.name = "horizon_stages", .unit = "1", .description = "NMPC stages N (horizon N·stage_dt_s)", .min = 2,
           .max = 50},
          p.horizon_stages);
  v.Visit({.name = "stage_dt_s", .unit = "s", .description = "NMPC node spacing", .min = 0.005, .max = 0.05},
          p.stage_dt_s);
}

// The contact-force bounds: the friction pyramid and the normal-force cap,
// the latter in robot weights, hence the payload that adds to the weight.
void VisitContactParams(ParamVisitor& v, NmpcParams& p) {
  v.Visit({.name = "friction_coefficient", .unit = "1", .description = "friction-cone μ planned with (upper bound)",
           .min = 0.05, .max = 2.0},
          p.friction_coefficient);
  v.Visit({.name = "friction_safety", .unit = "1",
           .description = "μ is at most this fraction of the context's friction", .min = 0.1, .max = 1.0},
          p.friction_safety);
  v.Visit({.name = "inscribed_pyramid", .unit = "",
           .description = "pyramid inside the friction cone (tangents ≤ μ/√2); off = circumscribed (≤ μ each)"},
          p.inscribed_pyramid);
  v.Visit({.name = "max_normal_force_factor", .unit = "1", .description = "f_max per foot in robot weights",
           .min = 0.2, .max = 5.0},
          p.max_normal_force_factor);
  v.Visit({.name = "use_context_payload", .unit = "", .description = "add the context's payload to the model mass"},
          p.use_context_payload);
}

void VisitCostWeights(ParamVisitor& v, CostWeights& w) {
  v.BeginGroup("weights", "NMPC cost weights, 1/unit² of each tracked quantity");
  v.Visit({.name = "position_xy", .unit = "1/m^2", .description = "drift from the commanded path", .min = 1e-6, .max = 1e6},
          w.position_xy);
  v.Visit({.name = "height", .unit = "1/m^2", .description = "trunk height", .min = 1e-6, .max = 1e6}, w.height);
  v.Visit({.name = "velocity_xy", .unit = "1/(m/s)^2", .description = "horizontal velocity", .min = 1e-6, .max = 1e6},
          w.velocity_xy);
  v.Visit({.name = "velocity_z", .unit = "1/(m/s)^2", .description = "vertical velocity", .min = 1e-6, .max = 1e6},
          w.velocity_z);
  v.Visit({.name = "roll_pitch", .unit = "1/rad^2", .description = "level posture", .min = 1e-6, .max = 1e6},
          w.roll_pitch);
  v.Visit({.name = "yaw", .unit = "1/rad^2", .description = "heading along the yaw-rate command", .min = 1e-6, .max = 1e6},
          w.yaw);
  v.Visit({.name = "angular_rate_xy", .unit = "1/(rad/s)^2", .description = "roll and pitch rates", .min = 1e-6,
           .max = 1e6},
          w.angular_rate_xy);
  v.Visit({.name = "yaw_rate", .unit = "1/(rad/s)^2", .description = "yaw-rate tracking", .min = 1e-6, .max = 1e6},
          w.yaw_rate);
  v.Visit({.name = "force", .unit = "1", .description = "force coefficients about the static split (body weights)",
           .min = 1e-6, .max = 1e6},
          w.force);
  v.Visit({.name = "terminal_factor", .unit = "1", .description = "state weights at the last node ×", .min = 1.0,
           .max = 100.0},
          w.terminal_factor);
  v.EndGroup();
}

void VisitFootholdParams(ParamVisitor& v, FootholdParams& f) {
  v.BeginGroup("foothold", "Raibert + capture-point foothold heuristic");
  v.Visit({.name = "capture_gain", .unit = "1", .description = "× √(h/g) on the velocity error", .min = 0.0, .max = 3.0},
          f.capture_gain);
  v.Visit({.name = "max_capture_offset_m", .unit = "m", .description = "clip of the capture-point term", .min = 0.0,
           .max = 0.3},
          f.max_capture_offset_m);
  v.Visit({.name = "max_step_offset_m", .unit = "m", .description = "clip of the offset from the hip", .min = 0.0,
           .max = 0.5},
          f.max_step_offset_m);
  v.EndGroup();
}

void VisitSwingGains(ParamVisitor& v, SwingGains& s) {
  v.BeginGroup("swing", "swing-leg task-space control");
  v.Visit({.name = "kp_Npm", .unit = "N/m", .description = "stiffness", .min = 0.0, .max = 1e5}, s.kp_Npm);
  v.Visit({.name = "kd_Nspm", .unit = "N·s/m", .description = "damping", .min = 0.0, .max = 1e4}, s.kd_Nspm);
  v.Visit({.name = "feedforward_mass_kg", .unit = "kg", .description = "acceleration feed-forward mass", .min = 0.0,
           .max = 5.0},
          s.feedforward_mass_kg);
  v.EndGroup();
}

void VisitSolverParams(ParamVisitor& v, NmpcParams& p) {
  v.BeginGroup("solver", "Ipopt and its linear solver");
  v.Visit({.name = "linear_solver", .unit = "", .description = "KKT solver: this plugin's LDLᵀ or Ipopt's MUMPS"},
          p.linear_solver, {"ldlt", "mumps"});
  v.Visit({.name = "swing_leg_forces", .unit = "",
           .description = "swing legs: zero force map (constant structure) or bounds at zero"},
          p.swing_leg_forces, {"zero_force_map", "bounded_at_zero"});
  v.Visit({.name = "max_iterations", .unit = "1", .description = "Ipopt iterations per solve", .min = 1, .max = 500},
          p.max_iterations);
  v.Visit({.name = "tolerance", .unit = "1", .description = "Ipopt tol", .min = 1e-10, .max = 1.0}, p.tolerance);
  v.Visit({.name = "mu_init", .unit = "1", .description = "initial barrier parameter of warm starts", .min = 1e-10,
           .max = 1.0},
          p.mu_init);
  v.Visit({.name = "max_solve_time_ms", .unit = "ms",
           .description = "wall-clock hang guard per solve (a tight one makes results load-dependent)", .min = 0.1,
           .max = 1e5},
          p.max_solve_time_ms);
  v.Visit({.name = "warm_start", .unit = "", .description = "warm-start from the shifted previous solution"},
          p.warm_start);
  v.Visit({.name = "warm_start_rollout", .unit = "",
           .description = "warm start re-simulates the shifted forces from the new state (dynamics-feasible)"},
          p.warm_start_rollout);
  v.Visit({.name = "ldlt_library", .unit = "",
           .description = "path of libtracer_nmpc_ldlt.so; empty = the build's or next to the plugin"},
          p.ldlt_library, {});
  v.Visit({.name = "tune_allocator", .unit = "",
           .description = "keep glibc from returning heap to the kernel between solves (process-wide)"},
          p.tune_allocator);
  v.EndGroup();
}

// Terrain awareness: footholds off edges, swings over obstacles, the trunk
// along the ground plane, the friction lowered where feet slip.
void VisitTerrainParams(ParamVisitor& v, NmpcParams& p) {
  FootholdSearchParams& f = p.foothold_search;
  v.BeginGroup("foothold_search", "footholds moved off edges and steep cells (terrain_plan.h)");
  v.Visit({.name = "search_radius_m", .unit = "m", .description = "candidates within this distance; 0 = no search",
           .min = 0.0, .max = 0.3},
          f.search_radius_m);
  v.Visit({.name = "grid_step_m", .unit = "m", .description = "candidate grid spacing", .min = 0.005, .max = 0.1},
          f.grid_step_m);
  v.Visit({.name = "support_radius_m", .unit = "m", .description = "disc whose unevenness scores a candidate",
           .min = 0.01, .max = 0.2},
          f.support_radius_m);
  v.Visit({.name = "flatness_tolerance_m", .unit = "m", .description = "unevenness that still counts as even",
           .min = 0.0, .max = 0.1},
          f.flatness_tolerance_m);
  v.Visit({.name = "max_tilt_rad", .unit = "rad", .description = "steeper ground counts as uneven", .min = 0.05,
           .max = 1.5},
          f.max_tilt_rad);
  v.Visit({.name = "freeze_progress", .unit = "1", .description = "swing share after which the offset is kept",
           .min = 0.0, .max = 1.0},
          p.search_freeze_progress);
  v.EndGroup();
  SwingClearanceParams& c = p.swing_clearance;
  v.BeginGroup("swing_clearance", "swings raised over the ground between lift-off and touchdown");
  v.Visit({.name = "enabled", .unit = "", .description = "check the path against the height map"}, c.enabled);
  v.Visit({.name = "margin_m", .unit = "m", .description = "foot bottom above the ground under it", .min = 0.0,
           .max = 0.2},
          c.margin_m);
  v.Visit({.name = "lift_fraction", .unit = "1", .description = "over an obstacle: vertical-only share at each end",
           .min = 0.0, .max = 0.4},
          c.lift_fraction);
  v.Visit({.name = "max_apex_m", .unit = "m", .description = "cap of the raised apex", .min = 0.0, .max = 0.5},
          c.max_apex_m);
  v.Visit({.name = "samples", .unit = "1", .description = "path points checked", .min = 2, .max = 200}, c.samples);
  v.EndGroup();
  v.BeginGroup("trunk", "trunk reference along the ground plane under the footprint");
  v.Visit({.name = "pitch_gain", .unit = "1", .description = "pitch reference × the plane's incline (0 = level)",
           .min = 0.0, .max = 1.0},
          p.trunk_pitch_gain);
  v.Visit({.name = "max_pitch_rad", .unit = "rad", .description = "clip of the pitch reference", .min = 0.0,
           .max = 0.8},
          p.max_trunk_pitch_rad);
  v.EndGroup();
  SlipParams& sl = p.slip;
  v.BeginGroup("slip", "planned friction lowered where stance feet slide (slip_estimator.h)");
  v.Visit({.name = "enabled", .unit = "", .description = "estimate slip; off = plan with the context's μ"},
          sl.enabled);
  v.Visit({.name = "slip_distance_m", .unit = "m", .description = "stance-foot travel that counts as sliding",
           .min = 0.005, .max = 0.3},
          sl.slip_distance_m);
  v.Visit({.name = "settle_time_s", .unit = "s", .description = "stance time before a foot's reference is taken",
           .min = 0.0, .max = 0.3},
          sl.settle_time_s);
  v.Visit({.name = "margin", .unit = "1", .description = "μ after a slip = margin × commanded |f_t|/f_n",
           .min = 0.1, .max = 1.0},
          sl.margin);
  v.Visit({.name = "min_friction", .unit = "1", .description = "floor of the planned μ", .min = 0.01, .max = 1.0},
          sl.min_friction);
  v.Visit({.name = "recovery_time_s", .unit = "s", .description = "time constant back to the nominal μ",
           .min = 0.0, .max = 60.0},
          sl.recovery_time_s);
  v.EndGroup();
}

}  // namespace

void VisitNmpcParams(ParamVisitor& v, NmpcParams& p) {
  VisitGaitParams(v, p);
  VisitHorizonParams(v, p);
  VisitContactParams(v, p);
  VisitCostWeights(v, p.weights);
  VisitFootholdParams(v, p.foothold);
  VisitSwingGains(v, p.swing);
  VisitSolverParams(v, p);
  VisitTerrainParams(v, p);
}

SolverOptions SolverOptionsFor(const NmpcParams& p) {
  SolverOptions o;
  o.linear_solver = ParseLinearSolverKind(p.linear_solver);
  o.swing_leg_forces = ParseSwingLegForces(p.swing_leg_forces);
  o.max_iterations = static_cast<int>(p.max_iterations);
  o.tolerance = p.tolerance;
  o.mu_init_warm = p.mu_init;
  o.max_solve_time_ms = p.max_solve_time_ms;
  o.warm_start = p.warm_start;
  o.rollout_warm_start = p.warm_start_rollout;
  o.tune_allocator = p.tune_allocator;
  o.ldlt_library = p.ldlt_library;
  return o;
}

}  // namespace tracer::nmpc

#include "plugins/execution/nmpc/nmpc_controller.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/common/check.h"
#include "core/common/constants.h"
#include "core/common/error.h"
#include "core/layers/theta.h"
#include "core/model/robot_model.h"
#include "core/model/rotation.h"
#include "core/model/terrain.h"
#include "plugins/execution/nmpc/swing.h"

namespace tracer::nmpc {
namespace {

double WrapToPi(double a) { return std::remainder(a, 2.0 * M_PI); }

// Unit vector along `heading` in the plane orthogonal to n.
Eigen::Vector3d TangentAlong(const Eigen::Vector3d& n, double heading_rad) {
  const Eigen::Vector3d h(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  Eigen::Vector3d t = h - h.dot(n) * n;
  if (t.norm() < 1e-6) t = n.unitOrthogonal();
  return t.normalized();
}

// DoVisitParams in its groups, one function each. The visiting order is the
// order of `tracer plugins` and of the stored param rows: keep it. The last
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
  v.Visit({.name = "friction_coefficient", .unit = "1", .description = "μ of the friction pyramid (upper bound)",
           .min = 0.05, .max = 2.0},
          p.friction_coefficient);
  v.Visit({.name = "friction_safety", .unit = "1",
           .description = "μ is at most this fraction of the context's friction", .min = 0.1, .max = 1.0},
          p.friction_safety);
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

}  // namespace

RigidBodyInertia SrbInertiaLumpedAtHips(const RobotModel& model) {
  struct PointMass {
    double m;
    Eigen::Vector3d p;
  };
  const InertialData& trunk = model.bodies()[0].inertial;
  std::vector<PointMass> legs;
  double mass = trunk.mass_kg;
  Eigen::Vector3d moment = trunk.mass_kg * trunk.p_L_com_m;  // trunk frame L = B
  for (int b = 1; b < model.num_bodies(); ++b) {
    const BodyData& body = model.bodies()[b];
    const int leg = model.joint(body.joint).leg;
    legs.push_back({body.inertial.mass_kg, model.HipPosition_B(leg)});
    mass += body.inertial.mass_kg;
    moment += body.inertial.mass_kg * model.HipPosition_B(leg);
  }
  RigidBodyInertia out;
  out.mass_kg = mass;
  out.p_B_com_m = moment / mass;
  // Parallel-axis theorem: I about c of a mass m at p adds m(|r|² 1 − r rᵀ), r = p − c.
  const auto shift = [&](double m, const Eigen::Vector3d& p) -> Eigen::Matrix3d {
    const Eigen::Vector3d r = p - out.p_B_com_m;
    return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  };
  out.I_com_B_kgm2 = trunk.I_com_L_kgm2 + shift(trunk.mass_kg, trunk.p_L_com_m);
  for (const PointMass& pm : legs) out.I_com_B_kgm2 += shift(pm.m, pm.p);
  return out;
}

SrbParams SrbParamsFor(const RobotModel& model, double payload_kg) {
  const RigidBodyInertia body = SrbInertiaLumpedAtHips(payload_kg > 0.0 ? model.WithTrunkPayload(payload_kg) : model);
  SrbParams p;
  p.mass_kg = body.mass_kg;
  p.inertia_B_kgm2 = body.I_com_B_kgm2;
  return p;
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

struct LegMemory {
  bool stance = true;
  Eigen::Vector3d p_W_liftoff = Eigen::Vector3d::Zero();  ///< foot centre at the last lift-off
};

struct NmpcController::Impl {
  // Run (Configure).
  const RobotModel* robot = nullptr;
  double dt_sim_s = kDefaultDtSim_s;
  Eigen::Vector3d p_B_com = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector2d, kNumLegs> hip_xy_B;
  std::array<double, kNumLegs> foot_radius_m{};
  std::array<std::array<int, 3>, kNumLegs> joint_index{};
  JointGuard guard;
  GaitKind gait_kind = GaitKind::kTrot;
  GaitTiming nominal_timing;
  SolverOptions solver_options;
  NlpShape shape;
  int steps_per_solve = 10;

  // Episode (Reset).
  const TerrainMap* terrain = nullptr;
  TerrainMap flat = TerrainMap::Flat();
  double model_mass_kg = 0.0;
  double mu = 0.5;
  GaitScheduler gait;
  FootholdPlanner planner;
  std::array<LegMemory, kNumLegs> legs;
  long tick = 0;
  long last_solve_tick = -1;
  double yaw_unwrapped = 0.0;
  NlpData data;
  std::vector<SolveRecord> records;

  double GroundReference(const Eigen::Vector2d& p_xy, double yaw) const {
    // Mean terrain height under the trunk and its nominal footprint: the
    // "terrain under the trunk" of the height command, without its bumps.
    const Eigen::Rotation2Dd R(yaw);
    double sum = terrain->HeightAt(p_xy.x(), p_xy.y());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector2d p = p_xy + R * hip_xy_B[leg];
      sum += terrain->HeightAt(p.x(), p.y());
    }
    return sum / (kNumLegs + 1);
  }
};

NmpcController::NmpcController() : impl_(std::make_unique<Impl>()) {}
NmpcController::~NmpcController() = default;

void NmpcController::DoVisitParams(ParamVisitor& v) {
  NmpcParams& p = params_;
  VisitGaitParams(v, p);
  VisitHorizonParams(v, p);
  VisitContactParams(v, p);
  VisitCostWeights(v, p.weights);
  VisitFootholdParams(v, p.foothold);
  VisitSwingGains(v, p.swing);
  VisitSolverParams(v, p);
}

void NmpcController::DoConfigure(const LayerConfig& config) {
  TRACER_CHECK_MSG(config.robot != nullptr, "nmpc: Configure needs a robot model");
  Impl& m = *impl_;
  const NmpcParams& p = params_;
  const RobotModel& robot = *config.robot;
  if (robot.num_joints() != kNumLegs * 3)
    throw InputError("nmpc: expected a quadruped with 12 actuated joints, model '" + robot.name() + "' has " +
                     std::to_string(robot.num_joints()));
  m.robot = &robot;
  m.dt_sim_s = config.dt_sim_s;

  // Everything robot-specific comes from the model.
  // The state estimate refers to the true centre of mass (legs where they are).
  m.p_B_com = robot.HomeCompositeInertia_B().p_B_com_m;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.hip_xy_B[leg] = robot.NominalFootPosition_B(leg).head<2>();
    m.foot_radius_m[leg] = robot.foot_radius_m(leg);
    for (int j = 0; j < 3; ++j) m.joint_index[leg][j] = robot.JointIndex(leg, j);
  }
  m.guard.lower_rad = robot.lower_limits_rad();
  m.guard.upper_rad = robot.upper_limits_rad();
  m.guard.effort_Nm = robot.effort_limits_Nm();

  m.gait_kind = ParseGaitKind(p.gait);
  m.nominal_timing = NominalTiming(m.gait_kind);
  if (p.gait_period_s) m.nominal_timing.period_s = *p.gait_period_s;
  if (p.duty_factor) m.nominal_timing.duty_factor = *p.duty_factor;

  m.shape = NlpShape{static_cast<int>(p.horizon_stages), p.stage_dt_s};
  m.steps_per_solve = std::max(1, static_cast<int>(std::lround(1.0 / (p.mpc_rate_hz * m.dt_sim_s))));
  m.solver_options = SolverOptionsFor(p);
  m.planner = FootholdPlanner(p.foothold);
  solver_.reset();  // rebuilt at Reset with this run's settings
}

void NmpcController::DoReset(const EpisodeSetup& episode) {
  Impl& m = *impl_;
  TRACER_CHECK_MSG(m.robot != nullptr, "nmpc: Reset before Configure");
  m.terrain = episode.terrain != nullptr ? episode.terrain : &m.flat;
  const double payload = params_.use_context_payload ? episode.context.payload_kg : 0.0;
  const SrbParams srb = SrbParamsFor(*m.robot, payload);
  // Friction: never plan with more than a safe fraction of the ground's.
  m.mu = std::min(params_.friction_coefficient, params_.friction_safety * episode.context.friction);

  if (!solver_ || std::abs(srb.mass_kg - m.model_mass_kg) > 1e-9) {
    solver_ = std::make_unique<NmpcSolver>(srb, m.shape, params_.weights, m.solver_options);
    m.model_mass_kg = srb.mass_kg;
  }
  solver_->Reset();
  m.gait = GaitScheduler(m.gait_kind);
  m.gait.Reset(0.0);
  m.tick = 0;
  m.last_solve_tick = -1;
  m.records.clear();
  snapshot_ = ControllerSnapshot{};
}

// ---------------------------------------------------------------------------
// One control tick, step by step.

namespace {

// What the tick knows about the trunk.
struct TrunkEstimate {
  Eigen::Matrix3d R_WB;
  Eigen::Vector3d r_com_W;  ///< trunk origin → CoM, world frame
  State x0;                 ///< the NMPC's state (CoM, rpy with unwrapped yaw, body rates)
  double yaw = 0.0;         ///< unwrapped
};

// What the tick knows about each leg.
struct LegsNow {
  std::array<Eigen::Vector3d, kNumLegs> q, qd, p_B_foot, p_W_foot;
  std::array<Eigen::Matrix3d, kNumLegs> J_B;
};

// One control tick: the steps of DoControl in order, each a function.
class ControlTick {
 public:
  ControlTick(NmpcController::Impl& m, const NmpcParams& params, NmpcSolver& solver, ControllerSnapshot& snapshot,
              const std::function<void(const NlpData&, const SolveOutcome&)>& observer, const RobotState& x,
              const StrategyAction& theta)
      : m_(m), params_(params), solver_(solver), snapshot_(snapshot), observer_(observer), x_(x), theta_(theta) {}

  JointTorques Run() {
    AdvanceGait();
    EstimateTrunk();
    ReadLegs();
    PlanFootholds();
    if (m_.last_solve_tick < 0 || m_.tick - m_.last_solve_tick >= m_.steps_per_solve) Solve();
    Eigen::VectorXd tau = LegTorques();
    snapshot_.srb_state = trunk_.x0;
    ++m_.tick;
    JointTorques u;
    u.tau_Nm = m_.guard.Apply(tau, x_.q_rad, x_.qd_radps);
    return u;
  }

 private:
  // Gait timing: Θ's optional components when present, else nominal. The
  // Strategy layer's contract already keeps them inside their accepted
  // ranges (core/layers/theta.h).
  void AdvanceGait() {
    GaitTiming timing = m_.nominal_timing;
    if (theta_.gait_period_s) timing.period_s = *theta_.gait_period_s;
    if (theta_.duty_factor) timing.duty_factor = *theta_.duty_factor;
    swing_height_ = theta_.swing_height_m.value_or(params_.swing_height_m);
    m_.gait.Advance(m_.tick == 0 ? 0.0 : m_.dt_sim_s, timing);
    swing_s_ = m_.gait.swing_duration_s();
  }

  // The single-rigid-body state x0 refers to the centre of mass.
  void EstimateTrunk() {
    trunk_.R_WB = x_.q_WB.normalized().toRotationMatrix();
    const Eigen::Vector3d rpy = RollPitchYaw(trunk_.R_WB);
    m_.yaw_unwrapped = m_.tick == 0 ? rpy.z() : m_.yaw_unwrapped + WrapToPi(rpy.z() - m_.yaw_unwrapped);
    trunk_.yaw = m_.yaw_unwrapped;
    trunk_.r_com_W = trunk_.R_WB * m_.p_B_com;
    trunk_.x0.segment<3>(StateIndex::kPos) = x_.p_W_base_m + trunk_.r_com_W;
    trunk_.x0.segment<3>(StateIndex::kVel) = x_.v_W_base_mps + x_.w_W_base_radps.cross(trunk_.r_com_W);
    trunk_.x0.segment<3>(StateIndex::kRpy) << rpy.x(), rpy.y(), trunk_.yaw;
    trunk_.x0.segment<3>(StateIndex::kOmega) = trunk_.R_WB.transpose() * x_.w_W_base_radps;
  }

  // Leg kinematics, and the lift-off point of each new swing.
  void ReadLegs() {
    const RobotModel& robot = *m_.robot;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      for (int j = 0; j < 3; ++j) {
        legs_.q[leg](j) = x_.q_rad(m_.joint_index[leg][j]);
        legs_.qd[leg](j) = x_.qd_radps(m_.joint_index[leg][j]);
      }
      legs_.p_B_foot[leg] = robot.FootPosition_B(leg, legs_.q[leg]);
      legs_.J_B[leg] = robot.FootJacobian_B(leg, legs_.q[leg]);
      legs_.p_W_foot[leg] = x_.p_W_base_m + trunk_.R_WB * legs_.p_B_foot[leg];
      const bool stance = m_.gait.InStance(leg);
      if (m_.tick == 0 || (m_.legs[leg].stance && !stance)) m_.legs[leg].p_W_liftoff = legs_.p_W_foot[leg];
      m_.legs[leg].stance = stance;
    }
  }

  // Footholds of every leg's next touchdown (re-planned every tick).
  void PlanFootholds() {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      FootholdQuery q;
      q.p_W_base_xy_m = x_.p_W_base_m.head<2>();
      q.yaw_rad = trunk_.yaw;
      q.v_W_xy_mps = trunk_.x0.segment<2>(StateIndex::kVel);
      q.v_x_ref_mps = theta_.v_x_mps;
      q.omega_z_ref_radps = theta_.omega_z_radps;
      q.time_to_touchdown_s =
          m_.legs[leg].stance ? m_.gait.TimeToLiftoff(leg) + swing_s_ : m_.gait.TimeToTouchdown(leg);
      q.stance_duration_s = m_.gait.stance_duration_s();
      q.height_m = theta_.body_height_m;
      q.p_B_hip_xy_m = m_.hip_xy_B[leg];
      q.foot_radius_m = m_.foot_radius_m[leg];
      foothold_[leg] = m_.planner.Plan(q, *m_.terrain);
    }
  }

  // The reference along the horizon: the command integrated, the height
  // command above the terrain under the footprint, a level trunk; and each
  // stage's contacts.
  void FillReferenceAndContacts(NlpData& d) {
    const int N = m_.shape.num_stages;
    const double dt = m_.shape.dt_s;
    Eigen::Vector2d p_xy = trunk_.x0.segment<2>(StateIndex::kPos);
    double ground_prev = m_.GroundReference(x_.p_W_base_m.head<2>(), trunk_.yaw);
    for (int k = 0; k < N; ++k) {
      const double t_node = (k + 1) * dt;
      const double yaw_k = trunk_.yaw + theta_.omega_z_radps * t_node;
      const Eigen::Vector2d v_xy = theta_.v_x_mps * Eigen::Vector2d(std::cos(yaw_k), std::sin(yaw_k));
      p_xy += v_xy * dt;
      const double ground = m_.GroundReference(p_xy - trunk_.r_com_W.head<2>(), yaw_k);
      State r = State::Zero();
      r.segment<2>(StateIndex::kPos) = p_xy;
      r(StateIndex::kPos + 2) = ground + theta_.body_height_m + m_.p_B_com.z();
      r.segment<2>(StateIndex::kVel) = v_xy;
      r(StateIndex::kVel + 2) = (ground - ground_prev) / dt;
      r(StateIndex::kRpy + 2) = yaw_k;
      r(StateIndex::kOmega + 2) = theta_.omega_z_radps;
      d.x_ref[k] = r;
      ground_prev = ground;
      FillContacts(d, k, k * dt, yaw_k);
    }
  }

  // A leg in the stance it is in now pushes where its foot is; a later
  // stance pushes at its planned foothold.
  void FillContacts(NlpData& d, int k, double t_stage, double yaw_k) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      ContactNode& c = d.contacts[k][leg];
      c.in_stance = m_.gait.InStanceAfter(leg, t_stage);
      const bool current_stance = m_.legs[leg].stance && m_.gait.TimeToLiftoff(leg) > t_stage;
      if (current_stance) {
        const Eigen::Vector3d& p = legs_.p_W_foot[leg];
        c.n_W = m_.terrain->NormalAt(p.x(), p.y());
        c.p_W_foot = p - m_.foot_radius_m[leg] * c.n_W;
      } else {
        c.n_W = foothold_[leg].n_W;
        c.p_W_foot = foothold_[leg].p_W_ground_m;
      }
      c.t1_W = TangentAlong(c.n_W, yaw_k);
    }
  }

  // The NMPC, at its own rate.
  void Solve() {
    NlpData& d = m_.data;
    const int N = m_.shape.num_stages;
    d.x0 = trunk_.x0;
    d.x_ref.resize(N);
    d.contacts.resize(N);
    d.friction_coefficient = m_.mu;
    d.max_normal_force_N =
        params_.max_normal_force_factor * m_.model_mass_kg * solver_.nlp().params().gravity_W_mps2.norm();
    FillReferenceAndContacts(d);
    const double elapsed = m_.last_solve_tick < 0 ? 0.0 : (m_.tick - m_.last_solve_tick) * m_.dt_sim_s;
    const SolveOutcome out = solver_.Solve(d, elapsed);
    m_.last_solve_tick = m_.tick;
    SolveRecord rec = out;  // the recorded part of the outcome
    rec.t_s = x_.t_s;
    m_.records.push_back(rec);
    if (observer_) observer_(d, out);
  }

  // Planned forces for stance legs, the swing spline for the others.
  Eigen::VectorXd LegTorques() {
    const int N = m_.shape.num_stages;
    const int stage =
        std::clamp(static_cast<int>((m_.tick - m_.last_solve_tick) * m_.dt_sim_s / m_.shape.dt_s + 1e-9), 0, N - 1);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(m_.robot->num_joints());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      snapshot_.stance[leg] = m_.legs[leg].stance;
      snapshot_.foothold_W[leg] = foothold_[leg].p_W_foot_m;
      const Eigen::Vector3d tau_leg = m_.legs[leg].stance ? StanceLegTorque(leg, stage, N) : SwingLegTorque(leg);
      for (int j = 0; j < 3; ++j) tau(m_.joint_index[leg][j]) = tau_leg(j);
    }
    return tau;
  }

  Eigen::Vector3d StanceLegTorque(int leg, int stage, int N) {
    Eigen::Vector3d f = solver_.PlannedForceW(stage, leg);
    // A leg that touched down since the solve was planned as swing for this
    // stage; the plan's next stage has it in stance.
    if (f.isZero(0.0) && stage + 1 < N) f = solver_.PlannedForceW(stage + 1, leg);
    snapshot_.force_W[leg] = f;
    return StanceTorque(legs_.J_B[leg], trunk_.R_WB, f);
  }

  Eigen::Vector3d SwingLegTorque(int leg) {
    const Eigen::Matrix3d& R_WB = trunk_.R_WB;
    const SwingSample s = SwingTrajectory(m_.legs[leg].p_W_liftoff, foothold_[leg].p_W_foot_m, swing_height_,
                                          swing_s_, m_.gait.SwingProgress(leg));
    // The spline is in the world; the leg tracks it relative to the trunk.
    const Eigen::Vector3d r_W = s.p_m - x_.p_W_base_m;
    const Eigen::Vector3d p_des_B = R_WB.transpose() * r_W;
    const Eigen::Vector3d v_des_B = R_WB.transpose() * (s.v_mps - x_.v_W_base_mps - x_.w_W_base_radps.cross(r_W));
    const Eigen::Vector3d a_des_B = R_WB.transpose() * s.a_mps2;
    snapshot_.swing_target_W[leg] = s.p_m;
    snapshot_.force_W[leg].setZero();
    return SwingTorque(legs_.J_B[leg], legs_.p_B_foot[leg], legs_.J_B[leg] * legs_.qd[leg], p_des_B, v_des_B,
                       a_des_B, params_.swing);
  }

  NmpcController::Impl& m_;
  const NmpcParams& params_;
  NmpcSolver& solver_;
  ControllerSnapshot& snapshot_;
  const std::function<void(const NlpData&, const SolveOutcome&)>& observer_;
  const RobotState& x_;
  const StrategyAction& theta_;
  double swing_height_ = 0.0, swing_s_ = 0.0;
  TrunkEstimate trunk_;
  LegsNow legs_;
  std::array<Foothold, kNumLegs> foothold_;
};

}  // namespace

JointTorques NmpcController::DoControl(const RobotState& x, const StrategyAction& theta) {
  TRACER_CHECK_MSG(impl_->robot != nullptr && solver_ != nullptr, "nmpc: Control before Configure and Reset");
  return ControlTick(*impl_, params_, *solver_, snapshot_, observer_, x, theta).Run();
}

std::vector<SolveRecord> NmpcController::DoTakeSolveRecords() {
  std::vector<SolveRecord> out;
  out.swap(impl_->records);
  return out;
}

}  // namespace tracer::nmpc

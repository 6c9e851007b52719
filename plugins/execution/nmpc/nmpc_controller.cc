#include "plugins/execution/nmpc/nmpc_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Geometry>

#include "core/common/check.h"
#include "core/common/constants.h"
#include "core/common/error.h"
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


struct LegMemory {
  bool stance = true;
  double stance_time_s = 0.0;                              ///< since the last touchdown
  Eigen::Vector3d p_W_liftoff = Eigen::Vector3d::Zero();  ///< foot centre at the last lift-off
  Eigen::Vector2d search_offset = Eigen::Vector2d::Zero(); ///< foothold search's move off the nominal
  SwingShape swing;                                        ///< this swing's apex and lift fraction
};

struct NmpcController::Impl {
  // Run (Configure).
  const RobotModel* robot = nullptr;
  double dt_sim_s = kDefaultDtSim_s;
  Eigen::Vector3d p_B_com = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector2d, kNumLegs> hip_xy_B;
  double footprint_half_length_m = 0.2, footprint_half_width_m = 0.1;  ///< of the nominal feet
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
  GaitScheduler gait;
  FootholdPlanner planner;
  SlipEstimator slip;
  std::array<LegMemory, kNumLegs> legs;
  long tick = 0;
  long last_solve_tick = -1;
  double yaw_unwrapped = 0.0;
  NlpData data;
  std::vector<SolveRecord> records;

  // The ground plane under the trunk and its nominal footprint: the
  // "terrain under the trunk" of the height command without its bumps, and
  // its incline for the pitch reference.
  TerrainPlane GroundPlane(const Eigen::Vector2d& p_xy, double yaw) const {
    return FitTerrainPlane(*terrain, p_xy, yaw, footprint_half_length_m, footprint_half_width_m);
  }
};

NmpcController::NmpcController() : impl_(std::make_unique<Impl>()) {}
NmpcController::~NmpcController() = default;

void NmpcController::DoVisitParams(ParamVisitor& v) { VisitNmpcParams(v, params_); }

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
  m.footprint_half_length_m = m.footprint_half_width_m = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.footprint_half_length_m = std::max(m.footprint_half_length_m, std::abs(m.hip_xy_B[leg].x()));
    m.footprint_half_width_m = std::max(m.footprint_half_width_m, std::abs(m.hip_xy_B[leg].y()));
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
  m.slip = SlipEstimator(p.slip);
  solver_.reset();  // rebuilt at Reset with this run's settings
}

void NmpcController::DoReset(const EpisodeSetup& episode) {
  Impl& m = *impl_;
  TRACER_CHECK_MSG(m.robot != nullptr, "nmpc: Reset before Configure");
  m.terrain = episode.terrain != nullptr ? episode.terrain : &m.flat;
  const double payload = params_.use_context_payload ? episode.context.payload_kg : 0.0;
  const SrbParams srb = SrbParamsFor(*m.robot, payload);
  // Friction: never plan with more than a safe fraction of the ground's.
  m.slip.Reset(std::min(params_.friction_coefficient, params_.friction_safety * episode.context.friction));

  if (!solver_ || std::abs(srb.mass_kg - m.model_mass_kg) > 1e-9) {
    solver_ = std::make_unique<NmpcSolver>(srb, m.shape, params_.weights, m.solver_options);
    m.model_mass_kg = srb.mass_kg;
  }
  solver_->Reset();
  m.gait = GaitScheduler(m.gait_kind);
  m.gait.Reset(0.0);
  m.legs = {};
  m.tick = 0;
  m.last_solve_tick = -1;
  m.records.clear();
  snapshot_ = ControllerSnapshot{};
}

// ---------------------------------------------------------------------------
// One control tick, step by step.

namespace {

// Adds the time since the previous lap to a TickTiming member (no clock
// reads when timing is off).
class Stopwatch {
 public:
  explicit Stopwatch(TickTiming* t) : timing_(t) {
    if (timing_ != nullptr) last_ = std::chrono::steady_clock::now();
  }
  void Lap(double TickTiming::*phase) {
    if (timing_ == nullptr) return;
    const auto now = std::chrono::steady_clock::now();
    timing_->*phase += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  TickTiming* timing_;
  std::chrono::steady_clock::time_point last_;
};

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
  std::array<bool, kNumLegs> swing_started{};  ///< lifted off at this tick
};

// One control tick: the steps of DoControl in order, each a function.
class ControlTick {
 public:
  ControlTick(NmpcController::Impl& m, const NmpcParams& params, NmpcSolver& solver, ControllerSnapshot& snapshot,
              const std::function<void(const NlpData&, const SolveOutcome&)>& observer, const RobotState& x,
              const StrategyAction& theta, TickTiming* timing)
      : m_(m), params_(params), solver_(solver), snapshot_(snapshot), observer_(observer), x_(x), theta_(theta),
        timing_(timing) {}

  JointTorques Run() {
    Stopwatch clock(timing_);
    AdvanceGait();
    EstimateTrunk();
    ReadLegs();
    EstimateSlip();
    clock.Lap(&TickTiming::state_s);
    PlanFootholds();
    clock.Lap(&TickTiming::footholds_s);
    if (m_.last_solve_tick < 0 || m_.tick - m_.last_solve_tick >= m_.steps_per_solve) Solve();
    clock.Lap(&TickTiming::solve_s);
    Eigen::VectorXd tau = LegTorques();
    snapshot_.srb_state = trunk_.x0;
    ++m_.tick;
    JointTorques u;
    u.tau_Nm = m_.guard.Apply(tau, x_.q_rad, x_.qd_radps);
    clock.Lap(&TickTiming::legs_s);
    if (timing_ != nullptr) ++timing_->ticks;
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
      LegMemory& mem = m_.legs[leg];
      const bool stance = m_.gait.InStance(leg);
      legs_.swing_started[leg] = m_.tick == 0 || (mem.stance && !stance);
      if (legs_.swing_started[leg]) mem.p_W_liftoff = legs_.p_W_foot[leg];
      // Time loaded: in stance and sensed in contact (a planned stance foot
      // still in the air, e.g. above a dip, says nothing about friction).
      const bool loaded = stance && x_.foot_contact[leg];
      mem.stance_time_s = loaded && m_.tick > 0 ? mem.stance_time_s + m_.dt_sim_s : 0.0;
      mem.stance = stance;
    }
  }

  // The friction the next solve plans with: lowered when a stance foot
  // slides under the force it was commanded at the previous tick.
  void EstimateSlip() {
    std::array<StanceFootSample, kNumLegs> feet;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      StanceFootSample& f = feet[leg];
      f.stance = m_.legs[leg].stance && x_.foot_contact[leg];
      f.time_in_stance_s = m_.legs[leg].stance_time_s;
      f.p_W_foot_m = legs_.p_W_foot[leg];
      f.f_W_cmd_N = snapshot_.force_W[leg];
      const Eigen::Vector3d& p = legs_.p_W_foot[leg];
      f.n_W = m_.terrain->NormalAt(p.x(), p.y());
    }
    m_.slip.Update(m_.tick == 0 ? 0.0 : m_.dt_sim_s, feet);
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
      // Off edges and steep cells; a swing past freeze_progress keeps its
      // offset, so the target does not jump across an edge before landing.
      LegMemory& mem = m_.legs[leg];
      const Eigen::Vector2d nominal = m_.planner.PlanXY(q);
      const bool frozen = !mem.stance && m_.gait.SwingProgress(leg) > params_.search_freeze_progress;
      if (!frozen) mem.search_offset = SearchFoothold(*m_.terrain, nominal, params_.foothold_search) - nominal;
      foothold_[leg] = ProjectFoothold(nominal + mem.search_offset, *m_.terrain, q.foot_radius_m);
    }
  }

  // The reference along the horizon: the command integrated, the height
  // command above the terrain under the footprint, a level trunk; and each
  // stage's contacts.
  void FillReferenceAndContacts(NlpData& d) {
    const int N = m_.shape.num_stages;
    const double dt = m_.shape.dt_s;
    Eigen::Vector2d p_xy = trunk_.x0.segment<2>(StateIndex::kPos);
    double ground_prev = m_.GroundPlane(x_.p_W_base_m.head<2>(), trunk_.yaw).height_m;
    for (int k = 0; k < N; ++k) {
      const double t_node = (k + 1) * dt;
      const double yaw_k = trunk_.yaw + theta_.omega_z_radps * t_node;
      const Eigen::Vector2d v_xy = theta_.v_x_mps * Eigen::Vector2d(std::cos(yaw_k), std::sin(yaw_k));
      p_xy += v_xy * dt;
      const TerrainPlane plane = m_.GroundPlane(p_xy - trunk_.r_com_W.head<2>(), yaw_k);
      const double ground = plane.height_m;
      State r = State::Zero();
      r.segment<2>(StateIndex::kPos) = p_xy;
      r(StateIndex::kPos + 2) = ground + theta_.body_height_m + m_.p_B_com.z();
      r.segment<2>(StateIndex::kVel) = v_xy;
      r(StateIndex::kVel + 2) = (ground - ground_prev) / dt;
      r(StateIndex::kRpy + 1) =
          PitchAlongPlane_rad(plane, yaw_k, params_.trunk_pitch_gain, params_.max_trunk_pitch_rad);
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
    // The ground's friction is a cone; the NLP's pyramid bounds each of its
    // two tangents by its μ, so its diagonal reaches √2 μ. Inscribed in the
    // cone (μ/√2) no planned force asks more of the ground than μ.
    const double mu_cone = m_.slip.friction();  // the context's μ while no foot has slid (or slip is off)
    d.friction_coefficient = params_.inscribed_pyramid ? mu_cone / std::sqrt(2.0) : mu_cone;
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
    // Clear the ground along the path: the lift fraction is chosen at
    // lift-off; the apex only rises during a swing (a falling one would
    // drop the foot onto what it is stepping over).
    LegMemory& mem = m_.legs[leg];
    const SwingShape need = PlanSwingShape(*m_.terrain, mem.p_W_liftoff, foothold_[leg].p_W_foot_m, swing_height_,
                                           m_.foot_radius_m[leg], params_.swing_clearance);
    if (legs_.swing_started[leg]) mem.swing = need;
    mem.swing.apex_m = std::max({mem.swing.apex_m, need.apex_m, swing_height_});
    const SwingSample s = SwingTrajectory(mem.p_W_liftoff, foothold_[leg].p_W_foot_m, mem.swing.apex_m, swing_s_,
                                          m_.gait.SwingProgress(leg), mem.swing.lift_fraction);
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
  TickTiming* timing_;
  double swing_height_ = 0.0, swing_s_ = 0.0;
  TrunkEstimate trunk_;
  LegsNow legs_;
  std::array<Foothold, kNumLegs> foothold_;
};

}  // namespace

JointTorques NmpcController::DoControl(const RobotState& x, const StrategyAction& theta) {
  TRACER_CHECK_MSG(impl_->robot != nullptr && solver_ != nullptr, "nmpc: Control before Configure and Reset");
  return ControlTick(*impl_, params_, *solver_, snapshot_, observer_, x, theta, timing_enabled_ ? &timing_ : nullptr)
      .Run();
}

std::vector<SolveRecord> NmpcController::DoTakeSolveRecords() {
  std::vector<SolveRecord> out;
  out.swap(impl_->records);
  return out;
}

}  // namespace tracer::nmpc

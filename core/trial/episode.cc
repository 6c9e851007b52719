#include "core/trial/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/common/check.h"
#include "core/model/portable_random.h"
#include "core/model/rotation.h"
#include "core/sim/world.h"

namespace tracer {

void TaskSpec::VisitParams(ParamVisitor& v) {
  v.Visit({"goal_distance_m", "m", "distance of the point goal from the start pose", 0.1, 100.0}, goal_distance_m);
  v.Visit({"goal_bearing_rad", "rad", "bearing of the goal from the start heading", -3.15, 3.15}, goal_bearing_rad);
  v.Visit({"success_radius_m", "m", "goal reached when the base is closer than this", 0.01, 10.0}, success_radius_m);
  v.Visit({"timeout_s", "s", "episode time limit", 0.2, 3600.0}, timeout_s);
}

void TimingSpec::VisitParams(ParamVisitor& v) {
  v.Visit({"dt_sim_s", "s", "physics step (keep <= 0.002 s: larger steps collapse the robot)", 1e-4, 0.005}, dt_sim_s);
  v.Visit({"dt_decision_s", "s", "Strategy decision interval (paper: 0.2 s)", 0.01, 5.0}, dt_decision_s);
}

namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t Fnv1a(const std::string& s, std::uint64_t h) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

Observation Observe(const World& world, const RobotState& x, const Eigen::Vector2d& goal_W,
                    const StrategyAction& previous) {
  Observation o;
  o.t_s = x.t_s;
  const Eigen::Vector3d rpy = world.RollPitchYaw();
  o.roll_rad = rpy.x();
  o.pitch_rad = rpy.y();
  const double yaw = rpy.z();
  const Eigen::Rotation2Dd R_WY(yaw);  // yaw-aligned frame Y
  const Eigen::Vector2d p = x.p_W_base_m.head<2>();
  o.goal_B_m = R_WY.inverse() * (goal_W - p);
  o.goal_distance_m = (goal_W - p).norm();
  const Eigen::Matrix3d R_BW = x.q_WB.toRotationMatrix().transpose();
  o.v_B_mps = R_BW * x.v_W_base_mps;
  o.w_B_radps = R_BW * x.w_W_base_radps;
  const TerrainMap& terrain = world.terrain();
  const double h0 = terrain.HeightAt(p.x(), p.y());
  o.base_height_m = x.p_W_base_m.z() - h0;
  o.height_scan_m.reserve(kScanX_m.size() * kScanY_m.size());
  for (double sy : kScanY_m)
    for (double sx : kScanX_m) {
      const Eigen::Vector2d q = p + R_WY * Eigen::Vector2d(sx, sy);
      o.height_scan_m.push_back(terrain.HeightAt(q.x(), q.y()) - h0);
    }
  o.previous_action = previous;
  return o;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Names the code running now; mirrored into a slot (shared memory in a
// worker process) so that a crash can be attributed to a layer.
class Stage {
 public:
  explicit Stage(char* slot) : slot_(slot) { *this = "setup"; }
  Stage& operator=(const char* n) {
    name_ = n;
    if (slot_ != nullptr) {
      std::strncpy(slot_, n, kStageSlotSize - 1);
      slot_[kStageSlotSize - 1] = '\0';
    }
    return *this;
  }
  const char* name() const { return name_; }

 private:
  const char* name_ = "setup";
  char* slot_ = nullptr;
};

// The physics settings of an episode: the time step, and the repeat's
// state-estimate noise when its perturbation has any.
WorldOptions WorldOptionsOf(const EpisodeInputs& in) {
  WorldOptions o;
  o.dt_s = in.timing.dt_sim_s;
  const StateNoiseSpread& n = in.perturbation.state_noise;
  if (n.Any()) {
    o.state_noise = {.enabled = true, .seed = in.perturbation.noise_seed, .position_m = n.position_m,
                     .orientation_rad = n.orientation_rad, .linear_velocity_mps = n.linear_velocity_mps,
                     .angular_velocity_radps = n.angular_velocity_radps, .joint_position_rad = n.joint_position_rad,
                     .joint_velocity_radps = n.joint_velocity_radps};
  }
  return o;
}

// The decision loop of one episode. Run() throws what a layer throws; the
// caller turns it into a failed record.
class EpisodeLoop {
 public:
  EpisodeLoop(const EpisodeInputs& in, const EpisodeLayers& layers, EpisodeRecord& rec, Stage& stage)
      : in_(in), layers_(layers), rec_(rec), stage_(stage), world_(*in.robot, in.context, WorldOptionsOf(in)) {}

  void Run() {
    const PerturbationDraw& p = in_.perturbation;
    world_.Reset(Eigen::Vector3d(p.start_xy_m.x(), p.start_xy_m.y(), 0.0), p.start_yaw_rad, in_.robot->home_q_rad());
    if (in_.observer != nullptr) in_.observer->OnPhysicsStep(world_);
    const EpisodeSetup setup = MakeSetup();
    ResetLayers(setup);
    stage_ = "objective layer";
    const Conditioning beta = layers_.objective->Select(task_, in_.preference, setup.context);
    history_length_ = static_cast<std::size_t>(std::max(0, layers_.interaction->HistoryLength()));
    for (int step = 0; !ended_; ++step) {
      if (OverBudget()) break;
      Decide(step, beta);
      if (!rec_.done()) break;  // failed inside the physics loop
    }
    Summarise();
  }

 private:
  EpisodeSetup MakeSetup() {
    // The goal lies at the task's distance and bearing from the nominal
    // start, the origin: a perturbed start moves the robot, not the goal.
    task_.p_W_goal_m = in_.task.goal_distance_m * Eigen::Vector2d(std::cos(in_.task.goal_bearing_rad),
                                                                  std::sin(in_.task.goal_bearing_rad));
    task_.success_radius_m = in_.task.success_radius_m;
    task_.timeout_s = in_.task.timeout_s;
    EpisodeSetup setup;
    setup.terrain = &world_.terrain();
    setup.context = in_.context.Features();
    setup.task = task_;
    setup.seed = in_.seed;
    return setup;
  }

  void ResetLayers(const EpisodeSetup& setup) {
    stage_ = "objective layer";
    layers_.objective->Reset(setup);
    stage_ = "interaction layer";
    layers_.interaction->Reset(setup);
    stage_ = "strategy layer";
    layers_.strategy->Reset(setup);
    stage_ = "execution layer";
    layers_.execution->Reset(setup);
  }

  bool OverBudget() {
    if (std::chrono::duration<double>(Clock::now() - wall_start_).count() <= in_.wall_budget_s) return false;
    rec_.Fail(EpisodeStatus::kTimeout, "wall-clock budget of " + std::to_string(in_.wall_budget_s) +
                                           " s exceeded at t = " + std::to_string(world_.time_s()) + " s");
    return true;
  }

  // One decision interval: observe, infer z, act, simulate, record.
  void Decide(int step, const Conditioning& beta) {
    const RobotState x_start = world_.State();
    const Observation o = Observe(world_, x_start, task_.p_W_goal_m, previous_);
    const double t_start = world_.time_s();
    history_.observations.push_back(o);
    if (history_.observations.size() > history_length_ + 1) history_.observations.erase(history_.observations.begin());
    stage_ = "interaction layer";
    const InteractionLatent z = layers_.interaction->Infer(history_);
    stage_ = "strategy layer";
    const StrategyAction theta = layers_.strategy->Act(o, task_, beta, z);
    stage_ = "interaction layer";
    const std::optional<ResponsePrediction> prediction = layers_.interaction->Predict(z, o, theta);

    DecisionMeter meter(in_.metrics);
    ResponseMeter response_meter;
    const double aux_event = SimulateInterval(theta, meter, response_meter);
    if (!rec_.done()) return;
    const Response response = response_meter.Finish(world_.time_s() - t_start);
    RecordDecision(step, t_start, o.goal_distance_m, beta, theta, meter, aux_event);
    DecisionRecord& d = rec_.decisions.back();
    d.response = response;
    d.prediction = prediction;
    if (prediction) d.response_error = ResponseError(*prediction, response);
    d.z = z.z;
    d.observation = o;
    for (Layer* layer : std::initializer_list<Layer*>{layers_.objective, layers_.interaction, layers_.strategy,
                                                      layers_.execution})
      for (LayerSignal& s : layer->TakeSignals()) d.signals.push_back({ToString(layer->kind()), std::move(s.name), s.value});
    stage_ = "execution layer";
    for (SolveRecord& s : layers_.execution->TakeSolveRecords()) rec_.solves.push_back(s);
    history_.actions.push_back(theta);
    history_.responses.push_back(response);
    if (history_.actions.size() > history_length_) {
      history_.actions.erase(history_.actions.begin());
      history_.responses.erase(history_.responses.begin());
    }
    previous_ = theta;
  }

  // The physics steps of one decision interval, Execution at every step.
  // Returns the β-independent event cost (fall, goal, timeout) and sets ended_.
  double SimulateInterval(const StrategyAction& theta, DecisionMeter& meter, ResponseMeter& response_meter) {
    const int steps = static_cast<int>(std::lround(in_.timing.dt_decision_s / in_.timing.dt_sim_s));
    double aux_event = 0.0;
    for (int k = 0; k < steps && !ended_; ++k) {
      const RobotState x = world_.State();
      stage_ = "execution layer";
      const JointTorques u = layers_.execution->Control(x, theta);
      stage_ = "simulation";
      world_.Step(u);
      if (in_.observer != nullptr) in_.observer->OnPhysicsStep(world_);
      if (SimulationFault()) return aux_event;
      const StepState now = CurrentStep();
      Meter(now, meter, response_meter);
      aux_event += CheckEnd(now);
    }
    return aux_event;
  }

  // A non-finite or blown-up state ends the episode as failed. Checked
  // before the fall test: a blown-up simulation usually also "falls", and
  // must not be recorded as an ordinary fall.
  bool SimulationFault() {
    std::string why;
    if (!world_.state_finite()) why = "simulation: non-finite state (" + world_.non_finite_reason() + ")";
    else if (const std::string v = PhysicsViolation(world_); !v.empty())
      why = "simulation: " + v + " at t = " + Format(world_.time_s()) + " s";
    if (why.empty()) return false;
    rec_.Fail(EpisodeStatus::kFailed, why);
    ended_ = true;
    return true;
  }

  // The state after a physics step, read once and shared by the metering
  // and the end test.
  struct StepState {
    RobotState x;
    Eigen::Vector3d rpy;
    double ground_m = 0.0;  ///< terrain height under the trunk origin
  };
  StepState CurrentStep() const {
    StepState s{world_.TrueState(), world_.RollPitchYaw(), 0.0};
    s.ground_m = world_.terrain().HeightAt(s.x.p_W_base_m.x(), s.x.p_W_base_m.y());
    return s;
  }

  void Meter(const StepState& now, DecisionMeter& meter, ResponseMeter& response_meter) {
    const StepMeter& m = world_.LastStep();
    response_meter.AddStep(SampleResponse(now, m.abs_work_J));
    std::array<double, 4> slip{};
    std::array<bool, 4> established{};
    for (int f = 0; f < 4; ++f) {
      slip[f] = world_.Feet()[f].slip_speed_mps;
      established[f] = world_.Feet()[f].established;
    }
    const bool clipped = m.n_torque_clipped > 0;
    meter.AddStep(m.abs_work_J, slip, established, clipped);
    for (int f = 0; f < 4; ++f) slip_m_ += established[f] ? slip[f] * in_.timing.dt_sim_s : 0.0;
    total_clipped_steps_ += clipped ? 1 : 0;
    const Eigen::Vector3d& rpy = now.rpy;
    roll_series_.push_back(rpy.x());
    pitch_series_.push_back(rpy.y());
    // Tilt from level: the angle between trunk z and world z; for roll-pitch-yaw
    // angles, cos(tilt) = R_WB(2,2) = cos(roll) cos(pitch).
    tilt_series_.push_back(std::acos(std::clamp(std::cos(rpy.x()) * std::cos(rpy.y()), -1.0, 1.0)));
  }

  // What r_t sees of the step just taken (the simulator's true state).
  ResponseSample SampleResponse(const StepState& now, double abs_work_J) const {
    const TerrainMap& terrain = world_.terrain();
    const RobotState& x = now.x;
    ResponseSample s;
    const double yaw = now.rpy.z();
    s.v_forward_mps = x.v_W_base_mps.x() * std::cos(yaw) + x.v_W_base_mps.y() * std::sin(yaw);
    s.yaw_rate_radps = x.w_W_base_radps.z();
    s.height_m = x.p_W_base_m.z() - now.ground_m;
    s.abs_work_J = abs_work_J;
    for (int f = 0; f < 4; ++f) {
      const FootSensing& foot = world_.Feet()[f];
      s.stance[f] = foot.established;
      s.slip_mps[f] = foot.slip_speed_mps;
      const Eigen::Vector3d& p = foot.p_W_foot_m;
      s.sinkage_m[f] = std::max(0.0, terrain.HeightAt(p.x(), p.y()) - (p.z() - in_.robot->foot_radius_m(f)));
    }
    return s;
  }

  // Fall, goal or task timeout after a physics step: sets ended_ and the
  // outcome, returns the event's cost (the goal bonus is negative).
  double CheckEnd(const StepState& now) {
    EpisodeResult& J = rec_.result;
    const MetricConstants& k = in_.metrics;
    const RobotState& xt = now.x;
    const Eigen::Vector3d& rpy = now.rpy;
    const double ground = now.ground_m;
    const double fall_height_m = k.fall_height_fraction * in_.robot->nominal_standing_height_m();
    const bool fell = xt.p_W_base_m.z() - ground < fall_height_m || std::abs(rpy.x()) > k.fall_tilt_rad ||
                      std::abs(rpy.y()) > k.fall_tilt_rad || world_.body_contacts().trunk;
    const double d = (task_.p_W_goal_m - xt.p_W_base_m.head<2>()).norm();
    if (fell) {
      J.outcome = EpisodeOutcome::kFall;
      ended_ = true;
      return k.fall_penalty;
    }
    if (d < task_.success_radius_m) {
      J.outcome = EpisodeOutcome::kGoal;
      J.success = true;
      ended_ = true;
      return -k.goal_bonus;
    }
    if (world_.time_s() >= task_.timeout_s - 1e-9) {
      J.outcome = EpisodeOutcome::kTimeout;
      ended_ = true;
      return k.timeout_penalty;
    }
    return 0.0;
  }

  void RecordDecision(int step, double t_start, double d_prev, const Conditioning& beta, const StrategyAction& theta,
                      const DecisionMeter& meter, double aux_event) {
    const RobotState x_end = world_.TrueState();
    const Eigen::Vector3d rpy = world_.RollPitchYaw();
    DecisionRecord d;
    d.step = step;
    d.t_s = t_start;
    d.beta = beta.weights();
    d.theta = theta;
    d.base_x_m = x_end.p_W_base_m.x();
    d.base_y_m = x_end.p_W_base_m.y();
    d.base_yaw_rad = RollPitchYaw(x_end.q_WB).z();
    d.roll_rad = rpy.x();
    d.pitch_rad = rpy.y();
    d.goal_distance_m = (task_.p_W_goal_m - x_end.p_W_base_m.head<2>()).norm();
    d.costs = meter.Finish(d_prev, d.goal_distance_m, world_.time_s() - t_start, in_.timing.dt_decision_s, rpy.x(),
                           rpy.y(), aux_event, beta);
    energy_J_ += meter.abs_work_J();
    rec_.decisions.push_back(d);
  }

  void Summarise() {
    EpisodeResult& J = rec_.result;
    J.completion_time_s = world_.time_s();
    J.roll_rms_rad = Rms(roll_series_);
    J.pitch_rms_rad = Rms(pitch_series_);
    J.energy_J = energy_J_;
    J.attitude_rms_rad = Rms(tilt_series_);
    J.slip_m = slip_m_;
    rec_.metrics.push_back({"torque_clipped_steps", static_cast<double>(total_clipped_steps_), "1"});
    rec_.metrics.push_back({"physics_steps", static_cast<double>(world_.step_count()), "1"});
  }

  const EpisodeInputs& in_;
  const EpisodeLayers& layers_;
  EpisodeRecord& rec_;
  Stage& stage_;
  const Clock::time_point wall_start_ = Clock::now();
  World world_;
  Task task_;
  std::size_t history_length_ = 0;
  InteractionHistory history_;
  StrategyAction previous_;  // Θ_{-1}: the default action (standing command, v_x = 0)
  std::vector<double> roll_series_, pitch_series_, tilt_series_;
  double slip_m_ = 0.0;
  double energy_J_ = 0.0;
  int total_clipped_steps_ = 0;
  bool ended_ = false;
};

// Solver figures of the episode, from its solve records.
void SummariseSolves(EpisodeRecord& rec) {
  EpisodeResult& J = rec.result;
  J.n_decisions = static_cast<int>(rec.decisions.size());
  std::vector<double> times;
  for (const SolveRecord& s : rec.solves) {
    times.push_back(s.solve_time_ms);
    if (!s.converged) ++J.n_solve_failures;
  }
  J.n_solves = static_cast<int>(rec.solves.size());
  J.solve_time_median_ms = Median(times);
}

}  // namespace

double SpherePenetration_m(const TerrainMap& terrain, const Eigen::Vector3d& c, double radius_m, double search_m) {
  constexpr double kSample_m = 0.005;
  const int n = static_cast<int>(std::ceil(search_m / kSample_m));
  double nearest_sq = std::numeric_limits<double>::infinity();
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double x = c.x() + i * kSample_m, y = c.y() + j * kSample_m;
      if (!terrain.Contains(x, y)) continue;
      const Eigen::Vector3d q(x, y, terrain.HeightAt(x, y));
      nearest_sq = std::min(nearest_sq, (q - c).squaredNorm());
    }
  const bool below = terrain.Contains(c.x(), c.y()) && c.z() < terrain.HeightAt(c.x(), c.y());
  if (nearest_sq > search_m * search_m) {
    // Nothing within the search radius: not touching, or buried deeper than
    // we looked; then the height gap under the centre is the figure we have
    // (an upper bound of the distance).
    return below ? radius_m + terrain.HeightAt(c.x(), c.y()) - c.z() : 0.0;
  }
  const double distance = std::sqrt(nearest_sq);
  return std::max(0.0, radius_m + (below ? distance : -distance));
}

std::string PhysicsViolation(const World& world, const PhysicsBounds& b) {
  const RobotState x = world.TrueState();
  const RobotModel& model = world.model();
  const double v = x.v_W_base_mps.norm();
  if (v > b.max_base_speed_mps)
    return "exploding velocity: trunk at " + Format(v) + " m/s, bound " + Format(b.max_base_speed_mps) + " m/s";
  const double w = x.w_W_base_radps.norm();
  if (w > b.max_base_rate_radps)
    return "exploding velocity: trunk turning at " + Format(w) + " rad/s, bound " + Format(b.max_base_rate_radps) +
           " rad/s";
  const Eigen::VectorXd limits = model.velocity_limits_radps();
  for (int j = 0; j < static_cast<int>(x.qd_radps.size()); ++j) {
    const double bound = std::max(b.min_joint_speed_radps, b.joint_speed_factor * limits[j]);
    if (std::abs(x.qd_radps[j]) > bound)
      return "exploding velocity: joint " + std::to_string(j) + " (" + model.joints()[j].name + ") at " +
             Format(std::abs(x.qd_radps[j])) + " rad/s, bound " + Format(bound) + " rad/s";
  }
  const TerrainMap& terrain = world.terrain();
  const double mass_kg = model.total_mass_kg() + world.context().payload_kg;
  for (int leg = 0; leg < 4; ++leg) {
    const Eigen::Vector3d& p = world.Feet()[leg].p_W_foot_m;
    if (!terrain.Contains(p.x(), p.y())) continue;
    // Compliant ground sinks under load by design: the bound grows by the
    // ground's expected static sinkage there (zero on rigid ground).
    const double bound = b.max_penetration_m + std::min(b.max_ground_sinkage_m,
                                                        world.context().StaticSinkageBoundAt_m(p.x(), p.y(), mass_kg));
    const double radius_m = model.foot_radius_m(leg);
    double depth = terrain.HeightAt(p.x(), p.y()) - (p.z() - radius_m);
    // The height gap under the centre overstates penetration beside a steep
    // face (a riser, a block's side); only then measure it properly.
    if (depth > bound) depth = SpherePenetration_m(terrain, p, radius_m, radius_m + 2.0 * bound);
    if (depth > bound)
      return "interpenetration: foot " + model.leg(leg).name + " " + Format(depth) +
             " m into the terrain, bound " + Format(bound) + " m";
  }
  const Eigen::Vector3d& p = x.p_W_base_m;
  if (terrain.Contains(p.x(), p.y())) {
    const double bound =
        b.max_penetration_m + std::min(b.max_ground_sinkage_m, world.context().MaxStaticSinkageBound_m(mass_kg));
    const double depth = terrain.HeightAt(p.x(), p.y()) - p.z();
    if (depth > bound)
      return "interpenetration: trunk origin " + Format(depth) + " m below the terrain surface, bound " +
             Format(bound) + " m";
  }
  return {};
}

std::int64_t EpisodeSeed(std::int64_t experiment_seed, const std::string& condition, const std::string& context,
                         int repeat) {
  std::uint64_t h = SplitMix64::Mix(static_cast<std::uint64_t>(experiment_seed));
  h = Fnv1a(condition, h ^ 0xcbf29ce484222325ULL);
  h = SplitMix64::Mix(h);
  h = Fnv1a(context, h);
  h = SplitMix64::Mix(h ^ static_cast<std::uint64_t>(repeat));
  return static_cast<std::int64_t>(h >> 1);
}

EpisodeRecord RunEpisode(const EpisodeInputs& in, const EpisodeLayers& layers) {
  const auto wall_start = Clock::now();
  EpisodeRecord rec;
  rec.seed = static_cast<std::int64_t>(in.seed);
  Stage stage(in.stage_slot);
  try {
    EpisodeLoop(in, layers, rec, stage).Run();
  } catch (const std::exception& e) {
    rec.Fail(EpisodeStatus::kFailed, std::string(stage.name()) + ": " + e.what());
  }
  SummariseSolves(rec);
  rec.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return rec;
}

}  // namespace tracer

#include "core/experiment/episode.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/common/check.h"
#include "core/model/rotation.h"
#include "core/sim/world.h"

namespace tracer {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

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

}  // namespace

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
  for (int leg = 0; leg < 4; ++leg) {
    const Eigen::Vector3d& p = world.Feet()[leg].p_W_foot_m;
    if (!terrain.Contains(p.x(), p.y())) continue;
    const double depth = terrain.HeightAt(p.x(), p.y()) - (p.z() - model.foot_radius_m(leg));
    if (depth > b.max_penetration_m)
      return "interpenetration: foot " + model.leg(leg).name + " " + Format(depth) +
             " m below the terrain surface, bound " + Format(b.max_penetration_m) + " m";
  }
  const Eigen::Vector3d& p = x.p_W_base_m;
  if (terrain.Contains(p.x(), p.y())) {
    const double depth = terrain.HeightAt(p.x(), p.y()) - p.z();
    if (depth > b.max_penetration_m)
      return "interpenetration: trunk origin " + Format(depth) + " m below the terrain surface, bound " +
             Format(b.max_penetration_m) + " m";
  }
  return {};
}

std::int64_t EpisodeSeed(std::int64_t experiment_seed, const std::string& condition, const std::string& context,
                         int repeat) {
  std::uint64_t h = SplitMix64(static_cast<std::uint64_t>(experiment_seed));
  h = Fnv1a(condition, h ^ 0xcbf29ce484222325ULL);
  h = SplitMix64(h);
  h = Fnv1a(context, h);
  h = SplitMix64(h ^ static_cast<std::uint64_t>(repeat));
  return static_cast<std::int64_t>(h >> 1);
}

EpisodeRecord RunEpisode(const EpisodeInputs& in, const EpisodeLayers& layers) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  EpisodeRecord rec;
  rec.seed = static_cast<std::int64_t>(in.seed);
  EpisodeResult& J = rec.result;
  // `stage` names the code running now; mirrored into in.stage_slot (shared
  // memory in a worker process) so a crash can be attributed to a layer.
  struct StageName {
    const char* name = "setup";
    char* slot = nullptr;
    StageName& operator=(const char* n) {
      name = n;
      if (slot != nullptr) {
        std::strncpy(slot, n, kStageSlotSize - 1);
        slot[kStageSlotSize - 1] = '\0';
      }
      return *this;
    }
    operator const char*() const { return name; }
  } stage;
  stage.slot = in.stage_slot;
  stage = "setup";

  auto finish_failed = [&](const std::string& why, const std::string& status) {
    J.outcome = EpisodeOutcome::kFailed;
    J.success = false;
    J.failure_reason = why;
    rec.status = status;
  };

  try {
    WorldOptions wopts;
    wopts.dt_s = in.timing.dt_sim_s;
    World world(*in.robot, in.context, wopts);
    world.Reset(Eigen::Vector3d::Zero(), 0.0, in.robot->home_q_rad());

    Task task;
    const RobotState x0 = world.State();
    task.p_W_goal_m = x0.p_W_base_m.head<2>() +
                      in.task.goal_distance_m * Eigen::Vector2d(std::cos(in.task.goal_bearing_rad),
                                                                std::sin(in.task.goal_bearing_rad));
    task.success_radius_m = in.task.success_radius_m;
    task.timeout_s = in.task.timeout_s;

    EpisodeSetup setup;
    setup.terrain = &world.terrain();
    setup.context = in.context.Features();
    setup.task = task;
    setup.seed = in.seed;
    stage = "objective layer";
    layers.objective->Reset(setup);
    stage = "interaction layer";
    layers.interaction->Reset(setup);
    stage = "strategy layer";
    layers.strategy->Reset(setup);
    stage = "execution layer";
    layers.execution->Reset(setup);

    stage = "objective layer";
    const Conditioning beta = layers.objective->Select(task, in.preference, setup.context);

    const int steps_per_decision =
        static_cast<int>(std::lround(in.timing.dt_decision_s / in.timing.dt_sim_s));
    const std::size_t history_length = static_cast<std::size_t>(std::max(0, layers.interaction->HistoryLength()));
    const double fall_height_m = in.metrics.fall_height_fraction * in.robot->nominal_standing_height_m();

    InteractionHistory history;
    StrategyAction previous;  // Θ_{-1}: the default action (standing command)
    previous.v_x_mps = 0.0;
    std::vector<double> roll_series, pitch_series;
    double energy_J = 0.0;
    int total_clipped_steps = 0;
    bool ended = false;

    for (int step = 0; !ended; ++step) {
      if (std::chrono::duration<double>(Clock::now() - wall_start).count() > in.wall_budget_s) {
        finish_failed("wall-clock budget of " + std::to_string(in.wall_budget_s) + " s exceeded at t = " +
                          std::to_string(world.time_s()) + " s",
                      "timeout");
        break;
      }
      const RobotState x_start = world.State();
      const Observation o = Observe(world, x_start, task.p_W_goal_m, previous);
      const double t_start = world.time_s();
      const double d_prev = o.goal_distance_m;

      history.observations.push_back(o);
      if (history.observations.size() > history_length + 1) history.observations.erase(history.observations.begin());
      stage = "interaction layer";
      const InteractionLatent z = layers.interaction->Infer(history);
      stage = "strategy layer";
      const StrategyAction theta = layers.strategy->Act(o, task, beta, z);

      DecisionMeter meter(in.metrics);
      double aux_event = 0.0;
      for (int k = 0; k < steps_per_decision; ++k) {
        const RobotState x = world.State();
        stage = "execution layer";
        const JointTorques u = layers.execution->Control(x, theta);
        stage = "simulation";
        world.Step(u);
        if (!world.state_finite()) {
          finish_failed("simulation: non-finite state (" + world.non_finite_reason() + ")", "failed");
          ended = true;
          break;
        }
        // Checked before the fall test: a blown-up simulation usually also
        // "falls", and must not be recorded as an ordinary fall.
        if (const std::string why = PhysicsViolation(world); !why.empty()) {
          finish_failed("simulation: " + why + " at t = " + Format(world.time_s()) + " s", "failed");
          ended = true;
          break;
        }
        const StepMeter& m = world.LastStep();
        std::array<double, 4> slip{};
        std::array<bool, 4> established{};
        for (int f = 0; f < 4; ++f) {
          slip[f] = world.Feet()[f].slip_speed_mps;
          established[f] = world.Feet()[f].established;
        }
        const bool clipped = m.n_torque_clipped > 0;
        meter.AddStep(m.abs_work_J, slip, established, clipped);
        total_clipped_steps += clipped ? 1 : 0;
        const Eigen::Vector3d rpy = world.RollPitchYaw();
        roll_series.push_back(rpy.x());
        pitch_series.push_back(rpy.y());

        const RobotState xt = world.TrueState();
        const double ground = world.terrain().HeightAt(xt.p_W_base_m.x(), xt.p_W_base_m.y());
        const bool fell = xt.p_W_base_m.z() - ground < fall_height_m || std::abs(rpy.x()) > in.metrics.fall_tilt_rad ||
                          std::abs(rpy.y()) > in.metrics.fall_tilt_rad || world.body_contacts().trunk;
        const double d = (task.p_W_goal_m - xt.p_W_base_m.head<2>()).norm();
        if (fell) {
          J.outcome = EpisodeOutcome::kFall;
          aux_event += in.metrics.fall_penalty;
          ended = true;
        } else if (d < task.success_radius_m) {
          J.outcome = EpisodeOutcome::kGoal;
          J.success = true;
          aux_event -= in.metrics.goal_bonus;
          ended = true;
        } else if (world.time_s() >= task.timeout_s - 1e-9) {
          J.outcome = EpisodeOutcome::kTimeout;
          aux_event += in.metrics.timeout_penalty;
          ended = true;
        }
        if (ended) break;
      }
      if (rec.status != "done") break;  // failed inside the physics loop

      const RobotState x_end = world.TrueState();
      const Eigen::Vector3d rpy = world.RollPitchYaw();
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
      d.goal_distance_m = (task.p_W_goal_m - x_end.p_W_base_m.head<2>()).norm();
      d.costs = meter.Finish(d_prev, d.goal_distance_m, world.time_s() - t_start, in.timing.dt_decision_s, rpy.x(),
                             rpy.y(), aux_event, beta);
      energy_J += meter.abs_work_J();
      rec.decisions.push_back(d);

      stage = "execution layer";
      for (SolveRecord& s : layers.execution->TakeSolveRecords()) rec.solves.push_back(s);
      history.actions.push_back(theta);
      if (history.actions.size() > history_length) history.actions.erase(history.actions.begin());
      previous = theta;
    }

    J.completion_time_s = world.time_s();
    J.roll_rms_rad = Rms(roll_series);
    J.pitch_rms_rad = Rms(pitch_series);
    J.energy_J = energy_J;
    rec.metrics.push_back({"torque_clipped_steps", static_cast<double>(total_clipped_steps), "1"});
    rec.metrics.push_back({"physics_steps", static_cast<double>(world.step_count()), "1"});
  } catch (const std::exception& e) {
    finish_failed(std::string(stage) + ": " + e.what(), "failed");
  }

  J.n_decisions = static_cast<int>(rec.decisions.size());
  std::vector<double> times;
  for (const SolveRecord& s : rec.solves) {
    times.push_back(s.solve_time_ms);
    if (!s.converged) ++J.n_solve_failures;
  }
  J.n_solves = static_cast<int>(rec.solves.size());
  J.solve_time_median_ms = Median(times);
  rec.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return rec;
}

}  // namespace tracer

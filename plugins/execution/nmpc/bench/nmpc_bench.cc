#include "plugins/execution/nmpc/bench/nmpc_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "core/common/check.h"
#include "core/model/rotation.h"
#include "core/sim/world.h"

namespace tracer::nmpc {
namespace {

using Clock = std::chrono::steady_clock;

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  return v[i];
}


}  // namespace

WalkResult RunWalk(const RobotModel& model, const TerrainContext& context, const NmpcParams& params,
                   const WalkOptions& options, std::function<void(const NlpData&, const SolveOutcome&)> on_solve) {
  WorldOptions wopts;
  wopts.dt_s = options.dt_sim_s;
  World world(model, context, wopts);
  world.Reset(Eigen::Vector3d::Zero(), 0.0, model.home_q_rad());

  NmpcController controller;
  controller.params() = params;
  LayerConfig config;
  config.robot = &model;
  config.dt_sim_s = options.dt_sim_s;
  controller.Configure(config);
  EpisodeSetup setup;
  setup.terrain = &world.terrain();
  setup.context = context.Features();
  controller.Reset(setup);
  if (on_solve) controller.SetSolveObserver(std::move(on_solve));

  WalkResult r;
  const Eigen::Vector2d start = world.State().p_W_base_m.head<2>();
  const double fall_height = 0.5 * model.nominal_standing_height_m();
  double sum_vx = 0.0, sum_wz = 0.0, sum_h = 0.0;
  long n_avg = 0;
  const long steps = std::lround(options.duration_s / options.dt_sim_s);
  std::array<bool, 4> was_established{};  // per foot, after the previous step
  const Clock::time_point t0 = Clock::now();
  controller.EnableTiming();
  for (long i = 0; i < steps; ++i) {
    const Clock::time_point t_sense = Clock::now();
    const RobotState x = world.State();
    const Clock::time_point t_control = Clock::now();
    const JointTorques u = controller.Control(x, options.command);
    const Clock::time_point t_physics = Clock::now();
    world.Step(u);
    const Clock::time_point t_meter = Clock::now();
    if (options.on_step) options.on_step(world, controller);
    r.time_sensing_s += std::chrono::duration<double>(t_control - t_sense).count();
    r.time_controller_s += std::chrono::duration<double>(t_physics - t_control).count();
    r.time_physics_s += std::chrono::duration<double>(t_meter - t_physics).count();
    ++r.steps;
    for (std::size_t leg = 0; leg < 4; ++leg) {
      const FootSensing& foot = world.Feet()[leg];
      if (foot.established && !was_established[leg]) r.touchdowns_s[leg].push_back(world.time_s());
      was_established[leg] = foot.established;
      r.contact_steps[leg] += foot.contact ? 1 : 0;
    }
    const RobotState xt = world.TrueState();
    const Eigen::Vector3d rpy = RollPitchYaw(xt.q_WB);
    const double ground = world.terrain().HeightAt(xt.p_W_base_m.x(), xt.p_W_base_m.y());
    const double height = xt.p_W_base_m.z() - ground;
    r.max_abs_roll_rad = std::max(r.max_abs_roll_rad, std::abs(rpy.x()));
    r.max_abs_pitch_rad = std::max(r.max_abs_pitch_rad, std::abs(rpy.y()));
    if (!world.state_finite() || height < fall_height || std::abs(rpy.x()) > 1.0 || std::abs(rpy.y()) > 1.0 ||
        world.body_contacts().trunk) {
      r.fell = true;
      r.fall_reason = !world.state_finite() ? "non-finite state"
                      : height < fall_height ? "trunk too low"
                      : world.body_contacts().trunk ? "trunk touched the ground"
                                                    : "tilted over";
      break;
    }
    if (world.time_s() >= options.settle_s) {
      const double vx = Eigen::Vector2d(std::cos(rpy.z()), std::sin(rpy.z())).dot(xt.v_W_base_mps.head<2>());
      sum_vx += std::abs(vx - options.command.v_x_mps);
      sum_wz += std::abs(xt.w_W_base_radps.z() - options.command.omega_z_radps);
      sum_h += std::abs(height - options.command.body_height_m);
      ++n_avg;
    }
    r.distance_m = (xt.p_W_base_m.head<2>() - start).norm();
    if (options.stop_after_distance_m > 0.0 && r.distance_m >= options.stop_after_distance_m) break;
  }
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.sim_time_s = world.time_s();
  if (n_avg > 0) {
    r.mean_abs_vx_error_mps = sum_vx / n_avg;
    r.mean_abs_wz_error_radps = sum_wz / n_avg;
    r.mean_abs_height_error_m = sum_h / n_avg;
  }
  r.controller_timing = controller.timing();
  r.solves = controller.TakeSolveRecords();
  return r;
}

TerrainContext RoughBenchContext() {
  TerrainContext c;
  c.name = "bench_rough";
  c.terrain.type = "perlin";
  c.terrain.seed = 1;
  return c;
}

NmpcBenchResult RunNmpcBench(const RobotModel& model, const NmpcParams& params, double walk_s, int repeats,
                             const TerrainContext& context) {
  TRACER_CHECK(walk_s > 0.0 && repeats >= 1);
  // 1. Record the problems of a closed-loop walk.
  std::vector<NlpData> problems;
  WalkOptions walk;
  walk.command.v_x_mps = 0.3;
  walk.duration_s = walk_s;
  RunWalk(model, context, params, walk,
          [&](const NlpData& d, const SolveOutcome&) { problems.push_back(d); });
  TRACER_CHECK_MSG(!problems.empty(), "nmpc bench: the walk produced no solves");

  // 2. Replay them through a fresh solver, in order (so warm starts match).
  const SrbParams srb = SrbParamsFor(model, 0.0);
  const NlpShape shape{static_cast<int>(params.horizon_stages), params.stage_dt_s};
  NmpcSolver solver(srb, shape, params.weights, SolverOptionsFor(params));
  const double period_s = 1.0 / params.mpc_rate_hz;
  std::vector<double> times, cpu_times;
  long iterations = 0, converged = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    solver.Reset();
    for (std::size_t i = 0; i < problems.size(); ++i) {
      const double cpu0 = ThreadCpuMs();
      const SolveOutcome out = solver.Solve(problems[i], period_s);
      const double cpu_ms = ThreadCpuMs() - cpu0;
      if (i == 0) continue;  // the cold start is not the steady state being measured
      times.push_back(out.solve_time_ms);
      cpu_times.push_back(cpu_ms);
      iterations += out.iterations;
      converged += out.converged ? 1 : 0;
    }
  }
  NmpcBenchResult r;
  r.solves = static_cast<int>(times.size());
  r.median_ms = Quantile(times, 0.5);
  r.p99_ms = Quantile(times, 0.99);
  r.median_cpu_ms = Quantile(cpu_times, 0.5);
  r.p99_cpu_ms = Quantile(cpu_times, 0.99);
  r.mean_iterations = r.solves > 0 ? static_cast<double>(iterations) / r.solves : 0.0;
  r.converged_fraction = r.solves > 0 ? static_cast<double>(converged) / r.solves : 0.0;
  r.horizon_s = shape.num_stages * shape.dt_s;
  return r;
}

ClosedLoopBenchResult RunClosedLoopBench(const RobotModel& model, const NmpcParams& params, double sim_s,
                                         const TerrainContext& context) {
  WalkOptions walk;
  walk.command.v_x_mps = 0.3;
  walk.duration_s = sim_s;
  const WalkResult w = RunWalk(model, context, params, walk);
  ClosedLoopBenchResult r;
  r.sim_time_s = w.sim_time_s;
  r.fell = w.fell;
  r.realtime_factor = w.wall_time_s > 0.0 ? w.sim_time_s / w.wall_time_s : 0.0;
  r.mpc_hz = w.sim_time_s > 0.0 ? w.solves.size() / w.sim_time_s : 0.0;
  r.wall_time_s = w.wall_time_s;
  r.physics_s = w.time_physics_s;
  r.sensing_s = w.time_sensing_s;
  r.controller = w.controller_timing;
  r.metering_s = std::max(0.0, w.wall_time_s - w.time_physics_s - w.time_sensing_s - w.time_controller_s);
  double solve_ms = 0.0;
  for (const SolveRecord& s : w.solves) solve_ms += s.solve_time_ms;
  r.ipopt_s = 1e-3 * solve_ms;
  return r;
}

}  // namespace tracer::nmpc

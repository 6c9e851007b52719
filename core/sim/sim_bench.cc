#include "core/sim/sim_bench.h"

#include <chrono>

#include "core/common/check.h"

namespace tracer {

SimBenchResult RunStandingBench(const RobotModel& model, const TerrainContext& context, int steps,
                                const WorldOptions& options) {
  TRACER_CHECK_MSG(steps > 0, "RunStandingBench: steps must be > 0, got " << steps);
  World world(model, context, options);
  const Eigen::VectorXd q_home = model.home_q_rad();
  world.Reset(Eigen::Vector3d::Zero(), 0.0, q_home);
  constexpr double kKp = 60.0, kKd = 2.0;
  JointTorques u;
  u.tau_Nm = Eigen::VectorXd::Zero(model.num_joints());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    const RobotState x = world.State();
    u.tau_Nm = kKp * (q_home - x.q_rad) - kKd * x.qd_radps;
    world.Step(u);
  }
  const auto t1 = std::chrono::steady_clock::now();
  SimBenchResult r;
  r.steps = steps;
  r.us_per_step = std::chrono::duration<double, std::micro>(t1 - t0).count() / steps;
  r.realtime_factor = world.dt_s() * 1e6 / r.us_per_step;
  return r;
}

}  // namespace tracer

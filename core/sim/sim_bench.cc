#include "core/sim/sim_bench.h"

#include <chrono>

#include "core/common/check.h"
#include "core/common/error.h"

namespace tracer {

SimBenchResult RunStandingBench(const RobotModel& model, const TerrainContext& context, int steps,
                                const WorldOptions& options) {
  return RunStandingBench(model, context, steps, options, Eigen::Vector2d::Zero());
}

SimBenchResult RunStandingBench(const RobotModel& model, const TerrainContext& context, int steps,
                                const WorldOptions& options, const Eigen::Vector2d& p_W_start_m) {
  TRACER_CHECK_MSG(steps > 0, "RunStandingBench: steps must be > 0, got " << steps);
  World world(model, context, options);
  const Eigen::VectorXd q_home = model.home_q_rad();
  world.Reset(Eigen::Vector3d(p_W_start_m.x(), p_W_start_m.y(), 0.0), 0.0, q_home);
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

std::vector<std::string> BenchContextNames() {
  return {"flat", "perlin", "slope", "stairs", "blocks", "patches", "soft", "payload"};
}

TerrainContext BenchContext(const std::string& name, std::int64_t seed) {
  TerrainContext c;  // the default rough Perlin context
  c.name = "bench_" + name;
  c.terrain.seed = seed;
  if (name == "perlin") return c;
  if (name == "flat") {
    c.terrain.type = "flat";
    return c;
  }
  if (name == "slope" || name == "stairs" || name == "blocks") {
    c.terrain.type = name;
    c.terrain.roughness_m = 0.005;
    if (name == "slope") c.terrain.slope_rad = 0.2;
    if (name == "stairs") c.terrain.step_height_m = 0.05;
    if (name == "blocks") c.terrain.block_height_m = 0.08;
    return c;
  }
  if (name == "patches") {
    GroundPatch ice, mud;
    ice.x_from_m = -1.0;
    ice.x_to_m = 0.5;
    ice.friction = 0.3;
    mud.x_from_m = 1.0;
    mud.x_to_m = 2.0;
    mud.contact_stiffness_Npm = 2e3;
    mud.contact_damping_Nspm = 100.0;
    c.patches = {ice, mud};
    return c;
  }
  if (name == "payload") {
    c.payload_kg = 15.0;
    return c;
  }
  if (name == "soft") {
    c.contact_stiffness_Npm = 2e3;
    c.contact_damping_Nspm = 100.0;
    return c;
  }
  std::string names;
  for (const auto& n : BenchContextNames()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("bench context '" + name + "': expected one of " + names);
}

}  // namespace tracer

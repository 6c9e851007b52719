#pragma once
// `tracer bench sim`: physics throughput of a robot held standing by joint
// PD on a terrain context (the CLI prints us_per_step and realtime_factor).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/sim/world.h"

namespace tracer {

struct SimBenchResult {
  double us_per_step = 0.0;      ///< wall-clock microseconds per World::Step (PD included)
  double realtime_factor = 0.0;  ///< simulated seconds per wall-clock second
  int steps = 0;
};

/// Resets a World at the origin in the home pose and steps it `steps` times
/// (> 0) under joint PD towards the home pose (kp 60 N m/rad, kd 2 N m s/rad),
/// timing only the stepping loop on a monotonic clock. Throws InputError for
/// a bad context and InvariantError for steps <= 0.
SimBenchResult RunStandingBench(const RobotModel& model, const TerrainContext& context, int steps,
                                const WorldOptions& options = {});

/// The same, with the robot reset at (p_W_start_m.x, p_W_start_m.y) (yaw 0)
/// instead of the origin: e.g. on the steps or blocks beyond the landing.
SimBenchResult RunStandingBench(const RobotModel& model, const TerrainContext& context, int steps,
                                const WorldOptions& options, const Eigen::Vector2d& p_W_start_m);

/// Names BenchContext knows: "flat", "perlin", "slope", "stairs", "blocks",
/// "patches", "soft", "payload".
std::vector<std::string> BenchContextNames();

/// A representative context per terrain family for `tracer bench sim`
/// (docs/simulation.md section 6), each inside the nmpc Execution's envelope
/// (docs/heterogeneous.md) so that the closed-loop benchmarks walk on them:
/// "perlin" is the default rough context
/// (seed `seed`); "slope" 0.2 rad, "stairs" 0.05 m steps 0.3 m deep, "blocks"
/// up to 0.08 m on 0.3 m squares, each with a 5 mm roughness overlay;
/// "patches" the perlin context with an ice strip (μ 0.3) under the start
/// and a soft strip (2e3 N/m) beyond it; "soft" the perlin context on
/// 2e3 N/m, 100 N s/m ground; "payload" the perlin context with 15 kg on
/// the trunk. Throws InputError for another name.
TerrainContext BenchContext(const std::string& name, std::int64_t seed = 1);

}  // namespace tracer

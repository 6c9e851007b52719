#pragma once
// `tracer bench sim`: physics throughput of a robot held standing by joint
// PD on a terrain context (the CLI prints us_per_step and realtime_factor).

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

}  // namespace tracer

#pragma once
// Closed-loop cases shared by the ctest subset (nmpc_closed_loop_test) and
// the full grids (nmpc_closed_loop_grid, run by hand, see the plugin README).

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "plugins/execution/nmpc/bench/nmpc_bench.h"

namespace tracer::nmpc::testing {

inline const RobotModel& Robot(const std::string& name) {
  static const RobotModel go2 = RobotModel::FromUrdfFile(TRACER_SOURCE_DIR "/experiments/robots/go2.urdf");
  static const RobotModel aliengo = RobotModel::FromUrdfFile(TRACER_SOURCE_DIR "/experiments/robots/aliengo.urdf");
  return name == "aliengo" ? aliengo : go2;
}

/// One summary line per walk, so the grid's output is the results table.
inline void PrintSummary(const std::string& label, const WalkResult& r) {
  int converged = 0, iterations = 0;
  std::vector<double> ms;
  for (const SolveRecord& s : r.solves) {
    converged += s.converged ? 1 : 0;
    iterations += s.iterations;
    ms.push_back(s.solve_time_ms);
  }
  std::sort(ms.begin(), ms.end());
  const double n = std::max<std::size_t>(1, r.solves.size());
  std::printf("[ walk ] %-34s fell %d dist %.2f m | |dvx| %.3f |dwz| %.3f |dh| %.4f | max roll %.3f pitch %.3f | "
              "solves %zu conv %.4f iters %.2f median %.3f ms | rtf %.1f\n",
              label.c_str(), r.fell, r.distance_m, r.mean_abs_vx_error_mps, r.mean_abs_wz_error_radps,
              r.mean_abs_height_error_m, r.max_abs_roll_rad, r.max_abs_pitch_rad, r.solves.size(), converged / n,
              iterations / n, ms.empty() ? 0.0 : ms[ms.size() / 2], r.sim_time_s / std::max(1e-9, r.wall_time_s));
}

inline TerrainContext Flat() {
  TerrainContext c;
  c.name = "flat";
  c.terrain.type = "flat";
  return c;
}

/// The spec's default rough Perlin context with its own seed.
inline TerrainContext Rough(std::int64_t seed, double friction = 1.0, double payload_kg = 0.0) {
  TerrainContext c;
  c.name = "rough_" + std::to_string(seed);
  c.terrain.type = "perlin";
  c.terrain.seed = seed;
  c.friction = friction;
  c.payload_kg = payload_kg;
  return c;
}

/// The flat-ground criterion (plugin README): after 1 s settling, over 10 s, mean
/// |v_x − cmd| ≤ 0.05 m/s, |ω_z − cmd| ≤ 0.1 rad/s, |h − cmd| ≤ 0.02 m, no fall.
/// `duration_s` < 11 gives a shorter (ctest) version of the same check.
inline void ExpectTracksOnFlatGround(const std::string& robot, double v_x, double omega_z, double height,
                                     double duration_s = 11.0, const NmpcParams& params = {}) {
  WalkOptions w;
  w.command.v_x_mps = v_x;
  w.command.omega_z_radps = omega_z;
  w.command.body_height_m = height;
  w.duration_s = duration_s;
  w.settle_s = 1.0;
  const WalkResult r = RunWalk(Robot(robot), Flat(), params, w);
  char label[96];
  std::snprintf(label, sizeof(label), "%s flat vx %.1f wz %+.1f h %.2f", robot.c_str(), v_x, omega_z, height);
  PrintSummary(label, r);
  EXPECT_FALSE(r.fell) << r.fall_reason << " at t = " << r.sim_time_s;
  EXPECT_LE(r.mean_abs_vx_error_mps, 0.05);
  EXPECT_LE(r.mean_abs_wz_error_radps, 0.1);
  EXPECT_LE(r.mean_abs_height_error_m, 0.02);
  int converged = 0;
  for (const SolveRecord& s : r.solves) converged += s.converged ? 1 : 0;
  EXPECT_GE(converged, 0.99 * r.solves.size());
}

/// The rough-terrain criterion (plugin README): walks `distance_m` (3 m by default)
/// at 0.3 m/s with no fall.
inline void ExpectWalksOnRoughTerrain(const std::string& robot, const TerrainContext& context,
                                      double distance_m = 3.0, const NmpcParams& params = {}) {
  WalkOptions w;
  w.command.v_x_mps = 0.3;
  w.command.body_height_m = 0.28;
  w.duration_s = 2.0 + distance_m / 0.3 * 1.5;  // generous: the check is the distance
  w.stop_after_distance_m = distance_m;
  const WalkResult r = RunWalk(Robot(robot), context, params, w);
  char label[96];
  std::snprintf(label, sizeof(label), "%s %s mu %.1f payload %.0f", robot.c_str(), context.name.c_str(),
                context.friction, context.payload_kg);
  PrintSummary(label, r);
  EXPECT_FALSE(r.fell) << context.name << ": " << r.fall_reason << " at t = " << r.sim_time_s;
  EXPECT_GE(r.distance_m, distance_m) << context.name;
  int converged = 0;
  for (const SolveRecord& s : r.solves) converged += s.converged ? 1 : 0;
  EXPECT_GE(converged, 0.99 * r.solves.size()) << context.name;
}

}  // namespace tracer::nmpc::testing

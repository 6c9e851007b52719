#pragma once
// Closed-loop walks of the nmpc controller in the simulator, and the two
// benchmarks the CLI prints (`tracer bench nmpc`, `tracer bench closed-loop`).
// Library `tracer_nmpc_bench` (links the simulator; the plugin itself does not).

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/common/constants.h"
#include "core/layers/messages.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "plugins/execution/nmpc/nmpc_controller.h"

namespace tracer {
class World;
}  // namespace tracer

namespace tracer::nmpc {

/// One closed-loop walk: the robot starts standing in its home pose at the
/// origin, heading +x, and receives `command` from t = 0.
struct WalkOptions {
  StrategyAction command;
  double duration_s = 11.0;
  double settle_s = 1.0;          ///< tracking errors are averaged after this
  double stop_after_distance_m = 0.0;  ///< > 0: end once the base travelled this far (x-y)
  double dt_sim_s = kDefaultDtSim_s;
  /// Called after every physics step with the world and the controller
  /// (its snapshot is the plan of the command just applied).
  std::function<void(const World&, const NmpcController&)> on_step;
};

struct WalkResult {
  bool fell = false;
  std::string fall_reason;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;       ///< physics + controller, measured around the loop
  double distance_m = 0.0;        ///< x-y distance of the base from its start
  double mean_abs_vx_error_mps = 0.0;     ///< heading-frame forward speed vs command, after settling
  double mean_abs_wz_error_radps = 0.0;   ///< world yaw rate vs command
  double mean_abs_height_error_m = 0.0;   ///< base height above the terrain under it vs command
  double max_abs_roll_rad = 0.0, max_abs_pitch_rad = 0.0;
  std::vector<SolveRecord> solves;
  /// Per foot (FL, FR, RL, RR): simulated times at which a contact became
  /// established (FootSensing::established turning true), and the number of
  /// physics steps the foot was in contact: the stance schedule as realised
  /// in the simulator, not as planned.
  std::array<std::vector<double>, 4> touchdowns_s;
  std::array<long, 4> contact_steps{};
  long steps = 0;
  /// Where the wall time went: the simulator's step, its state read-out
  /// (with the perturbation's noise), the controller (split by phase).
  double time_physics_s = 0.0, time_sensing_s = 0.0, time_controller_s = 0.0;
  TickTiming controller_timing;
};

/// Runs one walk. `params` are the plugin's parameters; `on_solve`, if set,
/// sees every NMPC problem and its outcome. Throws InputError for a bad
/// context or parameters.
WalkResult RunWalk(const RobotModel& model, const TerrainContext& context, const NmpcParams& params,
                   const WalkOptions& options,
                   std::function<void(const NlpData&, const SolveOutcome&)> on_solve = nullptr);

/// The rough Perlin context the benchmarks use (the spec's default Perlin parameters, seed 1).
TerrainContext RoughBenchContext();

struct NmpcBenchResult {
  double median_ms = 0.0;       ///< wall clock per solve
  double p99_ms = 0.0;          ///< wall clock per solve
  /// Thread CPU time per solve: the same statistics without the time the
  /// process spent preempted (on a loaded machine the wall-clock tail is
  /// the scheduler's, not the solver's).
  double median_cpu_ms = 0.0;
  double p99_cpu_ms = 0.0;
  double mean_iterations = 0.0;
  double converged_fraction = 0.0;
  int solves = 0;
  double horizon_s = 0.0;
};

/// Records the NMPC problems of a closed-loop walk (0.3 m/s on
/// RoughBenchContext(), `walk_s` seconds), then replays them through a fresh
/// solver with `params`' solver settings, in order and warm-started as in
/// the walk, timing each solve. `repeats` replays the sequence that many
/// times (statistics over all).
NmpcBenchResult RunNmpcBench(const RobotModel& model, const NmpcParams& params, double walk_s = 6.0,
                             int repeats = 3, const TerrainContext& context = RoughBenchContext());

struct ClosedLoopBenchResult {
  double realtime_factor = 0.0;  ///< simulated seconds per wall-clock second
  double mpc_hz = 0.0;           ///< NMPC solves per simulated second
  double sim_time_s = 0.0;
  bool fell = false;
  /// Time split of the walk's wall time (seconds): physics step, state
  /// read-out, the controller's phases, the walk's own metering (the rest).
  double wall_time_s = 0.0, physics_s = 0.0, sensing_s = 0.0, metering_s = 0.0;
  TickTiming controller;
  double ipopt_s = 0.0;  ///< the solves' own wall time, inside controller.solve_s
};

/// Physics + controller + metering of a walk at 0.3 m/s on `context`
/// (RoughBenchContext() by default).
ClosedLoopBenchResult RunClosedLoopBench(const RobotModel& model, const NmpcParams& params, double sim_s = 6.0,
                                         const TerrainContext& context = RoughBenchContext());

}  // namespace tracer::nmpc

#pragma once
// Execution layer `nmpc`: Θ = (v_x, ω_z, h_body [, swing height, gait
// period, duty factor]) → joint torques, every physics step.
//
// Per tick: periodic gait → contact schedule; footholds (Raibert + capture
// point, moved off edges and steep cells by a search on the height map,
// projected on the terrain); swing splines to the footholds, re-targeted
// each tick and raised over the ground between lift-off and touchdown; a
// trunk reference following the ground plane under the footprint; a
// friction estimate lowered where stance feet slip; every `mpc_rate_hz`⁻¹ the centroidal NMPC is
// re-solved (Ipopt, warm-started); stance legs map the planned forces to
// torques (τ = −Jᵀ R f), swing legs track their spline (task-space PD +
// feed-forward); joint limits are respected.
//
// Only model-derived quantities (mass, inertia, CoM, hip positions, foot
// radius, joint limits) come from the robot: the same parameters drive every
// robot model.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/layers/layer.h"
#include "core/model/robot_model.h"
#include "plugins/execution/nmpc/centroidal_nlp.h"
#include "plugins/execution/nmpc/foothold.h"
#include "plugins/execution/nmpc/gait.h"
#include "plugins/execution/nmpc/leg_control.h"
#include "plugins/execution/nmpc/nmpc_params.h"
#include "plugins/execution/nmpc/nmpc_solver.h"
#include "plugins/execution/nmpc/terrain_plan.h"

namespace tracer {
class TerrainMap;
}  // namespace tracer

namespace tracer::nmpc {


/// Mass properties of the NMPC's single rigid body: the trunk plus every leg
/// body's mass lumped at that leg's hip, about their common centre of mass.
/// With the feet on the ground the legs do not rotate rigidly with the
/// trunk, so the composite inertia of the home pose (legs frozen) would
/// overstate the roll inertia about sevenfold and make the NMPC's attitude
/// feedback far too aggressive; the masses still count fully.
RigidBodyInertia SrbInertiaLumpedAtHips(const RobotModel& model);

/// The NMPC's rigid body for `model` carrying `payload_kg` on the trunk
/// (distributed like the trunk, as the simulator does): total mass and the
/// lumped-at-hips inertia.
SrbParams SrbParamsFor(const RobotModel& model, double payload_kg);

/// What the controller planned at the last tick (tests, plots, benches).
struct ControllerSnapshot {
  std::array<bool, kNumLegs> stance{};
  std::array<Eigen::Vector3d, kNumLegs> foothold_W{};       ///< next touchdown foot centre
  std::array<Eigen::Vector3d, kNumLegs> swing_target_W{};   ///< swing spline point (swing legs)
  std::array<Eigen::Vector3d, kNumLegs> force_W{};          ///< commanded reaction force (stance legs)
  State srb_state = State::Zero();                          ///< the NMPC's estimate x0
};

/// Where a control tick's time goes (wall clock, summed over ticks), when
/// enabled: the benchmarks' time split. Not part of the plugin ABI.
struct TickTiming {
  long ticks = 0;
  double state_s = 0.0;      ///< gait, trunk estimate, leg kinematics, slip estimate
  double footholds_s = 0.0;  ///< foothold heuristic and search on the height map
  double solve_s = 0.0;      ///< reference, contacts and the NMPC solve
  double legs_s = 0.0;       ///< swing planning and tracking, stance torques, joint guard
};

class NmpcController final : public ExecutionLayer {
 public:
  NmpcController();
  ~NmpcController() override;

  NmpcParams& params() { return params_; }
  const NmpcParams& params() const { return params_; }
  /// Called after every solve with the problem and its outcome (benchmarks
  /// record the problems to replay them). Not part of the plugin ABI.
  void SetSolveObserver(std::function<void(const NlpData&, const SolveOutcome&)> observer) {
    observer_ = std::move(observer);
  }
  const ControllerSnapshot& snapshot() const { return snapshot_; }
  /// Times every tick's phases from now on (reset to zero).
  void EnableTiming() { timing_ = TickTiming{}; timing_enabled_ = true; }
  const TickTiming& timing() const { return timing_; }
  /// The solver in use (after Reset), or null.
  const NmpcSolver* solver() const { return solver_.get(); }

  /// Run and episode state (defined in the .cc; public only so that the
  /// .cc's per-tick helper can name it).
  struct Impl;

 private:
  void DoVisitParams(ParamVisitor& v) override;
  void DoConfigure(const LayerConfig& config) override;
  void DoReset(const EpisodeSetup& episode) override;
  JointTorques DoControl(const RobotState& x, const StrategyAction& theta) override;
  std::vector<SolveRecord> DoTakeSolveRecords() override;

  std::unique_ptr<Impl> impl_;
  NmpcParams params_;
  std::unique_ptr<NmpcSolver> solver_;
  std::function<void(const NlpData&, const SolveOutcome&)> observer_;
  ControllerSnapshot snapshot_;
  bool timing_enabled_ = false;
  TickTiming timing_;
};

}  // namespace tracer::nmpc

#pragma once
// Execution layer `nmpc`: Θ = (v_x, ω_z, h_body [, swing height, gait
// period, duty factor]) → joint torques, every physics step.
//
// Per tick: periodic gait → contact schedule; footholds (Raibert + capture
// point, projected on the terrain); swing splines to the footholds,
// re-targeted each tick; every `mpc_rate_hz`⁻¹ the centroidal NMPC is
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
#include "plugins/execution/nmpc/nmpc_solver.h"

namespace tracer {
class TerrainMap;
}  // namespace tracer

namespace tracer::nmpc {

/// Every tunable of the plugin (visited by NmpcController::DoVisitParams,
/// which gives units, descriptions and ranges).
struct NmpcParams {
  std::string gait = "trot";
  std::optional<double> gait_period_s;  ///< used when Θ has none; not set: the gait's nominal
  std::optional<double> duty_factor;    ///< used when Θ has none; not set: the gait's nominal
  double swing_height_m = 0.07; ///< used when Θ has none
  double mpc_rate_hz = 50.0;
  std::int64_t horizon_stages = 12;
  double stage_dt_s = 0.02;
  double friction_coefficient = 0.5;   ///< μ of the pyramid, capped by the context's
  double friction_safety = 0.8;        ///< μ ≤ friction_safety · context friction
  double max_normal_force_factor = 1.0;  ///< f_max = factor · m g
  bool use_context_payload = true;       ///< add the context's payload to the model mass
  CostWeights weights;
  FootholdParams foothold;
  SwingGains swing;
  std::string linear_solver = "ldlt";
  std::string swing_leg_forces = "zero_force_map";
  std::int64_t max_iterations = 25;
  double tolerance = 1e-3;
  double mu_init = 1e-5;
  double max_solve_time_ms = 1000.0;
  bool warm_start = true;
  bool warm_start_rollout = true;  ///< re-simulate the shifted forces from the new state
  bool tune_allocator = false;     ///< process-wide glibc mallopt, see nmpc_solver.cc
  std::string ldlt_library;        ///< path of libtracer_nmpc_ldlt.so; empty = found next to the build
};

/// Solver settings of `params` (shared by the controller and the benchmarks).
SolverOptions SolverOptionsFor(const NmpcParams& params);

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
};

}  // namespace tracer::nmpc

#pragma once
// One episode of the decision loop (docs/architecture.md, "One episode"):
// Objective once, then every Δt_HL Interaction -> Strategy, and Execution at
// every physics step, with the paper's costs metered per decision. Layer
// failures are caught and returned as a failed episode, never thrown.

#include <array>
#include <cstdint>
#include <string>

#include "core/common/constants.h"
#include "core/common/param.h"
#include "core/layers/layer.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"
#include "core/records/records.h"
#include "core/trial/metrics.h"

namespace tracer {

/// The point-goal task g, relative to the robot's start pose.
struct TaskSpec {
  double goal_distance_m = 3.0;
  double goal_bearing_rad = 0.0;
  double success_radius_m = 0.25;
  double timeout_s = 30.0;
  void VisitParams(ParamVisitor& v);
};

struct TimingSpec {
  double dt_sim_s = kDefaultDtSim_s;
  double dt_decision_s = kDefaultDtDecision_s;
  void VisitParams(ParamVisitor& v);
};

/// Observation layout of o_t.height_scan_m: terrain height minus the height
/// under the base, at points of a grid in the yaw-aligned body frame
/// (x forward, y left), x in kScanX, y in kScanY, x running fastest.
inline constexpr std::array<double, 3> kScanX_m = {0.15, 0.35, 0.55};
inline constexpr std::array<double, 3> kScanY_m = {-0.15, 0.0, 0.15};

inline constexpr std::size_t kStageSlotSize = 64;

/// The four layer instances of one trial (not owned).
struct EpisodeLayers {
  ObjectiveLayer* objective = nullptr;
  InteractionLayer* interaction = nullptr;
  StrategyLayer* strategy = nullptr;
  ExecutionLayer* execution = nullptr;
};

class World;

/// Watches the simulation of one episode without touching it: called once
/// after the world is reset and after every physics step (the replay's
/// frames, docs/replay.md). Must not throw.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void OnPhysicsStep(const World& world) = 0;
};

struct EpisodeInputs {
  const RobotModel* robot = nullptr;
  TerrainContext context;
  TaskSpec task;
  TimingSpec timing;
  MetricConstants metrics;
  Preference preference = Preference::Balanced();
  std::uint64_t seed = 0;
  /// This repeat's start pose, state noise and (already applied to
  /// `context`) terrain seed; all nominal by default.
  PerturbationDraw perturbation;
  double wall_budget_s = 1800.0;  ///< wall-clock limit; exceeded -> status timeout
  /// Optional buffer of kStageSlotSize bytes that always holds the name of the
  /// code running now ("strategy layer", "simulation", ...), so a parent
  /// process can say which layer a crashed worker was in.
  char* stage_slot = nullptr;
  StepObserver* observer = nullptr;  ///< optional, not owned
};

/// Generous bounds on the physical state, checked after every physics step.
/// A real quadruped never comes near them (the Go2's joints are limited to
/// 16-30 rad/s, a trunk falling from standing height reaches ~3 m/s); beyond
/// them the simulation has blown up (absurd torques or contact parameters)
/// and the episode's numbers mean nothing, so it ends as `failed` with the
/// reason (docs/reliability.md).
struct PhysicsBounds {
  double max_base_speed_mps = 50.0;      ///< |v| of the trunk origin
  double max_base_rate_radps = 200.0;    ///< |ω| of the trunk
  /// Joint j: max(min_joint_speed_radps, joint_speed_factor × its URDF velocity limit).
  double min_joint_speed_radps = 200.0;
  double joint_speed_factor = 10.0;
  /// Interpenetration: a foot sphere this far into the terrain (along the
  /// surface, SpherePenetration_m), or the trunk origin this far below the
  /// surface (only where there is terrain: off the grid there is no ground
  /// to penetrate).
  double max_penetration_m = 0.05;
  /// On compliant ground the bound grows by the ground's expected static
  /// sinkage under the robot's weight (TerrainContext::StaticSinkageBoundAt_m),
  /// but by at most this much: a foot deeper than that has gone through the
  /// ground, whatever its stiffness (e.g. k = 10 N/m, "quicksand").
  double max_ground_sinkage_m = 0.10;
};

/// How far a sphere (centre `c_W_m`, radius `radius_m`) reaches into the
/// terrain: radius − distance from the centre to the surface, with the
/// distance negative when the centre is below the surface at its own x-y;
/// 0 when it does not touch. The surface is sampled at 5 mm within
/// `search_m` of the centre, so the result is exact to about the sampling
/// for penetrations up to `search_m` − `radius_m`. Unlike the height gap
/// under the centre, it stays small for a foot pressed against a step's
/// riser or a block's side, which is contact, not interpenetration.
double SpherePenetration_m(const TerrainMap& terrain, const Eigen::Vector3d& c_W_m, double radius_m,
                           double search_m);

/// Empty when the world's true state is within `bounds`; else what is not,
/// e.g. "exploding velocity: joint 2 (FL_calf_joint) at 812 rad/s, bound 200 rad/s".
std::string PhysicsViolation(const World& world, const PhysicsBounds& bounds = {});

/// Runs one episode. Returns the record without database ids. The layers
/// must be configured (VisitParams + Configure); Reset is called here.
EpisodeRecord RunEpisode(const EpisodeInputs& in, const EpisodeLayers& layers);

/// Deterministic per-episode seed from (experiment seed, condition, context,
/// repeat) only, so shards and worker counts never change it. 63 bits.
std::int64_t EpisodeSeed(std::int64_t experiment_seed, const std::string& condition, const std::string& context,
                         int repeat);

}  // namespace tracer

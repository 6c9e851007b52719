#pragma once
// The simulation world: one torque-controlled quadruped (Bullet 3 float64
// btMultiBody built from a RobotModel) on the ground of a terrain context.
// Bullet types stay behind the pimpl; this header is plain Eigen + core.
//
// Call order: World(...) -> Reset(...) -> { Step(u); State(); Feet(); ... }*
// -> Reset(...) -> ...   Reset rebuilds the whole Bullet scene, so an episode
// does not depend on what ran before it (bit-identical replays).
//
// Frames: W = world (z up, gravity -9.81 z); B = trunk (URDF root link) frame.
// All quantities SI. Joint vectors follow RobotModel's actuated-joint order.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/common/constants.h"
#include "core/layers/messages.h"
#include "core/model/robot_model.h"
#include "core/model/terrain.h"

namespace tracer {

/// Gaussian noise added to the state estimate (State()); ground truth is
/// always available from TrueState(). Standard deviations per component.
struct StateNoiseOptions {
  bool enabled = false;
  std::uint64_t seed = 0;                ///< Reset restarts the sequence from here
  double position_m = 0.0;
  double orientation_rad = 0.0;          ///< small rotation applied to q_WB (rotation-vector components)
  double linear_velocity_mps = 0.0;
  double angular_velocity_radps = 0.0;
  double joint_position_rad = 0.0;
  double joint_velocity_radps = 0.0;
};

/// Physics and sensing settings (see docs/simulation.md for the reasons).
struct WorldOptions {
  double dt_s = kDefaultDtSim_s;     ///< physics step; keep <= 0.002 (the robot collapses at 5 ms)
  int solver_iterations = 10;        ///< Bullet sequential-impulse iterations per step
  double contact_erp = 0.2;          ///< contact penetration recovery per step (Bullet erp2)
  double joint_limit_erp = 0.2;      ///< joint-limit error recovery per step (Bullet erp)
  /// Bullet clamps generalised velocities to ±100 by default; raised so the
  /// clamp never acts before the model's own speed limits and a fall.
  double max_coordinate_velocity = 1000.0;
  /// Manifold points farther apart than this become no constraint rows.
  /// Bullet's default (unbounded) keeps up to four points per foot, most of
  /// them speculative points on neighbouring heightfield triangles that
  /// carry no load but triple the solver's work; 0.1 mm keeps the points
  /// that touch (docs/simulation.md, "Bullet settings").
  double contact_processing_threshold_m = 1e-4;
  /// A foot is "in contact" when its ground normal force reaches this (N);
  /// grazing manifold points that carry no load do not count.
  double contact_force_threshold_N = 1.0;
  /// A contact is "established" once it has been in contact for this many
  /// consecutive steps (5 x 2 ms = 10 ms): slip is measured only then, so the
  /// touchdown transient does not count as slipping.
  int established_contact_steps = 5;
  StateNoiseOptions state_noise;
};

/// What one foot senses after the last step.
struct FootSensing {
  bool contact = false;       ///< normal force >= contact_force_threshold_N
  bool established = false;   ///< contact for >= established_contact_steps steps
  int contact_steps = 0;      ///< consecutive steps in contact, this one included
  double normal_force_N = 0.0;                              ///< force along the contact normal
  Eigen::Vector3d f_W_N = Eigen::Vector3d::Zero();          ///< ground reaction force on the foot (normal + friction)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();           ///< contact normal, ground -> foot (force-weighted)
  Eigen::Vector3d p_W_contact_m = Eigen::Vector3d::Zero();  ///< contact point on the foot surface (force-weighted)
  Eigen::Vector3d p_W_foot_m = Eigen::Vector3d::Zero();     ///< foot sphere centre
  /// Velocity of the foot's material point at the contact, minus its normal
  /// component: true sliding (rolling contributes nothing). Set whenever in
  /// contact; zero otherwise.
  Eigen::Vector3d v_W_slip_mps = Eigen::Vector3d::Zero();
  /// |v_W_slip| at an established contact, 0 otherwise (the paper's v_slip).
  double slip_speed_mps = 0.0;
};

/// Contacts of robot parts other than the feet (shins, knees, trunk).
struct BodyContacts {
  bool trunk = false;        ///< the trunk touches the ground
  int other_links = 0;       ///< manifold points on hips/thighs/shins that carry load
};

/// Metering of the last step.
struct StepMeter {
  Eigen::VectorXd tau_commanded_Nm;  ///< as given to Step
  Eigen::VectorXd tau_applied_Nm;    ///< after torque and speed limiting
  /// Σ_j |τ_j q̇_j| with the applied torque and the joint rate at the end of
  /// the step (the rate the semi-implicit integrator moved the joint with).
  double mechanical_power_W = 0.0;
  double abs_work_J = 0.0;           ///< mechanical_power_W * dt
  int n_torque_clipped = 0;          ///< joints whose |τ| exceeded the effort limit
  int n_speed_clipped = 0;           ///< joints whose torque was zeroed at the speed limit
};

/// Reported when the physics state stops being finite.
struct NonFiniteEvent {
  double t_s = 0.0;
  std::string what;  ///< which quantity, e.g. "joint 4 velocity"
};

class World {
 public:
  /// Builds the world for `model` (plus context.payload_kg on the trunk) on
  /// TerrainMap::FromContext(context). Throws InputError for a bad context or
  /// options (dt <= 0, iterations < 1, ...). Call Reset before Step.
  World(const RobotModel& model, const TerrainContext& context, const WorldOptions& options = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Places the robot at rest with joint positions `q_rad`, trunk level,
  /// heading `yaw_rad`, trunk origin at (p_W_base_m.x, p_W_base_m.y) and at
  /// the height where the lowest foot sphere just touches the terrain under
  /// it, plus p_W_base_m.z as extra clearance (0 = standing; > 0 drops it).
  /// Rebuilds the Bullet scene, zeroes time, sensing history and counters,
  /// and restarts the noise sequence. Throws InvariantError for a q of the
  /// wrong size or non-finite input.
  void Reset(const Eigen::Vector3d& p_W_base_m, double yaw_rad, const Eigen::VectorXd& q_rad);

  /// Overrides the trunk twist (world frame, trunk origin velocity) and keeps
  /// the joint rates: a push perturbation or a test hook.
  void SetBaseVelocity(const Eigen::Vector3d& v_W_mps, const Eigen::Vector3d& w_W_radps);

  /// Advances one dt with joint torques `u` (re-applied every step: Bullet
  /// clears them after each step). Torques are clipped to ±effort limit; a
  /// torque that would drive a joint already at or beyond its speed limit
  /// further in that direction is set to zero. Both are counted in
  /// LastStep(). URDF joint damping, if any, acts in addition.
  /// Throws InvariantError if `u` has the wrong size or a non-finite entry,
  /// if Reset was never called, or if the state is already non-finite.
  void Step(const JointTorques& u);

  /// State estimate: ground truth, plus noise when options.state_noise is
  /// enabled (drawn once per step, so repeated calls agree).
  RobotState State() const;
  /// Ground truth, never noisy. p_W_base_m / v_W_base_mps refer to the trunk
  /// frame origin, not the trunk's centre of mass.
  RobotState TrueState() const;

  /// Per-foot sensing after the last step, model leg order (FL, FR, RL, RR).
  const std::array<FootSensing, 4>& Feet() const;
  const BodyContacts& body_contacts() const;
  const StepMeter& LastStep() const;

  /// Ground-truth (roll, pitch, yaw) of the trunk, rad (see core/model/rotation.h).
  Eigen::Vector3d RollPitchYaw() const;

  double time_s() const;
  std::int64_t step_count() const;
  double dt_s() const;

  /// The terrain the physics uses (same buffer Bullet reads).
  const TerrainMap& terrain() const;
  const TerrainContext& context() const;
  /// The simulated model: the input model with the context's payload added.
  const RobotModel& model() const;
  const WorldOptions& options() const;

  /// False once any state component became NaN or infinite; then
  /// non_finite_reason() says which, and Step throws.
  bool state_finite() const;
  const std::string& non_finite_reason() const;
  /// Called once, from Step, when the state first becomes non-finite.
  void SetNonFiniteCallback(std::function<void(const NonFiniteEvent&)> callback);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tracer

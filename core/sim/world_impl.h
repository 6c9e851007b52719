#pragma once
// Internal to core/sim (not installed, not included by anything outside it):
// the state behind World, shared by world.cc (stepping, sensing, the state
// estimate) and world_scene.cc (the Bullet scene of the robot).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Geometry>

#include "core/model/portable_random.h"
#include "core/sim/bullet_scene.h"
#include "core/sim/world.h"

namespace tracer {

namespace sim_internal {

/// The contact points of one foot in one step, summed.
struct FootContactSum {
  double lambda = 0.0;                          // sum of normal forces (N)
  Eigen::Vector3d f = Eigen::Vector3d::Zero();  // total contact force (N)
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // normals weighted by their normal force
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // points weighted by their normal force
};

}  // namespace sim_internal

struct World::Impl {
  Impl(const RobotModel& m, const TerrainContext& c, const WorldOptions& o)
      : model(m.WithTrunkPayload(c.payload_kg)),
        context(c),
        terrain(TerrainMap::FromContext(c)),
        options(o),
        noise_rng(o.state_noise.seed) {}
  ~Impl() { DestroyScene(); }

  // The Bullet scene (world_scene.cc).
  void BuildScene(const Eigen::Isometry3d& T_W_B, const Eigen::VectorXd& q);
  void AddMultiBody(const Eigen::Isometry3d& T_W_B, const Eigen::VectorXd& q);
  void SetUpRevoluteLink(int link);
  void AddColliders();
  std::unique_ptr<btMultiBodyLinkCollider> AttachCollider(int body);
  void AddJointLimits();
  void DestroyScene();

  // After every step (world.cc).
  void UpdateTruth();
  void UpdateSensing();
  std::array<Eigen::Vector3d, 4> FootCentres_W() const;
  void SumContacts(const std::array<Eigen::Vector3d, 4>& p_W_foot,
                   std::array<sim_internal::FootContactSum, 4>* sums);
  void SenseFoot(int leg, const sim_internal::FootContactSum& sum, const Eigen::Vector3d& p_W_foot);
  Eigen::Vector3d SlipVelocity_W(int leg, const FootSensing& fs) const;
  void UpdateEstimate();
  void CheckFinite();
  Eigen::Isometry3d LinkPose_W(int link) const;  // Bullet link frame (CoM, principal axes)

  RobotModel model;
  TerrainContext context;
  TerrainMap terrain;  // Bullet reads its height buffer in place: never modified
  WorldOptions options;

  // Per body: the dynamics frame C (CoM, principal axes) in the body frame L.
  std::vector<Eigen::Isometry3d> T_L_C;
  std::vector<int> leg_of_link;                  // Bullet link -> leg whose foot it carries, or -1
  std::array<Eigen::Vector3d, 4> p_C_foot;       // foot centre in its link's C frame

  // Bullet scene, rebuilt by every Reset.
  std::unique_ptr<sim_internal::BulletCore> core;
  std::unique_ptr<sim_internal::Ground> ground;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limit_constraints;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  std::vector<btVector3> link_omega, link_vel;

  bool reset_done = false;
  double t_s = 0.0;
  std::int64_t steps = 0;
  RobotState truth;
  RobotState estimate;
  std::array<FootSensing, 4> feet;
  BodyContacts body_contacts;
  StepMeter meter;
  SplitMix64 noise_rng;
  bool finite = true;
  std::string non_finite_reason;
  std::function<void(const NonFiniteEvent&)> on_non_finite;
};

}  // namespace tracer

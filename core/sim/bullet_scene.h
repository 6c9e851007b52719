#pragma once
// Internal to core/sim (not installed, not included by anything outside it):
// the Bullet objects shared by World and the terrain probe, built the same
// way for both so that what the probe measures is what the robot stands on.

#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "core/model/terrain.h"
#include "core/sim/world.h"

namespace tracer::sim_internal {

// Collision filter groups: robot parts collide with the ground only (no
// self-collision: legs of a trotting quadruped do not meet, and skipping the
// pairs saves broadphase and narrowphase work).
constexpr int kGroundGroup = 1 << 0;
constexpr int kRobotGroup = 1 << 1;
constexpr int kProbeGroup = 1 << 2;

/// btMultiBodyDynamicsWorld that can give contact points on the ground the
/// material of the ground under them (TerrainContext patches): after every
/// narrowphase (performDiscreteCollisionDetection, before the solver) each
/// manifold point on the ground object gets the friction, stiffness and
/// damping of GroundAt at its x. Per-world state, no Bullet globals
/// (gContactAddedCallback is process-wide), so several worlds in one process,
/// or in several threads, are independent. Until SetGroundMaterials is
/// called it is plain btMultiBodyDynamicsWorld.
class MaterialWorld : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;

  /// From the next step on, points on `ground` take `context`'s materials
  /// (copied). `ground` must stay in the world while it steps.
  void SetGroundMaterials(const btCollisionObject* ground, const TerrainContext& context);
  void performDiscreteCollisionDetection() override;

 private:
  void ApplyGroundMaterials();
  const btCollisionObject* ground_ = nullptr;
  GroundMaterial base_;
  std::vector<GroundStrip> strips_;  // sorted by x_from_m, not overlapping
};

/// Dynamics world with solver settings from WorldOptions. Members are
/// declared in construction order; destruction runs in reverse.
struct BulletCore {
  explicit BulletCore(const WorldOptions& options);
  ~BulletCore();
  BulletCore(const BulletCore&) = delete;
  BulletCore& operator=(const BulletCore&) = delete;

  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<MaterialWorld> world;
};

/// Static ground: an infinite plane for flat terrain, else a heightfield that
/// reads terrain.heights_m() in place (the TerrainMap must outlive it). With
/// patches it registers itself with the world's per-point materials.
struct Ground {
  Ground(const TerrainMap& terrain, const TerrainContext& context, MaterialWorld* world);
  ~Ground();
  Ground(const Ground&) = delete;
  Ground& operator=(const Ground&) = delete;

  MaterialWorld* world = nullptr;
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btRigidBody> body;
};

inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion ToBt(const Eigen::Quaterniond& q);
Eigen::Quaterniond ToEigen(const btQuaternion& q);
btTransform ToBt(const Eigen::Isometry3d& T);
Eigen::Isometry3d ToEigen(const btTransform& T);

}  // namespace tracer::sim_internal

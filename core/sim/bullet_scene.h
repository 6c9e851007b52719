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
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
};

/// Static ground: an infinite plane for flat terrain, else a heightfield that
/// reads terrain.heights_m() in place (the TerrainMap must outlive it).
struct Ground {
  Ground(const TerrainMap& terrain, const TerrainContext& context, btMultiBodyDynamicsWorld* world);
  ~Ground();
  Ground(const Ground&) = delete;
  Ground& operator=(const Ground&) = delete;

  btMultiBodyDynamicsWorld* world = nullptr;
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

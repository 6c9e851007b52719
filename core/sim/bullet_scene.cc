#include "core/sim/bullet_scene.h"

namespace tracer::sim_internal {

btQuaternion ToBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Eigen::Quaterniond ToEigen(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()); }

btTransform ToBt(const Eigen::Isometry3d& T) {
  return btTransform(ToBt(Eigen::Quaterniond(T.linear()).normalized()), ToBt(Eigen::Vector3d(T.translation())));
}

Eigen::Isometry3d ToEigen(const btTransform& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = ToEigen(T.getRotation()).normalized().toRotationMatrix();
  out.translation() = ToEigen(T.getOrigin());
  return out;
}

BulletCore::BulletCore(const WorldOptions& options)
    : config(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher(std::make_unique<btCollisionDispatcher>(config.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()),
      solver(std::make_unique<btMultiBodyConstraintSolver>()),
      world(std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                       config.get())) {
  world->setGravity(btVector3(0, 0, -9.81));  // Bullet's default is -10 along y
  btContactSolverInfo& si = world->getSolverInfo();
  si.m_numIterations = options.solver_iterations;
  si.m_erp2 = options.contact_erp;       // contacts
  si.m_erp = options.joint_limit_erp;    // non-contact constraints (joint limits)
  si.m_globalCfm = 0.0;
  // Two friction directions per contact: with one, the multibody solver has
  // a single (arbitrary) tangent and the foot slides freely along the other.
  // Warm starting is what makes Bullet write the solved impulses back into
  // the manifold points, which is where the contact forces are read from.
  si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS;
  si.m_restitution = 0.0;
  si.m_timeStep = options.dt_s;
}

BulletCore::~BulletCore() = default;

Ground::Ground(const TerrainMap& terrain, const TerrainContext& context, btMultiBodyDynamicsWorld* w)
    : world(w) {
  btTransform T;
  T.setIdentity();
  if (terrain.is_flat()) {
    shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
  } else {
    // PHY_DOUBLE constructor: Bullet reads the doubles of the TerrainMap in
    // place. The shape centres itself on its bounding box, so the collision
    // object sits at the grid centre and at (min + max) / 2 in z.
    auto hf = std::make_unique<btHeightfieldTerrainShape>(
        terrain.nx(), terrain.ny(), terrain.heights_m().data(), terrain.min_height_m(),
        terrain.max_height_m(), /*upAxis=*/2, /*flipQuadEdges=*/false);
    hf->setLocalScaling(btVector3(terrain.spacing_m(), terrain.spacing_m(), 1.0));
    const Eigen::Vector2d c = 0.5 * (terrain.origin_W_m() + terrain.max_corner_W_m());
    T.setOrigin(btVector3(c.x(), c.y(), 0.5 * (terrain.min_height_m() + terrain.max_height_m())));
    shape = std::move(hf);
  }
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, shape.get());
  ci.m_startWorldTransform = T;
  ci.m_friction = context.friction;  // robot links use 1: the product is μ
  ci.m_restitution = 0.0;
  ci.m_rollingFriction = 0.0;
  ci.m_spinningFriction = 0.0;
  body = std::make_unique<btRigidBody>(ci);
  if (context.contact_stiffness_Npm > 0.0) {
    body->setContactStiffnessAndDamping(context.contact_stiffness_Npm, context.contact_damping_Nspm);
  }
  world->addRigidBody(body.get(), kGroundGroup, kRobotGroup | kProbeGroup);
}

Ground::~Ground() {
  if (world && body) world->removeRigidBody(body.get());
}

}  // namespace tracer::sim_internal

#include "core/sim/bullet_scene.h"

#include "core/common/constants.h"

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

void MaterialWorld::SetGroundMaterials(const btCollisionObject* ground, const TerrainContext& context) {
  ground_ = ground;
  base_ = context.BaseGround();
  strips_ = context.GroundStrips();
}

void MaterialWorld::performDiscreteCollisionDetection() {
  btMultiBodyDynamicsWorld::performDiscreteCollisionDetection();
  if (ground_ != nullptr) ApplyGroundMaterials();
}

void MaterialWorld::ApplyGroundMaterials() {
  btDispatcher* d = getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    const bool ground_is_a = man->getBody0() == ground_;
    if (!ground_is_a && man->getBody1() != ground_) continue;
    const btCollisionObject* other = ground_is_a ? man->getBody1() : man->getBody0();
    const double threshold = man->getContactProcessingThreshold();
    int rows = 0, deepest = -1;
    double max_pen = 0.0, sum_pen = 0.0;
    bool all_compliant = true;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      btManifoldPoint& pt = man->getContactPoint(k);
      const double x = (ground_is_a ? pt.m_positionWorldOnA : pt.m_positionWorldOnB).x();
      const GroundMaterial* g = &base_;
      for (const GroundStrip& s : strips_) {
        if (x < s.x_from_m) break;
        if (x < s.x_to_m) {
          g = &s.material;
          break;
        }
      }
      // What btManifoldResult::addContactPoint computes from the two bodies'
      // coefficients, with the ground's taken from the strip: friction
      // multiplies (robot links use 1); the robot side of the contact is
      // rigid and undamped, so the stiffness and damping are the ground's.
      pt.m_combinedFriction = g->friction * other->getFriction();
      if (g->rigid()) {
        pt.m_contactPointFlags &= ~BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
        all_compliant = false;
      } else {
        pt.m_combinedContactStiffness1 = g->contact_stiffness_Npm;
        pt.m_combinedContactDamping1 = g->contact_damping_Nspm;
        pt.m_contactPointFlags |= BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
      }
      const double dist = pt.getDistance();
      if (dist <= threshold) ++rows;
      if (dist < 0.0) {
        sum_pen -= dist;
        if (-dist > max_pen) {
          max_pen = -dist;
          deepest = k;
        }
      }
    }
    if (!all_compliant || deepest < 0 || rows < 2) continue;
    // Compliant contact with several solver points (a sphere sunk into a
    // heightfield touches up to four triangles): Bullet would make each
    // point a spring (k, d), i.e. a static force k * summed penetration and
    // damping n d. One point carries the same, k * sum / max at the deepest
    // penetration and n d, and the others leave the solve: a quarter of the
    // constraint rows (the compliant bench ran 1.8x faster) for Bullet's
    // static behaviour. Their impulses are zeroed so that sensing, which
    // reads the manifold, does not see stale values.
    for (int k = 0; k < man->getNumContacts(); ++k) {
      btManifoldPoint& pt = man->getContactPoint(k);
      if (k == deepest) {
        pt.m_combinedContactStiffness1 *= sum_pen / max_pen;
        pt.m_combinedContactDamping1 *= rows;
      } else if (pt.getDistance() <= threshold) {
        // Recomputed from the bodies' poses by the next refresh.
        pt.m_distance1 = threshold + 1.0;
        pt.m_appliedImpulse = 0.0;
        pt.m_appliedImpulseLateral1 = 0.0;
        pt.m_appliedImpulseLateral2 = 0.0;
      }
    }
  }
}

BulletCore::BulletCore(const WorldOptions& options)
    : config(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher(std::make_unique<btCollisionDispatcher>(config.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()),
      solver(std::make_unique<btMultiBodyConstraintSolver>()),
      world(std::make_unique<MaterialWorld>(dispatcher.get(), broadphase.get(), solver.get(), config.get())) {
  world->setGravity(btVector3(0, 0, -kGravity_mps2));  // Bullet's default is -10 along y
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

Ground::Ground(const TerrainMap& terrain, const TerrainContext& context, MaterialWorld* w)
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
  // Patches and compliance need the per-point pass. Rigid ground of one
  // material does not: Bullet's own combination above is exact, and such
  // contexts step bit for bit as they did before the pass existed.
  bool compliant = !context.BaseGround().rigid();
  for (const GroundStrip& s : context.GroundStrips()) compliant = compliant || !s.material.rigid();
  if (!context.patches.empty() || compliant) world->SetGroundMaterials(body.get(), context);
}

Ground::~Ground() {
  if (world && body) {
    world->SetGroundMaterials(nullptr, TerrainContext{});
    world->removeRigidBody(body.get());
  }
}

}  // namespace tracer::sim_internal

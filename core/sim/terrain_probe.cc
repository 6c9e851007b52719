#include "core/sim/terrain_probe.h"

#include <cmath>

#include "core/common/check.h"
#include "core/sim/bullet_scene.h"

namespace tracer {

SphereRest DropProbeSphere(const TerrainMap& terrain, const TerrainContext& context, double x_m,
                           double y_m, double radius_m, const WorldOptions& options, double duration_s) {
  TRACER_CHECK(radius_m > 0.0 && duration_s > 0.0);
  sim_internal::BulletCore core(options);
  sim_internal::Ground ground(terrain, context, core.world.get());
  btSphereShape shape(radius_m);
  const double mass = 1.0;
  btVector3 inertia(0, 0, 0);
  shape.calculateLocalInertia(mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, &shape, inertia);
  const Eigen::Vector3d n = terrain.NormalAt(x_m, y_m);
  ci.m_startWorldTransform.setIdentity();
  ci.m_startWorldTransform.setOrigin(btVector3(x_m, y_m, terrain.HeightAt(x_m, y_m) + radius_m / n.z() + 0.01));
  ci.m_friction = 1.0;
  ci.m_restitution = 0.0;
  btRigidBody body(ci);
  body.setLinearFactor(btVector3(0, 0, 1));  // vertical only: no rolling down slopes
  body.setAngularFactor(btVector3(0, 0, 0));
  body.setActivationState(DISABLE_DEACTIVATION);
  body.setDamping(0.0, 0.0);
  body.setContactProcessingThreshold(options.contact_processing_threshold_m);
  core.world->addRigidBody(&body, sim_internal::kProbeGroup, sim_internal::kGroundGroup);
  const int steps = static_cast<int>(std::ceil(duration_s / options.dt_s));
  for (int i = 0; i < steps; ++i) core.world->stepSimulation(options.dt_s, 0, options.dt_s);
  SphereRest r;
  r.z_centre_m = body.getWorldTransform().getOrigin().z();
  r.speed_mps = body.getLinearVelocity().z();
  btCollisionDispatcher* d = core.dispatcher.get();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    for (int k = 0; k < man->getNumContacts(); ++k) {
      r.touching = r.touching || man->getContactPoint(k).m_appliedImpulse > 0.0;
    }
  }
  core.world->removeRigidBody(&body);
  return r;
}

}  // namespace tracer

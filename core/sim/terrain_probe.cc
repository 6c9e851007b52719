#include "core/sim/terrain_probe.h"

#include <cmath>
#include <memory>

#include "core/common/check.h"
#include "core/sim/bullet_scene.h"

namespace tracer {

namespace {

bool AnyCompliantGround(const TerrainContext& c) {
  if (!c.BaseGround().rigid()) return true;
  for (const GroundStrip& s : c.GroundStrips())
    if (!s.material.rigid()) return true;
  return false;
}

/// Probe bodies get friction 1 (the ground's μ is the contact's), no
/// restitution, no damping, and a rigid, undamped contact side like the robot.
void SetUpProbeBody(btRigidBody* body, const TerrainContext& context, const WorldOptions& options) {
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setDamping(0.0, 0.0);
  body->setContactProcessingThreshold(options.contact_processing_threshold_m);
  if (AnyCompliantGround(context)) body->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0.0);
}

}  // namespace

SphereRest DropProbeSphere(const TerrainMap& terrain, const TerrainContext& context, double x_m,
                           double y_m, double radius_m, const WorldOptions& options, double duration_s,
                           double mass_kg) {
  TRACER_CHECK(radius_m > 0.0 && duration_s > 0.0 && mass_kg > 0.0);
  sim_internal::BulletCore core(options);
  sim_internal::Ground ground(terrain, context, core.world.get());
  btSphereShape shape(radius_m);
  btVector3 inertia(0, 0, 0);
  shape.calculateLocalInertia(mass_kg, inertia);
  btRigidBody::btRigidBodyConstructionInfo ci(mass_kg, nullptr, &shape, inertia);
  const Eigen::Vector3d n = terrain.NormalAt(x_m, y_m);
  ci.m_startWorldTransform.setIdentity();
  ci.m_startWorldTransform.setOrigin(btVector3(x_m, y_m, terrain.HeightAt(x_m, y_m) + radius_m / n.z() + 0.01));
  ci.m_friction = 1.0;
  ci.m_restitution = 0.0;
  btRigidBody body(ci);
  body.setLinearFactor(btVector3(0, 0, 1));  // vertical only: no rolling down slopes
  body.setAngularFactor(btVector3(0, 0, 0));
  SetUpProbeBody(&body, context, options);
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
      const double impulse = man->getContactPoint(k).m_appliedImpulse;
      if (impulse > 0.0) {
        r.touching = true;
        ++r.loaded_points;
        r.normal_force_N += impulse / options.dt_s;
      }
    }
  }
  core.world->removeRigidBody(&body);
  return r;
}

SlideTrace SlideProbe(const TerrainMap& terrain, const TerrainContext& context, double x_m, double y_m,
                      double vx_mps, double duration_s, const WorldOptions& options, const SlideProbeBody& probe) {
  TRACER_CHECK(duration_s > 0.0 && probe.mass_kg > 0.0 && probe.radius_m > 0.0 &&
               (probe.half_size_m.array() > 0.0).all());
  sim_internal::BulletCore core(options);
  sim_internal::Ground ground(terrain, context, core.world.get());
  std::unique_ptr<btConvexInternalShape> shape;
  double half_height = probe.radius_m;
  if (probe.sphere) {
    shape = std::make_unique<btSphereShape>(probe.radius_m);
  } else {
    shape = std::make_unique<btBoxShape>(sim_internal::ToBt(probe.half_size_m));
    shape->setMargin(0.001);
    half_height = probe.half_size_m.z();
  }
  btVector3 inertia(0, 0, 0);
  shape->calculateLocalInertia(probe.mass_kg, inertia);
  btRigidBody::btRigidBodyConstructionInfo ci(probe.mass_kg, nullptr, shape.get(), inertia);
  ci.m_startWorldTransform.setIdentity();
  ci.m_startWorldTransform.setOrigin(btVector3(x_m, y_m, terrain.HeightAt(x_m, y_m) + half_height));
  ci.m_friction = 1.0;
  ci.m_restitution = 0.0;
  btRigidBody body(ci);
  body.setLinearFactor(btVector3(1, 0, 1));  // slides along x, rests on z
  body.setAngularFactor(btVector3(0, 0, 0));  // cannot roll or tip
  SetUpProbeBody(&body, context, options);
  core.world->addRigidBody(&body, sim_internal::kProbeGroup, sim_internal::kGroundGroup);
  // Settle onto the ground first (contact established, no sliding yet).
  for (int i = 0; i < 50; ++i) core.world->stepSimulation(options.dt_s, 0, options.dt_s);
  body.setLinearVelocity(btVector3(vx_mps, 0, body.getLinearVelocity().z()));
  SlideTrace out;
  const int steps = static_cast<int>(std::ceil(duration_s / options.dt_s));
  auto sample = [&](int i) {
    out.t_s.push_back(i * options.dt_s);
    out.x_m.push_back(body.getWorldTransform().getOrigin().x());
    out.vx_mps.push_back(body.getLinearVelocity().x());
  };
  sample(0);
  for (int i = 1; i <= steps; ++i) {
    core.world->stepSimulation(options.dt_s, 0, options.dt_s);
    sample(i);
  }
  core.world->removeRigidBody(&body);
  return out;
}

}  // namespace tracer

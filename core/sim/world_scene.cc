// World's Bullet scene: the robot as a btMultiBody in its bodies' CoM frames,
// its collision shapes and its joint limits, on the ground of bullet_scene.h.

#include <algorithm>
#include <memory>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "core/common/check.h"
#include "core/sim/bullet_scene.h"
#include "core/sim/world_impl.h"

namespace tracer {

using sim_internal::ToBt;

namespace {

// Box and cylinder margins: Bullet shrinks these shapes by their margin and
// rounds the edges back out; its default 0.04 m is larger than the hip motor
// cylinder's half length, so use a thin margin instead.
constexpr double kThinMargin = 0.001;

std::unique_ptr<btCollisionShape> MakeShape(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kBox: {
      auto b = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * s.box_size_m)));
      b->setMargin(kThinMargin);
      return b;
    }
    case CollisionShape::Type::kSphere:
      return std::make_unique<btSphereShape>(s.radius_m);
    case CollisionShape::Type::kCylinder: {
      auto c = std::make_unique<btCylinderShapeZ>(btVector3(s.radius_m, s.radius_m, 0.5 * s.length_m));
      c->setMargin(kThinMargin);
      return c;
    }
    case CollisionShape::Type::kCapsule:
      // btCapsuleShapeZ's "height" is the cylindrical part, like our length.
      return std::make_unique<btCapsuleShapeZ>(s.radius_m, s.length_m);
  }
  TRACER_CHECK_MSG(false, "unknown collision shape type");
  return nullptr;
}

}  // namespace

void World::Impl::DestroyScene() {
  if (core) {
    btMultiBodyDynamicsWorld* w = core->world.get();
    for (auto& c : limit_constraints) w->removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) w->removeCollisionObject(c.get());
    if (mb) w->removeMultiBody(mb.get());
  }
  limit_constraints.clear();
  colliders.clear();
  mb.reset();
  shapes.clear();
  ground.reset();
  core.reset();
}

void World::Impl::BuildScene(const Eigen::Isometry3d& T_W_B, const Eigen::VectorXd& q) {
  core = std::make_unique<sim_internal::BulletCore>(options);
  ground = std::make_unique<sim_internal::Ground>(terrain, context, core->world.get());
  AddMultiBody(T_W_B, q);
  AddColliders();
  AddJointLimits();
  // Scratch of compTreeLinkVelocities (base and links), sized once per scene.
  const int n = static_cast<int>(model.bodies().size()) - 1;
  link_omega.assign(n + 1, btVector3(0, 0, 0));
  link_vel.assign(n + 1, btVector3(0, 0, 0));
}

// The floating trunk and one revolute link per other body, posed at T_W_B
// and q, at rest.
void World::Impl::AddMultiBody(const Eigen::Isometry3d& T_W_B, const Eigen::VectorXd& q) {
  const std::vector<BodyData>& B = model.bodies();
  const int n = static_cast<int>(B.size()) - 1;
  mb = std::make_unique<btMultiBody>(n, B[0].inertial.mass_kg, ToBt(B[0].inertial.principal_moments_kgm2),
                                     /*fixedBase=*/false, /*canSleep=*/false);
  mb->setBaseWorldTransform(ToBt(T_W_B * T_L_C[0]));
  for (int i = 0; i < n; ++i) SetUpRevoluteLink(i);
  mb->finalizeMultiDof();
  // Bullet's default damping (0.04 linear and angular, applied to every link)
  // dissipates energy the meter would not see; the model may ask for some.
  mb->setLinearDamping(model.body_linear_damping());
  mb->setAngularDamping(model.body_angular_damping());
  mb->setMaxCoordinateVelocity(options.max_coordinate_velocity);
  mb->setHasSelfCollision(false);
  mb->setUseGyroTerm(true);
  for (int i = 0; i < n; ++i) {
    mb->setJointPos(i, q[i]);
    mb->setJointVel(i, 0.0);
  }
  mb->setBaseVel(btVector3(0, 0, 0));
  mb->setBaseOmega(btVector3(0, 0, 0));
  core->world->addMultiBody(mb.get());
}

// Bullet link i is body i + 1.
void World::Impl::SetUpRevoluteLink(int i) {
  const BodyData& b = model.bodies()[i + 1];
  const Eigen::Isometry3d& TpC = T_L_C[b.parent];
  const Eigen::Isometry3d& TC = T_L_C[i + 1];
  // Bullet wants, in its CoM frames: the rotation parent -> this at q = 0,
  // the axis in this frame, parent CoM -> pivot in the parent frame, and
  // pivot -> this CoM in this frame. The pivot is the joint frame origin.
  const Eigen::Matrix3d R_Cp_C0 = TpC.linear().transpose() * b.T_P_J.linear() * TC.linear();
  const Eigen::Quaterniond rot_parent_to_this(R_Cp_C0.transpose());
  const Eigen::Vector3d axis_C = TC.linear().transpose() * b.axis_L;
  const Eigen::Vector3d e_Cp = TpC.linear().transpose() * (b.T_P_J.translation() - TpC.translation());
  const Eigen::Vector3d d_C = TC.linear().transpose() * TC.translation();
  mb->setupRevolute(i, b.inertial.mass_kg, ToBt(b.inertial.principal_moments_kgm2), b.parent - 1,
                    ToBt(rot_parent_to_this.normalized()), ToBt(axis_C), ToBt(e_Cp), ToBt(d_C),
                    /*disableParentCollision=*/true);
}

// One collider per body that has collision shapes, colliding with the
// ground only.
void World::Impl::AddColliders() {
  btMultiBodyDynamicsWorld* w = core->world.get();
  const std::vector<BodyData>& B = model.bodies();
  const int n = static_cast<int>(B.size()) - 1;
  colliders.clear();
  colliders.resize(n + 1);
  for (int bi = 0; bi <= n; ++bi) {
    if (B[bi].shapes.empty()) continue;
    colliders[bi] = AttachCollider(bi);
  }
  // Colliders must be posed before they enter the broadphase.
  mb->forwardKinematics(scratch_q, scratch_v);
  mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
  for (auto& c : colliders) {
    if (c) w->addCollisionObject(c.get(), sim_internal::kRobotGroup, sim_internal::kGroundGroup);
  }
  colliders.erase(std::remove(colliders.begin(), colliders.end(), nullptr), colliders.end());
}

// The compound of body bi's shapes (in its CoM frame), as the collider of
// the trunk (bi = 0) or of Bullet link bi - 1. The shapes are kept in `shapes`.
std::unique_ptr<btMultiBodyLinkCollider> World::Impl::AttachCollider(int bi) {
  // Without a dynamic AABB tree: a body has one to three children.
  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false);
  for (const CollisionShape& s : model.bodies()[bi].shapes) {
    std::unique_ptr<btCollisionShape> child = MakeShape(s);
    compound->addChildShape(ToBt(Eigen::Isometry3d(T_L_C[bi].inverse() * s.T_L_S)), child.get());
    shapes.push_back(std::move(child));
  }
  auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), bi - 1);
  col->setCollisionShape(compound.get());
  shapes.push_back(std::move(compound));
  col->setFriction(1.0);
  col->setRestitution(0.0);
  col->setRollingFriction(0.0);
  col->setSpinningFriction(0.0);
  col->setActivationState(DISABLE_DEACTIVATION);
  col->setContactProcessingThreshold(options.contact_processing_threshold_m);
  if (context.contact_stiffness_Npm > 0.0) {
    // Contact stiffness combines in series and damping adds: make the
    // robot side rigid and undamped so the ground's figures hold exactly.
    col->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0.0);
  }
  if (bi == 0) {
    mb->setBaseCollider(col.get());
  } else {
    mb->getLink(bi - 1).m_collider = col.get();
  }
  return col;
}

// Joint limits are not enforced by btMultiBody itself.
void World::Impl::AddJointLimits() {
  btMultiBodyDynamicsWorld* w = core->world.get();
  for (int j = 0; j < model.num_joints(); ++j) {
    const JointLimits& l = model.joint(j).limits;
    if (!l.has_position_limits) continue;
    auto c = std::make_unique<btMultiBodyJointLimitConstraint>(mb.get(), j, l.lower_rad, l.upper_rad);
    c->finalizeMultiDof();
    w->addMultiBodyConstraint(c.get());
    limit_constraints.push_back(std::move(c));
  }
}

}  // namespace tracer

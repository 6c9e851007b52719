#include "core/sim/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/model/rotation.h"
#include "core/sim/bullet_scene.h"
#include "core/sim/world_impl.h"

namespace tracer {

using sim_internal::FootContactSum;
using sim_internal::ToBt;
using sim_internal::ToEigen;

namespace {

// A manifold point on the calf counts as a foot contact when it lies within
// this distance of the foot sphere surface (the shin capsule stops ~7 cm away).
constexpr double kFootPointTolerance_m = 0.005;

/// Height of a sphere centre of radius r resting on the terrain over (x, y),
/// sampled over the disc under it (exact for flat ground, within a small
/// fraction of a millimetre on our grids).
double SphereRestCentreZ(const TerrainMap& t, double x, double y, double r) {
  if (t.is_flat()) return r;
  double z = t.HeightAt(x, y) + r;
  constexpr int kRings = 4, kAngles = 16;
  for (int i = 1; i <= kRings; ++i) {
    const double d = r * i / kRings;
    const double lift = std::sqrt(std::max(0.0, r * r - d * d));
    for (int k = 0; k < kAngles; ++k) {
      const double a = 2.0 * M_PI * k / kAngles;
      z = std::max(z, t.HeightAt(x + d * std::cos(a), y + d * std::sin(a)) + lift);
    }
  }
  return z;
}

bool AllFinite(const RobotState& s, std::string* what) {
  auto bad = [&](const char* w) {
    *what = w;
    return false;
  };
  if (!s.p_W_base_m.allFinite()) return bad("base position");
  if (!s.q_WB.coeffs().allFinite()) return bad("base orientation");
  if (!s.v_W_base_mps.allFinite()) return bad("base linear velocity");
  if (!s.w_W_base_radps.allFinite()) return bad("base angular velocity");
  for (Eigen::Index j = 0; j < s.q_rad.size(); ++j) {
    if (!std::isfinite(s.q_rad[j])) {
      *what = "joint " + std::to_string(j) + " position";
      return false;
    }
    if (!std::isfinite(s.qd_radps[j])) {
      *what = "joint " + std::to_string(j) + " velocity";
      return false;
    }
  }
  return true;
}

void ValidateOptions(const WorldOptions& o) {
  auto fail = [](const std::string& w) { throw InputError("world options: " + w); };
  if (!(o.dt_s > 0.0) || !(o.dt_s <= 0.02)) fail("dt_s must be in (0, 0.02]");
  if (o.solver_iterations < 1) fail("solver_iterations must be >= 1");
  if (!(o.contact_erp >= 0.0 && o.contact_erp <= 1.0)) fail("contact_erp must be in [0, 1]");
  if (!(o.joint_limit_erp >= 0.0 && o.joint_limit_erp <= 1.0)) fail("joint_limit_erp must be in [0, 1]");
  if (!(o.max_coordinate_velocity > 0.0)) fail("max_coordinate_velocity must be > 0");
  if (!(o.contact_processing_threshold_m >= 0.0)) fail("contact_processing_threshold_m must be >= 0");
  if (!(o.contact_force_threshold_N >= 0.0)) fail("contact_force_threshold_N must be >= 0");
  if (o.established_contact_steps < 1) fail("established_contact_steps must be >= 1");
}

/// One manifold point as it acts on the robot.
struct RobotContactPoint {
  Eigen::Vector3d n;  // contact normal, pushing the robot
  Eigen::Vector3d f;  // force on the robot (N)
  Eigen::Vector3d p;  // point on the robot's surface
  double lambda;      // normal force (N)
};

RobotContactPoint OnRobot(const btManifoldPoint& pt, bool robot_is_a, double inv_dt) {
  // Bullet pushes body A along +normalWorldOnB; friction impulses act
  // on A along the lateral directions. Flip both when the robot is B.
  const double sign = robot_is_a ? 1.0 : -1.0;
  RobotContactPoint c;
  c.n = sign * ToEigen(pt.m_normalWorldOnB);
  c.f = sign * inv_dt *
        (pt.m_appliedImpulse * ToEigen(pt.m_normalWorldOnB) + pt.m_appliedImpulseLateral1 * ToEigen(pt.m_lateralFrictionDir1) +
         pt.m_appliedImpulseLateral2 * ToEigen(pt.m_lateralFrictionDir2));
  c.p = ToEigen(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
  c.lambda = pt.m_appliedImpulse * inv_dt;
  return c;
}

}  // namespace

Eigen::Isometry3d World::Impl::LinkPose_W(int link) const {
  if (link < 0) return ToEigen(mb->getBaseWorldTransform());
  return ToEigen(mb->getLink(link).m_cachedWorldTransform);
}

void World::Impl::UpdateTruth() {
  const Eigen::Vector3d p_W_C0 = ToEigen(mb->getBasePos());
  const Eigen::Quaterniond q_W_C0 = ToEigen(mb->getWorldToBaseRot()).conjugate();
  const Eigen::Matrix3d R_W_B = q_W_C0.toRotationMatrix() * T_L_C[0].linear().transpose();
  const Eigen::Vector3d p_W_B = p_W_C0 - R_W_B * T_L_C[0].translation();
  const Eigen::Vector3d w_W = ToEigen(mb->getBaseOmega());
  truth.t_s = t_s;
  truth.p_W_base_m = p_W_B;
  truth.q_WB = Eigen::Quaterniond(R_W_B).normalized();
  truth.w_W_base_radps = w_W;
  truth.v_W_base_mps = ToEigen(mb->getBaseVel()) + w_W.cross(p_W_B - p_W_C0);
  const int nj = model.num_joints();
  truth.q_rad.resize(nj);
  truth.qd_radps.resize(nj);
  for (int j = 0; j < nj; ++j) {
    truth.q_rad[j] = mb->getJointPos(j);
    truth.qd_radps[j] = mb->getJointVel(j);
  }
  for (int leg = 0; leg < 4; ++leg) truth.foot_contact[leg] = feet[leg].contact;
}

// Foot forces, contact points and slip from this step's contact manifolds;
// contacts of the trunk and of other links go to body_contacts.
void World::Impl::UpdateSensing() {
  const std::array<Eigen::Vector3d, 4> p_W_foot = FootCentres_W();
  std::array<FootContactSum, 4> sums;
  SumContacts(p_W_foot, &sums);
  // Link velocities (for the slip) only when some foot carries a force:
  // computing them is a pass over the whole tree.
  const bool need_vel =
      std::any_of(sums.begin(), sums.end(), [](const FootContactSum& a) { return a.lambda > 0.0; });
  if (need_vel) mb->compTreeLinkVelocities(link_omega.data(), link_vel.data());
  for (int leg = 0; leg < 4; ++leg) SenseFoot(leg, sums[leg], p_W_foot[leg]);
}

std::array<Eigen::Vector3d, 4> World::Impl::FootCentres_W() const {
  std::array<Eigen::Vector3d, 4> p_W_foot;
  for (int leg = 0; leg < 4; ++leg) {
    const int link = model.leg(leg).foot_body - 1;
    p_W_foot[leg] = LinkPose_W(link) * p_C_foot[leg];
  }
  return p_W_foot;
}

// Every robot-ground point that carried an impulse this step: near a foot
// sphere it is that foot's, otherwise a trunk or other-link contact.
void World::Impl::SumContacts(const std::array<Eigen::Vector3d, 4>& p_W_foot, std::array<FootContactSum, 4>* sums) {
  body_contacts = BodyContacts{};
  const double inv_dt = 1.0 / options.dt_s;
  btCollisionDispatcher* d = core->dispatcher.get();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    const auto* c0 = btMultiBodyLinkCollider::upcast(man->getBody0());
    const auto* c1 = btMultiBodyLinkCollider::upcast(man->getBody1());
    if ((c0 == nullptr) == (c1 == nullptr)) continue;  // robot-robot cannot happen; probe-ground is not ours
    const bool robot_is_a = c0 != nullptr;
    const int link = robot_is_a ? c0->m_link : c1->m_link;
    const int leg = link >= 0 ? leg_of_link[link] : -1;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (!(pt.m_appliedImpulse > 0.0)) continue;
      const RobotContactPoint c = OnRobot(pt, robot_is_a, inv_dt);
      if (leg >= 0 && (c.p - p_W_foot[leg]).norm() <= model.leg(leg).foot_radius_m + kFootPointTolerance_m) {
        FootContactSum& a = (*sums)[leg];
        a.lambda += c.lambda;
        a.f += c.f;
        a.n += c.lambda * c.n;
        a.p += c.lambda * c.p;
      } else if (link < 0) {
        body_contacts.trunk = true;
      } else {
        ++body_contacts.other_links;
      }
    }
  }
}

void World::Impl::SenseFoot(int leg, const FootContactSum& sum, const Eigen::Vector3d& p_W_foot) {
  FootSensing& fs = feet[leg];
  fs.p_W_foot_m = p_W_foot;
  fs.normal_force_N = sum.lambda;
  fs.f_W_N = sum.f;
  fs.contact = sum.lambda >= options.contact_force_threshold_N && sum.lambda > 0.0;
  fs.contact_steps = fs.contact ? fs.contact_steps + 1 : 0;
  fs.established = fs.contact && fs.contact_steps >= options.established_contact_steps;
  fs.v_W_slip_mps.setZero();
  fs.slip_speed_mps = 0.0;
  if (sum.lambda > 0.0) {
    fs.n_W = sum.n.normalized();
    fs.p_W_contact_m = sum.p / sum.lambda;
  } else {
    fs.n_W = Eigen::Vector3d::UnitZ();
    fs.p_W_contact_m = p_W_foot - model.leg(leg).foot_radius_m * Eigen::Vector3d::UnitZ();
  }
  if (fs.contact) {
    fs.v_W_slip_mps = SlipVelocity_W(leg, fs);
    if (fs.established) fs.slip_speed_mps = fs.v_W_slip_mps.norm();
  }
}

// Tangential velocity of the foot link's material point at the contact point
// (needs compTreeLinkVelocities of this step).
Eigen::Vector3d World::Impl::SlipVelocity_W(int leg, const FootSensing& fs) const {
  const int link = model.leg(leg).foot_body - 1;
  const Eigen::Isometry3d T = LinkPose_W(link);
  // compTreeLinkVelocities: CoM velocity and angular velocity in link axes.
  const Eigen::Vector3d w_W = T.linear() * ToEigen(link_omega[link + 1]);
  const Eigen::Vector3d v_W = T.linear() * ToEigen(link_vel[link + 1]) + w_W.cross(fs.p_W_contact_m - T.translation());
  return v_W - v_W.dot(fs.n_W) * fs.n_W;
}

void World::Impl::UpdateEstimate() {
  estimate = truth;
  const StateNoiseOptions& n = options.state_noise;
  if (!n.enabled) return;
  auto gauss3 = [&](double s) {
    const double a = noise_rng.Normal(), b = noise_rng.Normal(), c = noise_rng.Normal();
    return Eigen::Vector3d(s * a, s * b, s * c);
  };
  estimate.p_W_base_m += gauss3(n.position_m);
  const Eigen::Vector3d dtheta = gauss3(n.orientation_rad);
  if (dtheta.norm() > 0.0) {
    estimate.q_WB = (Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized())) * truth.q_WB).normalized();
  }
  estimate.v_W_base_mps += gauss3(n.linear_velocity_mps);
  estimate.w_W_base_radps += gauss3(n.angular_velocity_radps);
  for (Eigen::Index j = 0; j < estimate.q_rad.size(); ++j) {
    estimate.q_rad[j] += n.joint_position_rad * noise_rng.Normal();
    estimate.qd_radps[j] += n.joint_velocity_radps * noise_rng.Normal();
  }
}

void World::Impl::CheckFinite() {
  std::string what;
  if (AllFinite(truth, &what)) return;
  finite = false;
  std::ostringstream os;
  os << "non-finite " << what << " at t = " << t_s << " s (step " << steps << ")";
  non_finite_reason = os.str();
  if (on_non_finite) on_non_finite(NonFiniteEvent{t_s, what});
}

// ---------------------------------------------------------------------------

World::World(const RobotModel& model, const TerrainContext& context, const WorldOptions& options) {
  ValidateOptions(options);
  impl_ = std::make_unique<Impl>(model, context, options);
  Impl& m = *impl_;
  const auto& B = m.model.bodies();
  m.T_L_C.resize(B.size());
  for (std::size_t b = 0; b < B.size(); ++b) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = B[b].inertial.R_L_P;
    T.translation() = B[b].inertial.p_L_com_m;
    m.T_L_C[b] = T;
  }
  m.leg_of_link.assign(B.size() - 1, -1);
  for (int leg = 0; leg < 4; ++leg) {
    const LegData& l = m.model.leg(leg);
    m.leg_of_link[l.foot_body - 1] = leg;
    m.p_C_foot[leg] = m.T_L_C[l.foot_body].inverse() * l.p_L_foot_m;
  }
  m.meter.tau_commanded_Nm = Eigen::VectorXd::Zero(m.model.num_joints());
  m.meter.tau_applied_Nm = Eigen::VectorXd::Zero(m.model.num_joints());
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::Reset(const Eigen::Vector3d& p_W_base_m, double yaw_rad, const Eigen::VectorXd& q_rad) {
  Impl& m = *impl_;
  TRACER_CHECK_MSG(q_rad.size() == m.model.num_joints(),
                   "World::Reset: expected " << m.model.num_joints() << " joint positions, got " << q_rad.size());
  TRACER_CHECK_MSG(q_rad.allFinite() && p_W_base_m.allFinite() && std::isfinite(yaw_rad),
                   "World::Reset: non-finite input");
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_B.translation() = Eigen::Vector3d(p_W_base_m.x(), p_W_base_m.y(), 0.0);
  double z = -std::numeric_limits<double>::infinity();
  for (int leg = 0; leg < 4; ++leg) {
    const LegData& l = m.model.leg(leg);
    const Eigen::Vector3d q_leg(q_rad[l.joints[0]], q_rad[l.joints[1]], q_rad[l.joints[2]]);
    const Eigen::Vector3d p = T_W_B * m.model.FootPosition_B(leg, q_leg);
    z = std::max(z, SphereRestCentreZ(m.terrain, p.x(), p.y(), l.foot_radius_m) - p.z());
  }
  T_W_B.translation().z() = z + p_W_base_m.z();

  m.DestroyScene();
  m.BuildScene(T_W_B, q_rad);
  m.reset_done = true;
  m.t_s = 0.0;
  m.steps = 0;
  m.finite = true;
  m.non_finite_reason.clear();
  m.feet = {};
  m.body_contacts = {};
  m.meter.tau_commanded_Nm.setZero();
  m.meter.tau_applied_Nm.setZero();
  m.meter.mechanical_power_W = m.meter.abs_work_J = 0.0;
  m.meter.n_torque_clipped = m.meter.n_speed_clipped = 0;
  m.noise_rng = SplitMix64(m.options.state_noise.seed);
  m.UpdateTruth();
  m.UpdateSensing();
  m.UpdateTruth();  // foot_contact flags
  m.UpdateEstimate();
}

void World::SetBaseVelocity(const Eigen::Vector3d& v_W_mps, const Eigen::Vector3d& w_W_radps) {
  Impl& m = *impl_;
  TRACER_CHECK_MSG(m.reset_done, "World::SetBaseVelocity before Reset");
  TRACER_CHECK_MSG(v_W_mps.allFinite() && w_W_radps.allFinite(), "World::SetBaseVelocity: non-finite input");
  const Eigen::Vector3d p_com = ToEigen(m.mb->getBasePos());
  m.mb->setBaseVel(ToBt(Eigen::Vector3d(v_W_mps + w_W_radps.cross(p_com - m.truth.p_W_base_m))));
  m.mb->setBaseOmega(ToBt(w_W_radps));
  m.UpdateTruth();
  m.UpdateEstimate();
}

void World::Step(const JointTorques& u) {
  Impl& m = *impl_;
  TRACER_CHECK_MSG(m.reset_done, "World::Step before Reset");
  TRACER_CHECK_MSG(m.finite, "World::Step on a non-finite state: " << m.non_finite_reason);
  const int nj = m.model.num_joints();
  TRACER_CHECK_MSG(u.tau_Nm.size() == nj, "World::Step: expected " << nj << " torques, got " << u.tau_Nm.size());
  TRACER_CHECK_MSG(u.tau_Nm.allFinite(), "World::Step: non-finite torque " << u.tau_Nm.transpose());

  StepMeter& meter = m.meter;
  meter.tau_commanded_Nm = u.tau_Nm;
  meter.n_torque_clipped = meter.n_speed_clipped = 0;
  for (int j = 0; j < nj; ++j) {
    const JointLimits& l = m.model.joint(j).limits;
    double tau = u.tau_Nm[j];
    if (std::abs(tau) > l.effort_Nm) {
      tau = std::copysign(l.effort_Nm, tau);
      ++meter.n_torque_clipped;
    }
    // A motor at its speed limit cannot push harder in that direction (its
    // back-EMF eats the voltage); braking torque remains available.
    const double qd = m.mb->getJointVel(j);
    if ((qd >= l.velocity_radps && tau > 0.0) || (qd <= -l.velocity_radps && tau < 0.0)) {
      tau = 0.0;
      ++meter.n_speed_clipped;
    }
    meter.tau_applied_Nm[j] = tau;
    // addJointTorque accumulates and Bullet clears it after every step.
    m.mb->addJointTorque(j, tau - l.damping_Nmsprad * qd);
  }
  // maxSubSteps = 0: exactly one step of dt, no interpolation accumulator.
  m.core->world->stepSimulation(m.options.dt_s, 0, m.options.dt_s);
  m.t_s = static_cast<double>(++m.steps) * m.options.dt_s;

  m.UpdateTruth();
  m.CheckFinite();
  if (!m.finite) return;
  m.UpdateSensing();
  m.UpdateTruth();  // foot_contact flags from this step's sensing
  double power = 0.0;
  for (int j = 0; j < nj; ++j) power += std::abs(meter.tau_applied_Nm[j] * m.truth.qd_radps[j]);
  meter.mechanical_power_W = power;
  meter.abs_work_J = power * m.options.dt_s;
  m.UpdateEstimate();
}

RobotState World::State() const { return impl_->estimate; }
RobotState World::TrueState() const { return impl_->truth; }
const std::array<FootSensing, 4>& World::Feet() const { return impl_->feet; }
const BodyContacts& World::body_contacts() const { return impl_->body_contacts; }
const StepMeter& World::LastStep() const { return impl_->meter; }
Eigen::Vector3d World::RollPitchYaw() const { return tracer::RollPitchYaw(impl_->truth.q_WB); }
double World::time_s() const { return impl_->t_s; }
std::int64_t World::step_count() const { return impl_->steps; }
double World::dt_s() const { return impl_->options.dt_s; }
const TerrainMap& World::terrain() const { return impl_->terrain; }
const TerrainContext& World::context() const { return impl_->context; }
const RobotModel& World::model() const { return impl_->model; }
const WorldOptions& World::options() const { return impl_->options; }
bool World::state_finite() const { return impl_->finite; }
const std::string& World::non_finite_reason() const { return impl_->non_finite_reason; }
void World::SetNonFiniteCallback(std::function<void(const NonFiniteEvent&)> callback) {
  impl_->on_non_finite = std::move(callback);
}

}  // namespace tracer

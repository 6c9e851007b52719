// Ground patches and compliance in the physics: friction and stiffness of a
// patch apply exactly in its strip, compliant ground follows the spring law,
// a robot standing on soft ground stays within the sinkage bound, and worlds
// with and without patches do not affect each other.

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/terrain_probe.h"
#include "core/sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace tracer {
namespace {

constexpr double kG = 9.81;

TerrainContext IceStrip(const std::string& type) {
  TerrainContext c;
  c.name = "ice";
  c.terrain.type = type;  // "flat": Bullet's plane; "slope" (0 rad): a level heightfield
  c.terrain.size_x_m = 6.0;
  c.terrain.size_y_m = 2.0;
  c.friction = 0.8;
  GroundPatch ice;
  ice.x_from_m = 1.0;
  ice.x_to_m = 2.0;
  ice.friction = 0.1;
  c.patches = {ice};
  return c;
}

/// Mean deceleration (-dv/dt, least squares) over the samples whose box
/// centre lies in [x_lo, x_hi] while the box still slides faster than 5 cm/s.
double Deceleration(const SlideTrace& s, double x_lo, double x_hi, int* samples) {
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.x_m[i] < x_lo || s.x_m[i] > x_hi || s.vx_mps[i] < 0.05) continue;
    st += s.t_s[i];
    sv += s.vx_mps[i];
    stt += s.t_s[i] * s.t_s[i];
    stv += s.t_s[i] * s.vx_mps[i];
    ++n;
  }
  *samples = n;
  if (n < 2) return NAN;
  return -(n * stv - st * sv) / (n * stt - st * st);
}

/// Decelerations of a probe launched before the ice strip [1, 2): before
/// it, on it and beyond it.
struct Crossing {
  double before = NAN, ice = NAN, after = NAN;
};

Crossing CrossTheStrip(const TerrainContext& c, const SlideProbeBody& probe) {
  const TerrainMap t = TerrainMap::FromContext(c);
  // Entirely inside a region when the centre is this far from its edges.
  const double half = (probe.sphere ? 0.0 : probe.half_size_m.x()) + 0.005;
  // Context μ, then the ice, then the context μ again beyond the strip
  // (it leaves the strip at about 1.8 m/s).
  const SlideTrace s = SlideProbe(t, c, 0.5, 0.0, 3.6, 1.6, {}, probe);
  Crossing x;
  int n_before = 0, n_ice = 0, n_after = 0;
  x.before = Deceleration(s, 0.5, 1.0 - half, &n_before);
  x.ice = Deceleration(s, 1.0 + half, 2.0 - half, &n_ice);
  x.after = Deceleration(s, 2.0 + half, 5.0, &n_after);
  EXPECT_GE(n_before, 10);
  EXPECT_GE(n_ice, 50);
  EXPECT_GE(n_after, 10);
  return x;
}

TEST(GroundMaterialTest, PatchFrictionSetsTheSlidingDecelerationExactlyInsideItsStrip) {
  // On Bullet's plane a sliding box (four corner points) and a sphere (one
  // point, like the robot's feet) decelerate at exactly μ g.
  SlideProbeBody box;
  box.sphere = false;
  for (const SlideProbeBody& probe : {box, SlideProbeBody{}}) {
    const Crossing x = CrossTheStrip(IceStrip("flat"), probe);
    EXPECT_NEAR(x.before, 0.8 * kG, 0.01 * 0.8 * kG) << "sphere " << probe.sphere;
    EXPECT_NEAR(x.ice, 0.1 * kG, 0.01 * 0.1 * kG) << "sphere " << probe.sphere;
    EXPECT_NEAR(x.after, 0.8 * kG, 0.01 * 0.8 * kG) << "sphere " << probe.sphere;
    // Launched inside the strip, it stops inside: v0^2 / (2 μ g).
    const SlideTrace in = SlideProbe(TerrainMap::Flat(), IceStrip("flat"), 1.1, 0.3, 1.0, 1.5, {}, probe);
    EXPECT_NEAR(in.x_m.back() - in.x_m.front(), 1.0 / (2 * 0.1 * kG), 0.005);
    EXPECT_LT(std::abs(in.vx_mps.back()), 1e-3);
  }
}

TEST(GroundMaterialTest, OnAHeightfieldAPatchActsExactlyLikeThatGroundEverywhere) {
  // On a heightfield a sliding sphere also touches neighbouring triangles
  // and decelerates faster than μ g (by 3-50 %, speed dependent: Bullet,
  // see docs/simulation.md "Known limits"), so compare with the same ground
  // without patches: inside the strip the trajectory is bit for bit that on
  // ice everywhere, outside it that on the context's ground everywhere.
  const TerrainContext c = IceStrip("slope");
  TerrainContext all_ice = c, no_ice = c;
  all_ice.patches.clear();
  all_ice.friction = 0.1;
  no_ice.patches.clear();
  const TerrainMap t = TerrainMap::FromContext(c);
  auto same_until = [](const SlideTrace& a, const SlideTrace& b, double x_max) {
    int n = 0;
    for (std::size_t i = 0; i < a.t_s.size() && a.x_m[i] < x_max; ++i, ++n) {
      if (a.x_m[i] != b.x_m[i] || a.vx_mps[i] != b.vx_mps[i]) return -1;
    }
    return n;
  };
  const SlideTrace in = SlideProbe(t, c, 1.1, 0.2, 1.0, 1.2);  // stops inside the strip
  const SlideTrace in_ref = SlideProbe(t, all_ice, 1.1, 0.2, 1.0, 1.2);
  EXPECT_EQ(same_until(in, in_ref, 2.0), static_cast<int>(in.t_s.size()));
  EXPECT_GT(in.x_m.back(), 1.5);
  EXPECT_LT(in.x_m.back(), 1.7);
  const SlideTrace beyond = SlideProbe(t, c, 2.05, -0.3, 1.5, 0.5);  // beyond the strip
  const SlideTrace beyond_ref = SlideProbe(t, no_ice, 2.05, -0.3, 1.5, 0.5);
  EXPECT_EQ(same_until(beyond, beyond_ref, 10.0), static_cast<int>(beyond.t_s.size()));
  // Crossing into the strip: the same until the contact point reaches x = 1
  // (the sphere centre is above it), different after.
  const SlideTrace cross = SlideProbe(t, c, 0.5, 0.0, 3.6, 1.0);
  const SlideTrace cross_ref = SlideProbe(t, no_ice, 0.5, 0.0, 3.6, 1.0);
  EXPECT_GT(same_until(cross, cross_ref, 0.995), 50);
  EXPECT_GT(cross.x_m.back(), cross_ref.x_m.back() + 0.3);
  int n = 0;
  EXPECT_GT(Deceleration(cross, 1.005, 1.995, &n), 0.1 * kG);
  EXPECT_LT(Deceleration(cross, 1.005, 1.995, &n), 1.6 * 0.1 * kG);
  EXPECT_GT(n, 100);
}

TEST(GroundMaterialTest, WithoutPatchesTheContextFrictionHoldsEverywhere) {
  TerrainContext c = IceStrip("flat");
  c.patches.clear();
  SlideProbeBody box;
  box.sphere = false;
  const SlideTrace s = SlideProbe(TerrainMap::FromContext(c), c, 1.1, 0.0, 3.0, 0.5, {}, box);
  int n = 0;
  EXPECT_NEAR(Deceleration(s, -10, 10, &n), 0.8 * kG, 0.01 * 0.8 * kG);
  EXPECT_GE(n, 100);
}

TEST(GroundMaterialTest, CompliantGroundFollowsTheSpringLaw) {
  // One contact point (a sphere on Bullet's plane): sinkage m g / k.
  for (double k : {2e3, 2e4, 2e5}) {
    for (double m : {1.0, 3.8}) {
      TerrainContext c = test::FlatContext();
      c.contact_stiffness_Npm = k;
      c.contact_damping_Nspm = 2.0 * std::sqrt(k * m);
      const SphereRest r = DropProbeSphere(TerrainMap::Flat(), c, 0.0, 0.0, 0.022, {}, 1.5, m);
      EXPECT_EQ(r.loaded_points, 1);
      EXPECT_NEAR(0.022 - r.z_centre_m, m * kG / k, 0.005 * m * kG / k) << "k " << k << " m " << m;
      EXPECT_NEAR(r.normal_force_N, m * kG, 1e-3 * m * kG);
    }
  }
}

TEST(GroundMaterialTest, PatchCompliancePreservesTheSpringLawOnlyInsideItsStrip) {
  TerrainContext c = test::FlatContext();
  GroundPatch mud;
  mud.x_from_m = 1.0;
  mud.x_to_m = 2.0;
  mud.contact_stiffness_Npm = 2e3;
  mud.contact_damping_Nspm = 90.0;
  c.patches = {mud};
  const TerrainMap t = TerrainMap::Flat();
  const double m = 2.0, sink = m * kG / 2e3;
  EXPECT_NEAR(0.022 - DropProbeSphere(t, c, 1.5, 0.0, 0.022, {}, 1.5, m).z_centre_m, sink, 0.005 * sink);
  EXPECT_NEAR(0.022 - DropProbeSphere(t, c, 1.03, 4.0, 0.022, {}, 1.5, m).z_centre_m, sink, 0.005 * sink);
  // Outside: rigid ground, which yields a fraction of a millimetre.
  EXPECT_LT(std::abs(0.022 - DropProbeSphere(t, c, 0.97, 0.0, 0.022, {}, 1.5, m).z_centre_m), 2e-4);
  EXPECT_LT(std::abs(0.022 - DropProbeSphere(t, c, 2.03, 0.0, 0.022, {}, 1.5, m).z_centre_m), 2e-4);
}

TEST(GroundMaterialTest, OnAHeightfieldCompliantGroundIsStifferThanTheSpringLawNeverSofter) {
  // Bullet's stiffness is per manifold point. A sphere sunk into a
  // heightfield touches several triangles (up to four points), each a
  // spring k, so it sinks less than m g / k (docs/simulation.md,
  // "Compliance"); the world solves them as one point carrying their summed
  // stiffness. The sinkage bound, built on m g / k, is an upper bound on
  // every family.
  TerrainContext c;
  c.name = "soft_grid";
  c.terrain.type = "slope";  // 0 rad: a level grid
  c.terrain.size_x_m = c.terrain.size_y_m = 2.0;
  c.contact_stiffness_Npm = 2e3;
  const TerrainMap t = TerrainMap::FromContext(c);
  int stiffer = 0;
  for (double m : {1.0, 3.8}) {
    c.contact_damping_Nspm = 2.0 * std::sqrt(2e3 * m);
    for (double x : {0.0, 0.013, 0.21}) {
      const SphereRest r = DropProbeSphere(t, c, x, x + 0.007, 0.022, {}, 1.5, m);
      const double spring = m * kG / 2e3, sink = 0.022 - r.z_centre_m;
      EXPECT_GT(sink, 0.2 * spring) << m << " kg at " << x;
      EXPECT_LT(sink, 1.02 * spring) << m << " kg at " << x;
      EXPECT_EQ(r.loaded_points, 1);  // one solver point per contact
      EXPECT_NEAR(r.normal_force_N, m * kG, 0.02 * m * kG);
      stiffer += sink < 0.8 * spring;
    }
  }
  EXPECT_GE(stiffer, 4);
}

struct StandStats {
  double max_depth_m = 0.0;     // worst foot below the rigid surface, over the whole run
  double mean_depth_m = 0.0;    // over all feet, last second
  double max_excess_m = 1e9;    // min over steps and feet of (bound - depth); negative = exceeded
  double max_tilt_rad = 0.0;
};

StandStats StandOn(const TerrainContext& c, double seconds) {
  const RobotModel& go2 = test::Go2();
  World w(go2, c);
  w.Reset(Eigen::Vector3d::Zero(), 0.0, go2.home_q_rad());
  const int steps = static_cast<int>(std::lround(seconds / w.dt_s()));
  const int last = static_cast<int>(std::lround(1.0 / w.dt_s()));
  StandStats s;
  int n = 0;
  for (int i = 0; i < steps; ++i) {
    w.Step(test::StandTorques(w, w.TrueState(), go2.home_q_rad()));
    for (int leg = 0; leg < 4; ++leg) {
      const Eigen::Vector3d& p = w.Feet()[leg].p_W_foot_m;
      const double depth = w.terrain().HeightAt(p.x(), p.y()) - (p.z() - go2.foot_radius_m(leg));
      const double bound = w.context().StaticSinkageBoundAt_m(p.x(), p.y(), w.model().total_mass_kg());
      s.max_depth_m = std::max(s.max_depth_m, depth);
      s.max_excess_m = std::min(s.max_excess_m, bound - depth);
      if (i >= steps - last) {
        s.mean_depth_m += depth;
        ++n;
      }
    }
    s.max_tilt_rad = std::max(s.max_tilt_rad, w.RollPitchYaw().head<2>().cwiseAbs().maxCoeff());
  }
  s.mean_depth_m /= n;
  return s;
}

TEST(GroundMaterialTest, RobotStandingOnSoftGroundStaysWithinTheSinkageBound) {
  const double k = 2e3;
  const double per_foot = test::Go2().total_mass_kg() * kG / 4.0 / k;  // static F / k, 1.86 cm
  auto soft = [&](TerrainContext c, double d) {
    c.contact_stiffness_Npm = k;
    c.contact_damping_Nspm = d;
    return c;
  };
  TerrainContext grid;
  grid.name = "grid";
  grid.terrain.type = "slope";
  grid.terrain.size_x_m = grid.terrain.size_y_m = 3.0;
  TerrainContext perlin = test::PerlinContext(2);
  perlin.terrain.size_x_m = perlin.terrain.size_y_m = 3.0;
  TerrainContext patch = test::FlatContext();  // rigid, but a soft patch under the start
  GroundPatch mud;
  mud.x_from_m = -1.0;
  mud.x_to_m = 1.0;
  mud.contact_stiffness_Npm = k;
  patch.patches = {mud};
  for (double d : {0.0, 100.0}) {
    const StandStats plane = StandOn(soft(test::FlatContext(), d), 3.0);
    EXPECT_GE(plane.max_excess_m, 0.0) << "plane, d " << d << ": depth " << plane.max_depth_m;
    EXPECT_NEAR(plane.mean_depth_m, per_foot, 0.03 * per_foot) << "plane, d " << d;  // one point per foot: F / k
    EXPECT_LT(plane.max_tilt_rad, 0.05);
    for (const TerrainContext& c : {soft(grid, d), soft(perlin, d)}) {
      const StandStats s = StandOn(c, 3.0);
      EXPECT_GE(s.max_excess_m, 0.0) << c.name << ", d " << d << ": depth " << s.max_depth_m;
      EXPECT_LT(s.mean_depth_m, 1.05 * per_foot) << c.name;  // several points per foot: stiffer
      EXPECT_GT(s.mean_depth_m, 0.3 * per_foot) << c.name;
      EXPECT_LT(s.max_tilt_rad, 0.05);
    }
    mud.contact_damping_Nspm = d;
    patch.patches = {mud};
    const StandStats p = StandOn(patch, 3.0);
    EXPECT_GE(p.max_excess_m, 0.0) << "patch, d " << d;
    EXPECT_NEAR(p.mean_depth_m, per_foot, 0.03 * per_foot) << "patch, d " << d;
  }
  // The bound is what the episode engine adds to its fixed 5 cm: the Go2's
  // weight on two feet, times two, at 2e3 N/m: 7.5 cm.
  EXPECT_NEAR(soft(test::FlatContext(), 0.0).StaticSinkageBoundAt_m(0, 0, test::Go2().total_mass_kg()),
              test::Go2().total_mass_kg() * kG / k, 1e-12);
}

TEST(GroundMaterialTest, WorldsWithAndWithoutPatchesDoNotAffectEachOther) {
  const RobotModel& go2 = test::Go2();
  TerrainContext plain = test::PerlinContext(4);
  plain.terrain.size_x_m = plain.terrain.size_y_m = 3.0;
  TerrainContext iced = plain;
  GroundPatch ice;
  ice.x_from_m = -0.1;  // under the front feet only
  ice.x_to_m = 1.0;
  ice.friction = 0.05;
  ice.contact_stiffness_Npm = 5e3;
  iced.patches = {ice};
  auto torques = [&](const World& w, int i) {
    JointTorques u = test::StandTorques(w, w.TrueState(), go2.home_q_rad());
    u.tau_Nm[1] += 3.0 * std::sin(0.02 * i);  // some motion, so friction matters
    return u;
  };
  auto alone = [&](const TerrainContext& c) {
    World w(go2, c);
    w.Reset(Eigen::Vector3d::Zero(), 0.0, go2.home_q_rad());
    for (int i = 0; i < 400; ++i) w.Step(torques(w, i));
    return w.TrueState();
  };
  const RobotState plain_alone = alone(plain), iced_alone = alone(iced);
  World a(go2, plain), b(go2, iced);
  a.Reset(Eigen::Vector3d::Zero(), 0.0, go2.home_q_rad());
  b.Reset(Eigen::Vector3d::Zero(), 0.0, go2.home_q_rad());
  for (int i = 0; i < 400; ++i) {  // interleaved
    a.Step(torques(a, i));
    b.Step(torques(b, i));
  }
  auto same = [](const RobotState& x, const RobotState& y) {
    return x.p_W_base_m == y.p_W_base_m && x.q_WB.coeffs() == y.q_WB.coeffs() && x.q_rad == y.q_rad &&
           x.qd_radps == y.qd_radps;
  };
  EXPECT_TRUE(same(a.TrueState(), plain_alone));
  EXPECT_TRUE(same(b.TrueState(), iced_alone));
  // ...and the patch does change the physics.
  EXPECT_FALSE(same(plain_alone, iced_alone));
}

TEST(GroundMaterialTest, RobotStandsOnTheLandingOfEveryFamily) {
  const RobotModel& go2 = test::Go2();
  for (const char* type : {"flat", "perlin", "slope", "stairs", "blocks"}) {
    TerrainContext c;
    c.name = type;
    c.terrain.type = type;
    c.terrain.slope_rad = std::string(type) == "slope" ? 0.3 : 0.0;
    c.terrain.step_height_m = std::string(type) == "stairs" ? 0.15 : 0.0;
    c.terrain.block_height_m = std::string(type) == "blocks" ? 0.1 : 0.0;
    c.terrain.roughness_m = std::string(type) == "perlin" ? 0.0 : 0.005;
    World w(go2, c);
    w.Reset(Eigen::Vector3d::Zero(), 0.0, go2.home_q_rad());
    for (int i = 0; i < 500; ++i) w.Step(test::StandTorques(w, w.TrueState(), go2.home_q_rad()));
    for (const FootSensing& f : w.Feet()) EXPECT_TRUE(f.established) << type;
    EXPECT_LT(w.RollPitchYaw().head<2>().cwiseAbs().maxCoeff(), 0.05) << type;
    EXPECT_FALSE(w.body_contacts().trunk) << type;
  }
}

}  // namespace
}  // namespace tracer

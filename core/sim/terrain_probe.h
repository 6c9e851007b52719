#pragma once
// Drops a test sphere onto the ground Bullet builds for a terrain, to check
// that TerrainMap's height queries describe the surface the physics uses.
// Same ground construction as World (core/sim/bullet_scene.*).

#include <vector>

#include "core/model/terrain.h"
#include "core/sim/world.h"

namespace tracer {

struct SphereRest {
  double z_centre_m = 0.0;   ///< settled height of the sphere centre
  double speed_mps = 0.0;    ///< its vertical speed at the end (≈ 0 when settled)
  bool touching = false;     ///< a contact point carried load at the end
  int loaded_points = 0;     ///< contact points carrying load at the end
  double normal_force_N = 0.0;  ///< total normal force of those points at the end
};

/// Simulates a sphere of `radius_m` that may only move vertically (no
/// rotation, no horizontal motion), released 1 cm above the terrain at
/// (x, y), for `duration_s` with the solver settings of `options`. On a
/// planar facet with unit normal n the resting centre is at
/// HeightAt(x, y) + radius / n_z; on compliant ground (the context's or a
/// patch's) it sinks a further m g / k below that. The sphere side of the
/// contact is rigid and undamped, like the robot's colliders.
SphereRest DropProbeSphere(const TerrainMap& terrain, const TerrainContext& context, double x_m,
                           double y_m, double radius_m, const WorldOptions& options = {},
                           double duration_s = 0.5, double mass_kg = 1.0);

/// Trajectory of a sliding probe, one sample per physics step (the first
/// is the start).
struct SlideTrace {
  std::vector<double> t_s;
  std::vector<double> x_m;      ///< probe centre
  std::vector<double> vx_mps;   ///< probe velocity along x
};

/// The body SlideProbe launches.
struct SlideProbeBody {
  /// A sphere slides smoothly on heightfields too (like the robot's feet);
  /// a box slides smoothly on the plane only: on a heightfield its edges
  /// catch on the triangle edges (Bullet's internal-edge problem).
  bool sphere = true;
  double radius_m = 0.022;
  Eigen::Vector3d half_size_m = Eigen::Vector3d(0.05, 0.05, 0.02);
  double mass_kg = 1.0;
};

/// A probe body that can only translate in x and z (no rotation: it slides
/// rather than rolls or tips), placed resting on the ground at (x, y) and
/// launched along +x at `vx_mps`; simulated for `duration_s`. On level
/// ground of friction μ it decelerates at μ g while it slides. Meant for
/// level ground (a flat context, or a grid at z = 0 there).
SlideTrace SlideProbe(const TerrainMap& terrain, const TerrainContext& context, double x_m, double y_m,
                      double vx_mps, double duration_s, const WorldOptions& options = {},
                      const SlideProbeBody& body = {});

}  // namespace tracer

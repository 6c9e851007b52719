#pragma once
// Drops a test sphere onto the ground Bullet builds for a terrain, to check
// that TerrainMap's height queries describe the surface the physics uses.
// Same ground construction as World (core/sim/bullet_scene.*).

#include "core/model/terrain.h"
#include "core/sim/world.h"

namespace tracer {

struct SphereRest {
  double z_centre_m = 0.0;   ///< settled height of the sphere centre
  double speed_mps = 0.0;    ///< its vertical speed at the end (≈ 0 when settled)
  bool touching = false;     ///< a contact point carried load at the end
};

/// Simulates a sphere of `radius_m` that may only move vertically (no
/// rotation, no horizontal motion), released 1 cm above the terrain at
/// (x, y), for `duration_s` with the solver settings of `options`. On a
/// planar facet with unit normal n the resting centre is at
/// HeightAt(x, y) + radius / n_z.
SphereRest DropProbeSphere(const TerrainMap& terrain, const TerrainContext& context, double x_m,
                           double y_m, double radius_m, const WorldOptions& options = {},
                           double duration_s = 0.5);

}  // namespace tracer

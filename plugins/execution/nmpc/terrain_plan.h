#pragma once
// What the nmpc Execution reads from the height map beyond the height under
// a point: where a foot can stand (foothold search), how high a swing must
// go to clear the ground between lift-off and touchdown (swing clearance),
// and the plane of the ground under the trunk's footprint (reference height
// and pitch). All three read TerrainMap::HeightAt/NormalAt, which interpolate
// the very triangles the physics collides with.
//
// Each is chosen to leave flat and smooth ground untouched: the search keeps
// the nominal foothold when its support is even, the swing keeps the
// commanded apex when that already clears the ground, and the plane of a
// level footprint is level. So the terrain awareness changes behaviour only
// where the terrain asks for it.

#include <cstdint>

#include <Eigen/Core>

namespace tracer {
class TerrainMap;
}

namespace tracer::nmpc {

// --- Footholds away from edges and steep cells ------------------------------

struct FootholdSearchParams {
  double search_radius_m = 0.10;  ///< candidates within this distance of the nominal foothold; 0 = no search
  double grid_step_m = 0.02;      ///< spacing of the candidate grid (the height map's resolution)
  double support_radius_m = 0.05; ///< disc whose unevenness scores a candidate (foot radius + margin)
  double flatness_tolerance_m = 0.015;  ///< unevenness below this counts as even (Perlin bumps of a few mm are not edges)
  double max_tilt_rad = 0.6;      ///< a steeper triangle counts as uneven (a riser's ramp, a block's side)
};

/// Unevenness of the ground a foot would stand on at xy: the largest
/// deviation of the height over the support disc (its centre and eight
/// points on its rim) from the plane tangent at the centre, plus the excess
/// of the centre's tilt over max_tilt_rad expressed as height over the disc.
/// 0 on any plane of moderate tilt; about the step height across an edge.
double SupportUnevenness_m(const TerrainMap& terrain, const Eigen::Vector2d& xy, const FootholdSearchParams& p);

/// The foothold the search picks for a nominal xy: the nominal itself when
/// its support is even (unevenness ≤ tolerance); otherwise the grid
/// candidate within search_radius_m with the least unevenness above the
/// tolerance, ties broken by distance to the nominal (nearest first, then
/// scan order). With no better candidate the nominal is kept.
Eigen::Vector2d SearchFoothold(const TerrainMap& terrain, const Eigen::Vector2d& nominal_xy,
                               const FootholdSearchParams& p);

// --- Swings that clear the ground along their path -------------------------

struct SwingClearanceParams {
  bool enabled = true;
  double margin_m = 0.03;      ///< foot sphere bottom at least this far above the ground under it
  double lift_fraction = 0.15; ///< over an obstacle: share of the swing at each end spent moving vertically only
  double max_apex_m = 0.22;    ///< cap of the raised apex (leg reach of a Go2-sized robot)
  std::int64_t samples = 24;   ///< points checked along the path
};

/// The shape of one swing: its apex above the lift-off/touchdown line and
/// the share of the swing at each end during which the foot moves only
/// vertically (0 = the plain minimum-jerk path of swing.h).
struct SwingShape {
  double apex_m = 0.0;
  double lift_fraction = 0.0;
};

/// The swing from p_liftoff to p_touchdown (foot-sphere centres, world) that
/// clears the ground: the commanded apex when the plain path already keeps
/// the sphere's bottom `margin_m` above the highest ground under it;
/// otherwise the path lifts first and lands last (lift_fraction) and its
/// apex is raised to clear the highest point between lift-off and
/// touchdown plus the margin, up to max_apex_m. Points within a foot radius
/// (plus one grid cell) of either end are not checked: the foot is meant to
/// touch the ground there.
SwingShape PlanSwingShape(const TerrainMap& terrain, const Eigen::Vector3d& p_liftoff,
                          const Eigen::Vector3d& p_touchdown, double commanded_apex_m, double foot_radius_m,
                          const SwingClearanceParams& p);

/// Highest ground within `radius_m` of xy (centre and eight rim points).
double MaxHeightInDisc_m(const TerrainMap& terrain, const Eigen::Vector2d& xy, double radius_m);

// --- The ground plane under the trunk ----------------------------------------

struct TerrainPlane {
  double height_m = 0.0;                            ///< plane height at the query centre
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  ///< (∂z/∂x, ∂z/∂y), world frame
};

/// Least-squares plane z = h + g·(p − centre) through the heights on a
/// 5 × 3 grid spanning the footprint: `half_length_m` along `heading_rad`,
/// `half_width_m` across it. Exact on a plane; on stairs it averages the
/// risers under the footprint into their mean incline.
TerrainPlane FitTerrainPlane(const TerrainMap& terrain, const Eigen::Vector2d& centre_xy, double heading_rad,
                             double half_length_m, double half_width_m);

/// Pitch of a trunk that follows `plane` along `heading_rad` (positive =
/// nose down, the roll-pitch-yaw convention of the NMPC state): −atan of the
/// incline along the heading, times `gain`, clipped to ±max_pitch_rad.
double PitchAlongPlane_rad(const TerrainPlane& plane, double heading_rad, double gain, double max_pitch_rad);

}  // namespace tracer::nmpc

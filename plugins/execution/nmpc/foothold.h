#pragma once
// Foothold heuristic (Raibert + capture point), as in Quadruped-PyMPC:
//   p = hip(t_td) + (T_stance / 2) · v_hip,ref + clip(k √(h/g) (v − v_ref), ±c)
// with the whole offset from the hip clipped to a disc, then projected onto
// the terrain: the contact point is on the ground under (x, y) and the foot
// sphere's centre sits one radius along the terrain normal from it.

#include <Eigen/Core>

namespace tracer {
class TerrainMap;
}

namespace tracer::nmpc {

struct FootholdParams {
  double capture_gain = 1.0;           ///< k, multiplies √(h/g) (1)
  double max_capture_offset_m = 0.05;  ///< c, clip of the capture-point term
  double max_step_offset_m = 0.15;     ///< clip of the total offset from the hip reference
};

/// What the planner needs to know at the planning instant, world frame W.
struct FootholdQuery {
  Eigen::Vector2d p_W_base_xy_m = Eigen::Vector2d::Zero();  ///< trunk origin now
  double yaw_rad = 0.0;                                     ///< heading now
  Eigen::Vector2d v_W_xy_mps = Eigen::Vector2d::Zero();     ///< measured horizontal CoM velocity
  double v_x_ref_mps = 0.0;                                 ///< commanded forward speed (heading frame)
  double omega_z_ref_radps = 0.0;                           ///< commanded yaw rate
  double time_to_touchdown_s = 0.0;                         ///< 0 when the leg is about to land
  double stance_duration_s = 0.3;
  double height_m = 0.28;                                   ///< trunk height for the capture-point time √(h/g)
  Eigen::Vector2d p_B_hip_xy_m = Eigen::Vector2d::Zero();   ///< hip reference (nominal foot xy) in the trunk frame
  double foot_radius_m = 0.02;
};

struct Foothold {
  Eigen::Vector3d p_W_ground_m = Eigen::Vector3d::Zero();  ///< contact point on the terrain
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();          ///< terrain normal there
  Eigen::Vector3d p_W_foot_m = Eigen::Vector3d::Zero();    ///< foot sphere centre at touchdown
};

/// The foothold at xy: the contact point on the terrain under it, the
/// normal there and the foot sphere's centre one radius along the normal.
Foothold ProjectFoothold(const Eigen::Vector2d& xy, const TerrainMap& terrain, double foot_radius_m);

class FootholdPlanner {
 public:
  explicit FootholdPlanner(const FootholdParams& params = {}) : params_(params) {}
  const FootholdParams& params() const { return params_; }

  Foothold Plan(const FootholdQuery& q, const TerrainMap& terrain) const;

  /// The horizontal target before terrain projection (for tests and plots).
  Eigen::Vector2d PlanXY(const FootholdQuery& q) const;

 private:
  FootholdParams params_;
};

}  // namespace tracer::nmpc

#include "plugins/execution/nmpc/foothold.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/common/constants.h"
#include "core/model/terrain.h"

namespace tracer::nmpc {
namespace {


Eigen::Vector2d ClipNorm(const Eigen::Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector2d(v * (max_norm / n)) : v;
}

Eigen::Matrix2d Rot2(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

}  // namespace

Eigen::Vector2d FootholdPlanner::PlanXY(const FootholdQuery& q) const {
  const double t = std::max(0.0, q.time_to_touchdown_s);
  const double w = q.omega_z_ref_radps;
  // Heading and hip position at touchdown, following the command.
  const double yaw_td = q.yaw_rad + w * t;
  const Eigen::Vector2d travel = (std::abs(w) * t > 1e-6)
                                     ? Eigen::Vector2d(q.v_x_ref_mps / w *
                                                       Eigen::Vector2d(std::sin(yaw_td) - std::sin(q.yaw_rad),
                                                                       std::cos(q.yaw_rad) - std::cos(yaw_td)))
                                     : Eigen::Vector2d(q.v_x_ref_mps * t * Eigen::Vector2d(std::cos(q.yaw_rad),
                                                                                           std::sin(q.yaw_rad)));
  const Eigen::Vector2d hip_offset_W = Rot2(yaw_td) * q.p_B_hip_xy_m;
  const Eigen::Vector2d hip_W = q.p_W_base_xy_m + travel + hip_offset_W;

  // Raibert term: half the stance duration of the hip's commanded velocity,
  // which includes the rotation of the hip about the trunk when turning.
  const Eigen::Vector2d v_ref_td = q.v_x_ref_mps * Eigen::Vector2d(std::cos(yaw_td), std::sin(yaw_td));
  const Eigen::Vector2d v_hip_ref = v_ref_td + w * Eigen::Vector2d(-hip_offset_W.y(), hip_offset_W.x());
  const Eigen::Vector2d raibert = 0.5 * q.stance_duration_s * v_hip_ref;

  // Capture-point term: steps into the direction of a velocity error.
  const Eigen::Vector2d v_ref_now = q.v_x_ref_mps * Eigen::Vector2d(std::cos(q.yaw_rad), std::sin(q.yaw_rad));
  const double t_capture = std::sqrt(std::max(q.height_m, 0.0) / kGravity_mps2);
  const Eigen::Vector2d capture =
      ClipNorm(params_.capture_gain * t_capture * (q.v_W_xy_mps - v_ref_now), params_.max_capture_offset_m);

  return hip_W + ClipNorm(raibert + capture, params_.max_step_offset_m);
}

Foothold ProjectFoothold(const Eigen::Vector2d& xy, const TerrainMap& terrain, double foot_radius_m) {
  Foothold f;
  f.p_W_ground_m = Eigen::Vector3d(xy.x(), xy.y(), terrain.HeightAt(xy.x(), xy.y()));
  f.n_W = terrain.NormalAt(xy.x(), xy.y());
  f.p_W_foot_m = f.p_W_ground_m + foot_radius_m * f.n_W;
  return f;
}

Foothold FootholdPlanner::Plan(const FootholdQuery& q, const TerrainMap& terrain) const {
  return ProjectFoothold(PlanXY(q), terrain, q.foot_radius_m);
}

}  // namespace tracer::nmpc

#include "plugins/execution/nmpc/terrain_plan.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "core/model/terrain.h"

namespace tracer::nmpc {
namespace {

// Unit directions of the eight rim points of a disc.
const std::array<Eigen::Vector2d, 8>& RimDirections() {
  static const std::array<Eigen::Vector2d, 8> dirs = [] {
    std::array<Eigen::Vector2d, 8> d;
    for (int i = 0; i < 8; ++i) d[i] = Eigen::Vector2d(std::cos(i * M_PI / 4.0), std::sin(i * M_PI / 4.0));
    return d;
  }();
  return dirs;
}

// Minimum-jerk blend 10σ³ − 15σ⁴ + 6σ⁵ (the horizontal path of swing.h).
double MinJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

}  // namespace

double SupportUnevenness_m(const TerrainMap& terrain, const Eigen::Vector2d& xy, const FootholdSearchParams& p) {
  const double h0 = terrain.HeightAt(xy.x(), xy.y());
  const Eigen::Vector3d n = terrain.NormalAt(xy.x(), xy.y());
  // Tangent plane at the centre: z = h0 + g·d with g = −n_xy / n_z.
  const Eigen::Vector2d g = -n.head<2>() / std::max(n.z(), 1e-6);
  double worst = 0.0;
  for (const Eigen::Vector2d& dir : RimDirections()) {
    const Eigen::Vector2d d = p.support_radius_m * dir;
    const Eigen::Vector2d q = xy + d;
    worst = std::max(worst, std::abs(terrain.HeightAt(q.x(), q.y()) - (h0 + g.dot(d))));
  }
  // A tilt beyond the limit is as bad as the height it would put across the disc.
  const double tilt = std::acos(std::clamp(n.z(), -1.0, 1.0));
  if (tilt > p.max_tilt_rad) worst += p.support_radius_m * (std::tan(std::min(tilt, 1.5)) - std::tan(p.max_tilt_rad));
  return worst;
}

Eigen::Vector2d SearchFoothold(const TerrainMap& terrain, const Eigen::Vector2d& nominal_xy,
                               const FootholdSearchParams& p) {
  if (terrain.is_flat() || p.search_radius_m <= 0.0 || p.grid_step_m <= 0.0) return nominal_xy;
  const double excess0 = SupportUnevenness_m(terrain, nominal_xy, p) - p.flatness_tolerance_m;
  if (excess0 <= 0.0) return nominal_xy;
  Eigen::Vector2d best = nominal_xy;
  double best_excess = excess0, best_dist = 0.0;
  const int n = static_cast<int>(std::floor(p.search_radius_m / p.grid_step_m + 1e-9));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector2d d(i * p.grid_step_m, j * p.grid_step_m);
      const double dist = d.norm();
      if (dist > p.search_radius_m + 1e-12 || dist == 0.0) continue;
      const double excess = std::max(0.0, SupportUnevenness_m(terrain, nominal_xy + d, p) - p.flatness_tolerance_m);
      // Lexicographic: less unevenness first (to 0.1 mm), then nearer.
      const bool better = excess < best_excess - 1e-4 || (std::abs(excess - best_excess) <= 1e-4 && dist < best_dist);
      if (better) {
        best = nominal_xy + d;
        best_excess = excess;
        best_dist = dist;
      }
    }
  return best;
}

double MaxHeightInDisc_m(const TerrainMap& terrain, const Eigen::Vector2d& xy, double radius_m) {
  double h = terrain.HeightAt(xy.x(), xy.y());
  for (const Eigen::Vector2d& dir : RimDirections()) {
    const Eigen::Vector2d q = xy + radius_m * dir;
    h = std::max(h, terrain.HeightAt(q.x(), q.y()));
  }
  return h;
}

SwingShape PlanSwingShape(const TerrainMap& terrain, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                          double commanded_apex_m, double foot_radius_m, const SwingClearanceParams& p) {
  SwingShape plain{commanded_apex_m, 0.0};
  if (!p.enabled || terrain.is_flat() || p.samples < 2) return plain;
  const Eigen::Vector2d a = p0.head<2>(), b = p1.head<2>();
  const double near_end = foot_radius_m + terrain.spacing_m();
  // The apex the path with this lift fraction needs: over every checked
  // point, (required height − the end-to-end line) / the apex bump there.
  auto needed_apex = [&](double lift) {
    double need = 0.0;
    for (int i = 1; i < p.samples; ++i) {
      const double tau = static_cast<double>(i) / static_cast<double>(p.samples);
      const double s = MinJerk((tau - lift) / (1.0 - 2.0 * lift));
      const Eigen::Vector2d xy = a + s * (b - a);
      if ((xy - a).norm() < near_end || (xy - b).norm() < near_end) continue;
      const double required = MaxHeightInDisc_m(terrain, xy, foot_radius_m) + foot_radius_m + p.margin_m;
      const double line = p0.z() + MinJerk(tau) * (p1.z() - p0.z());
      const double bump = 16.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
      need = std::max(need, (required - line) / bump);
    }
    return need;
  };
  if (needed_apex(0.0) <= commanded_apex_m) return plain;
  const double lift = std::clamp(p.lift_fraction, 0.0, 0.4);
  return SwingShape{std::clamp(needed_apex(lift), commanded_apex_m, std::max(commanded_apex_m, p.max_apex_m)), lift};
}

TerrainPlane FitTerrainPlane(const TerrainMap& terrain, const Eigen::Vector2d& centre_xy, double heading_rad,
                             double half_length_m, double half_width_m) {
  TerrainPlane out;
  if (terrain.is_flat()) return out;
  const Eigen::Vector2d ex(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d ey(-ex.y(), ex.x());
  // The grid is symmetric about the centre, so the normal equations
  // decouple: h = mean, each slope = Σ u z / Σ u² along its axis.
  double sum_z = 0.0, sum_uz = 0.0, sum_uu = 0.0, sum_vz = 0.0, sum_vv = 0.0;
  int count = 0;
  for (int i = -2; i <= 2; ++i)
    for (int j = -1; j <= 1; ++j) {
      const double u = 0.5 * i * half_length_m, v = j * half_width_m;
      const Eigen::Vector2d q = centre_xy + u * ex + v * ey;
      const double z = terrain.HeightAt(q.x(), q.y());
      sum_z += z;
      sum_uz += u * z;
      sum_uu += u * u;
      sum_vz += v * z;
      sum_vv += v * v;
      ++count;
    }
  out.height_m = sum_z / count;
  const double gu = sum_uu > 0.0 ? sum_uz / sum_uu : 0.0;
  const double gv = sum_vv > 0.0 ? sum_vz / sum_vv : 0.0;
  out.gradient = gu * ex + gv * ey;
  return out;
}

double PitchAlongPlane_rad(const TerrainPlane& plane, double heading_rad, double gain, double max_pitch_rad) {
  const double incline = plane.gradient.dot(Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad)));
  return std::clamp(-gain * std::atan(incline), -max_pitch_rad, max_pitch_rad);
}

}  // namespace tracer::nmpc

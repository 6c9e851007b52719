#include "core/calibration/context_descriptor.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/model/terrain.h"

namespace tracer::calibration {

namespace {
constexpr double kSample_m = 0.02;      // along the path
constexpr double kHalfWidth_m = 0.15;   // the side lines: where the feet are
}  // namespace

const std::vector<std::string>& ContextDescriptorNames() {
  static const std::vector<std::string> kNames = {"path_slope_rad", "path_roughness_m",        "path_max_step_m",
                                                  "min_friction",   "max_compliance_mm_per_N", "payload_kg"};
  return kNames;
}

std::vector<double> ContextDescriptor(const TerrainMap& terrain, const ContextFeatures& context,
                                      const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  const Eigen::Vector2d d = goal - start;
  const double length = d.norm();
  TRACER_CHECK_MSG(length > kSample_m, "the goal must be more than " << kSample_m << " m from the start");
  const Eigen::Vector2d along = d / length;
  const Eigen::Vector2d side(-along.y(), along.x());
  const int n = static_cast<int>(std::floor(length / kSample_m)) + 1;

  const double h_start = terrain.HeightAt(start.x(), start.y());
  const double grade = (terrain.HeightAt(goal.x(), goal.y()) - h_start) / length;
  double sq = 0.0, max_step = 0.0;
  int count = 0;
  for (double offset : {-kHalfWidth_m, 0.0, kHalfWidth_m}) {
    double previous = 0.0;
    for (int i = 0; i < n; ++i) {
      const double s = std::min(length, i * kSample_m);
      const Eigen::Vector2d p = start + s * along + offset * side;
      const double h = terrain.HeightAt(p.x(), p.y());
      const double line = h_start + grade * s;
      sq += (h - line) * (h - line);
      ++count;
      if (i > 0) max_step = std::max(max_step, std::abs(h - previous));
      previous = h;
    }
  }
  return {std::atan(grade),     std::sqrt(sq / count),
          max_step,             context.min_friction,
          1e3 * context.max_compliance_m_per_N, context.payload_kg};
}

}  // namespace tracer::calibration

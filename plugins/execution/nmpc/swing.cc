#include "plugins/execution/nmpc/swing.h"

#include <algorithm>

#include "core/common/check.h"

namespace tracer::nmpc {

SwingSample SwingTrajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double apex_height_m,
                            double duration_s, double progress) {
  TRACER_CHECK(duration_s > 0.0);
  const double t = std::clamp(progress, 0.0, 1.0);
  const double t2 = t * t, t3 = t2 * t;
  // Minimum-jerk blend and its derivatives with respect to τ.
  const double s = t3 * (10.0 - 15.0 * t + 6.0 * t2);
  const double ds = 30.0 * t2 * (1.0 - t) * (1.0 - t);
  const double dds = 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t);
  // Apex bump 16 τ²(1 − τ)² and its derivatives.
  const double u = 1.0 - t;
  const double b = 16.0 * t2 * u * u;
  const double db = 32.0 * t * u * (1.0 - 2.0 * t);
  const double ddb = 32.0 * (1.0 - 6.0 * t + 6.0 * t2);

  const Eigen::Vector3d d = p1 - p0;
  const double rate = 1.0 / duration_s;
  SwingSample out;
  out.p_m = p0 + s * d;
  out.v_mps = ds * rate * d;
  out.a_mps2 = dds * rate * rate * d;
  out.p_m.z() += apex_height_m * b;
  out.v_mps.z() += apex_height_m * db * rate;
  out.a_mps2.z() += apex_height_m * ddb * rate * rate;
  return out;
}

}  // namespace tracer::nmpc

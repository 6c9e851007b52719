#include "plugins/execution/nmpc/swing.h"

#include <algorithm>

#include "core/common/check.h"

namespace tracer::nmpc {

SwingSample SwingTrajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double apex_height_m,
                            double duration_s, double progress, double lift_fraction) {
  TRACER_CHECK(duration_s > 0.0);
  TRACER_CHECK(lift_fraction >= 0.0 && lift_fraction < 0.5);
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
  // Vertical end-to-end line: the plain blend of τ.
  out.p_m.z() = p0.z() + s * d.z();
  out.v_mps.z() = ds * rate * d.z();
  out.a_mps2.z() = dds * rate * rate * d.z();
  // Horizontal: the same blend, of the delayed progress when lifting first.
  double sh = s, dsh = ds, ddsh = dds;
  if (lift_fraction > 0.0) {
    const double span = 1.0 - 2.0 * lift_fraction;
    const double sg = std::clamp((t - lift_fraction) / span, 0.0, 1.0);
    const double sg2 = sg * sg;
    sh = sg2 * sg * (10.0 - 15.0 * sg + 6.0 * sg2);
    dsh = 30.0 * sg2 * (1.0 - sg) * (1.0 - sg) / span;
    ddsh = 60.0 * sg * (1.0 - sg) * (1.0 - 2.0 * sg) / (span * span);
  }
  out.p_m.head<2>() = p0.head<2>() + sh * d.head<2>();
  out.v_mps.head<2>() = dsh * rate * d.head<2>();
  out.a_mps2.head<2>() = ddsh * rate * rate * d.head<2>();
  out.p_m.z() += apex_height_m * b;
  out.v_mps.z() += apex_height_m * db * rate;
  out.a_mps2.z() += apex_height_m * ddb * rate * rate;
  return out;
}

}  // namespace tracer::nmpc

#include "core/model/rotation.h"

#include <algorithm>
#include <cmath>

namespace tracer {

Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r,
  // R(2,2) = cos p cos r, R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sp);
  const double cp = std::sqrt(R(2, 1) * R(2, 1) + R(2, 2) * R(2, 2));
  if (cp < 1e-12) {
    // Gimbal lock: only yaw - roll (or yaw + roll) is defined; put it all in yaw.
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Vector3d RollPitchYaw(const Eigen::Quaterniond& q_WB) {
  return RollPitchYaw(q_WB.normalized().toRotationMatrix());
}

}  // namespace tracer

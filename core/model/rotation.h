#pragma once
// Roll-pitch-yaw conventions shared by the simulator, the metrics and the
// controllers, so that "pitch" means the same angle everywhere.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tracer {

/// Intrinsic Z-Y-X (yaw, pitch, roll) angles of R_WB = Rz(yaw) Ry(pitch) Rx(roll).
/// Returns (roll, pitch, yaw) in rad; roll, yaw in (-pi, pi], pitch in
/// [-pi/2, pi/2]. At pitch = ±pi/2 (gimbal lock) roll is reported as 0.
Eigen::Vector3d RollPitchYaw(const Eigen::Quaterniond& q_WB);
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R_WB);


}  // namespace tracer

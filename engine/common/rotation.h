#pragma once

#include <Eigen/Geometry>

namespace pushtamp {

// roll-pitch-yaw (fixed x, y, z axes; R = Rz(yaw) Ry(pitch) Rx(roll)), radians
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy_rad);
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);

// yaw of a rotation's x axis about world z, radians in (-pi, pi]
double YawOf(const Eigen::Matrix3d& R);

// pose from a position and a yaw about z
Eigen::Isometry3d PoseFromXyzYaw(const Eigen::Vector3d& p_m, double yaw_rad);

// angle of the rotation R_a^T R_b, radians in [0, pi]
double AngleBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

// a top-down tool pose: tool z axis pointing to world -z, tool x at the given yaw
Eigen::Isometry3d TopDownPose(const Eigen::Vector3d& p_m, double yaw_rad);

}  // namespace pushtamp

// Planar conversions of geometry_msgs shared by the ROS layers of every package (header only).
#pragma once

#include <cmath>

#include <geometry_msgs/Quaternion.h>

namespace omni_description {

// Yaw of a quaternion; NaN for one that is not a rotation (zero or non-finite), so that
// callers refuse it. Scale-free: a quaternion that is not quite unit still gives its heading.
inline double yawOf(const geometry_msgs::Quaternion& q) {
  const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!(std::isfinite(n) && n > 1e-12)) return std::nan("");
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

// The rotation by `yaw` about z.
inline geometry_msgs::Quaternion quaternionOf(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

}  // namespace omni_description

// Where a wheel sits and which way it drives, as read from the URDF (plain data, Eigen).
#pragma once

#include <string>

#include <Eigen/Core>

namespace omni_description {

struct WheelGeometry {
  std::string joint_name;
  Eigen::Vector2d position{0.0, 0.0};         // wheel centre in the base frame (m)
  Eigen::Vector2d drive_direction{1.0, 0.0};  // unit; robot motion for positive joint speed
  double radius = 0.0;                        // m
};

}  // namespace omni_description

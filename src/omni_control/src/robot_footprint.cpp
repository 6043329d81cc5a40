#include "omni_control/robot_footprint.hpp"

#include <algorithm>
#include <cmath>

namespace omni_control {

double footprintRadius(const omni_description::SimRobotModel& model) {
  double reach = model.body_radius;
  for (const auto& wheel : model.wheels) {
    const Eigen::Vector2d hub = wheel.hub.head<2>();
    // The cylinder's top view: half the width along the axle's floor projection, and the radius
    // times how level the axle is across it (a vertical axle shows a full disc).
    const Eigen::Vector2d axle_xy = wheel.axle.head<2>();
    const double level = axle_xy.norm();
    if (level < 1e-9) {
      reach = std::max(reach, hub.norm() + wheel.radius);
      continue;
    }
    const Eigen::Vector2d along = axle_xy / level;
    const Eigen::Vector2d across(-along.y(), along.x());
    const double half_along = 0.5 * wheel.width * level + wheel.radius * std::abs(wheel.axle.z());
    const double half_across = wheel.radius;
    for (double sa : {-1.0, 1.0})
      for (double sc : {-1.0, 1.0})
        reach = std::max(reach, (hub + sa * half_along * along + sc * half_across * across).norm());
  }
  return reach;
}

}  // namespace omni_control

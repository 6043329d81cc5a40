#include "omni_control/limit_params.hpp"

#include "omni_description/ros_params.hpp"

namespace omni_control {

AxisLimits readAxisLimits(const ros::NodeHandle& pnh, const std::string& ns, const AxisLimits& defaults) {
  using omni_description::readRange;
  return {readRange(pnh, ns + "/max_velocity", defaults.max_velocity, 0.0, 100.0),
          readRange(pnh, ns + "/max_acceleration", defaults.max_acceleration, 0.0, 1000.0),
          readRange(pnh, ns + "/max_deceleration", defaults.max_deceleration, 0.0, 1000.0)};
}

}  // namespace omni_control

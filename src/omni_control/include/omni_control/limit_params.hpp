// ROS layer: an axis's limits (NS/max_velocity, NS/max_acceleration, NS/max_deceleration), read
// the same way for the base controller and for the follower's trajectories.
#pragma once

#include <string>

#include <ros/node_handle.h>

#include "omni_control/base_controller.hpp"

namespace omni_control {

// Throws ParameterError naming the parameter, its value and what is allowed.
AxisLimits readAxisLimits(const ros::NodeHandle& pnh, const std::string& ns, const AxisLimits& defaults);

}  // namespace omni_control

// ROS layer: the simulated motor drivers' parameters (driver/*), read the same way by the
// simulated base and the CUnet driver simulator.
#pragma once

#include <ros/node_handle.h>

#include "omni_sim/motor_driver.hpp"

namespace omni_sim {

// Throws ParameterError naming the parameter, its value and what is allowed.
DriverParams readDriverParams(const ros::NodeHandle& nh);

}  // namespace omni_sim

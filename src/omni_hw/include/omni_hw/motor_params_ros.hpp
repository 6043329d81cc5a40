// ROS layer: the motor and driver model's parameters (motor/*, driver/*), read the same way
// by the CUnet hardware, the simulated base and the CUnet driver simulator, so that all of
// them run the same component with the same values.
#pragma once

#include <ros/node_handle.h>

#include "omni_hw/motor_model.hpp"

namespace omni_hw {

// Throw ParameterError naming the parameter, its value and what is allowed.
MotorParams readMotorParams(const ros::NodeHandle& nh);
DriverParams readDriverParams(const ros::NodeHandle& nh);

}  // namespace omni_hw

// ROS layer: the motor's parameters (motor/*), read the same way by the CUnet hardware, the
// simulated base and the CUnet driver simulator, so that all of them model the same motor.
#pragma once

#include <ros/node_handle.h>

#include "omni_hw/motor_model.hpp"

namespace omni_hw {

// Throws ParameterError naming the parameter, its value and what is allowed.
MotorParams readMotorParams(const ros::NodeHandle& nh);

}  // namespace omni_hw

// ROS layer: builds the hardware named by the `hardware` parameter.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "omni_hw/robot_hw.hpp"

namespace omni_hw {

// The hardware types this package provides.
std::vector<std::string> hardwareTypes();

// Creates the hardware `type` for `joints`, reading its own parameters from `nh`.
// Throws std::invalid_argument naming the type and the allowed ones.
std::unique_ptr<RobotHW> createRobotHW(const std::string& type,
                                       const std::vector<std::string>& joints,
                                       ros::NodeHandle& nh);

}  // namespace omni_hw

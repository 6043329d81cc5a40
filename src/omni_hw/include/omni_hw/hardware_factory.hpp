// ROS layer: builds the hardware named by the `hardware` parameter.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "omni_description/sim_model.hpp"
#include "omni_hw/motor_model.hpp"
#include "omni_hw/robot_hw.hpp"

namespace omni_hw {

// The hardware types this package provides.
std::vector<std::string> hardwareTypes();

// Creates the hardware `type` for `joints`, reading its own parameters from `pnh` (the
// control loop's private namespace) and publishing, if it is a simulation, on `nh`.
// `model` is the robot as the URDF describes it. Throws ParameterError naming the
// parameter, its value and what is allowed.
std::unique_ptr<RobotHW> createRobotHW(const std::string& type,
                                       const std::vector<std::string>& joints,
                                       const omni_description::SimRobotModel& model, ros::NodeHandle& nh,
                                       ros::NodeHandle& pnh);

// The motor and driver model's parameters (motor/*, driver/*), shared with the CUnet
// driver simulator so that both run the same component with the same values.
MotorParams readMotorParams(const ros::NodeHandle& nh);
DriverParams readDriverParams(const ros::NodeHandle& nh);

}  // namespace omni_hw

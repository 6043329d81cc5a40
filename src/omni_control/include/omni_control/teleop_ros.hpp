// ROS layer of joystick teleop: sensor_msgs/Joy on `joy` -> geometry_msgs/Twist on
// `teleop/cmd_vel`, the silence check on a ros::Timer, and /diagnostics. Run by the
// omni_control/Teleop nodelet, which teleop_node loads in a process of its own.
#pragma once

#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>

#include "omni_control/teleop.hpp"

namespace omni_control {

// Reads and validates the teleop parameters of `pnh`; throws omni_description::ParameterError.
TeleopConfig readTeleopConfig(const ros::NodeHandle& pnh);

class TeleopRos {
 public:
  // `name` is the node or nodelet name, for /diagnostics. Throws omni_description::ParameterError.
  TeleopRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

 private:
  void onJoy(const sensor_msgs::Joy::ConstPtr& msg);
  void onTimer(const ros::TimerEvent& event);
  // Publishes when `out` says so; the caller holds mutex_.
  void handle(const TeleopOutput& out);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  std::mutex mutex_;  // Joy callbacks against the timer (a nodelet may run them in parallel)
  Teleop teleop_;
  TeleopState reported_state_ = TeleopState::Waiting;
  std::string last_refusal_;  // shown once on /diagnostics, then cleared
  ros::Publisher cmd_pub_;
  ros::Subscriber joy_sub_;
  ros::Timer timer_;
  diagnostic_updater::Updater diagnostics_;
};

}  // namespace omni_control

// Standalone teleop node: the same TeleopRos as the omni_control/Teleop nodelet.
#include <ros/ros.h>

#include "omni_control/teleop_ros.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "teleop");
  ros::NodeHandle nh, pnh("~");
  try {
    omni_control::TeleopRos teleop(nh, pnh, ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("teleop not started: %s", e.what());
    return 1;
  }
  return 0;
}

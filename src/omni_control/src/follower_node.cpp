// Standalone follower node: the same FollowerRos as the nodelet, in its own process.
#include <ros/ros.h>

#include "omni_control/follower_ros.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "follower");
  ros::NodeHandle nh, pnh("~");
  try {
    omni_control::FollowerRos follower(nh, pnh, ros::this_node::getName());
    follower.start();
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
    follower.stop();
  } catch (const std::exception& e) {
    ROS_FATAL("follower not started: %s", e.what());
    return 1;
  }
  return 0;
}

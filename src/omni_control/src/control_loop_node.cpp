// Standalone control-loop node: the same ControlLoop as the nodelet, in its own process.
#include <ros/ros.h>

#include "omni_control/control_loop.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "control_loop");
  ros::NodeHandle nh, pnh("~");
  try {
    omni_control::ControlLoop loop(nh, pnh);
    loop.start();
    ros::AsyncSpinner spinner(1);
    spinner.start();
    ros::waitForShutdown();
    loop.stop();
  } catch (const std::exception& e) {
    ROS_FATAL("control loop not started: %s", e.what());
    return 1;
  }
  return 0;
}

// Standalone control-loop node: the same ControlLoop as the nodelet, in its own process.
#include <csignal>

#include <ros/ros.h>

#include "omni_control/control_loop.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "control_loop");
  // roslaunch escalates to SIGTERM, and so may a process supervisor: end the loop as on SIGINT
  // (roscpp's own handler), so that the wheels are commanded to zero on the way out.
  std::signal(SIGTERM, [](int) { ros::requestShutdown(); });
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

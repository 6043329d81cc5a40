// joy_node: the Linux joystick (or a FIFO of js_event records) on /joy, as the ROS joy node.
#include <ros/ros.h>

#include "omni_control/joy_driver.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "joy_node");
  ros::NodeHandle nh, pnh("~");
  try {
    omni_control::JoyDriver driver(nh, pnh);
    driver.start();
    ros::spin();  // nothing to dispatch; returns on shutdown (Ctrl-C, rosnode kill)
    driver.stop();
  } catch (const std::exception& e) {
    ROS_FATAL("joy_node not started: %s", e.what());
    return 1;
  }
  return 0;
}

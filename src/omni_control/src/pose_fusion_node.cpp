// Standalone pose fusion: the omni_control/PoseFusion nodelet in a process of its own,
// as `nodelet standalone` would run it, under this node's name and remappings.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "pose_fusion");
  nodelet::Loader loader(false);  // no manager services: one nodelet, this one
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string args(argv + 1, argv + argc);
  // A bad parameter makes onInit throw; the loader reports it and returns false.
  if (!loader.load(ros::this_node::getName(), "omni_control/PoseFusion", remappings, args)) return 1;
  ros::spin();
  return 0;
}

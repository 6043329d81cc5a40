// One nodelet in a process of its own, as `nodelet standalone` would run it, under this node's
// name and remappings. Built once per such node (pose_fusion_node, teleop_node) with NODE_NAME
// (the default node name) and NODELET_TYPE defined, so that each keeps its executable and name.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, NODE_NAME);
  nodelet::Loader loader(false);  // no manager services: one nodelet, this one
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string args(argv + 1, argv + argc);
  // A bad parameter makes onInit throw; the loader reports it and returns false.
  if (!loader.load(ros::this_node::getName(), NODELET_TYPE, remappings, args)) return 1;
  ros::spin();
  return 0;
}

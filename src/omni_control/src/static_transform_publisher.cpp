// Latched static transforms, with tf2_ros' static_transform_publisher command line
// (Debian's tf2_ros ships the library but not that program):
//   static_transform_publisher x y z yaw pitch roll parent child
//   static_transform_publisher x y z qx qy qz qw parent child
#include <cmath>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "static_transform_publisher", ros::init_options::AnonymousName);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  args.erase(args.begin());
  if (args.size() != 8 && args.size() != 9) {
    ROS_FATAL("usage: static_transform_publisher x y z yaw pitch roll parent child, or "
              "x y z qx qy qz qw parent child (got %zu arguments)", args.size());
    return 1;
  }
  std::vector<double> v;
  try {
    for (std::size_t i = 0; i + 2 < args.size(); ++i) v.push_back(std::stod(args[i]));
  } catch (const std::exception&) {
    ROS_FATAL("static_transform_publisher: numeric arguments expected");
    return 1;
  }
  for (double x : v)
    if (!std::isfinite(x)) {
      ROS_FATAL("static_transform_publisher: arguments must be finite");
      return 1;
    }
  tf2::Quaternion q;
  if (v.size() == 6)
    q.setRPY(v[5], v[4], v[3]);
  else
    q = tf2::Quaternion(v[3], v[4], v[5], v[6]);
  if (q.length2() < 1e-12) {
    ROS_FATAL("static_transform_publisher: zero quaternion");
    return 1;
  }
  q.normalize();

  ros::NodeHandle nh;  // starts the node (and ROS time) before the stamp is read
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = args[args.size() - 2];
  t.child_frame_id = args[args.size() - 1];
  t.transform.translation.x = v[0];
  t.transform.translation.y = v[1];
  t.transform.translation.z = v[2];
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  if (t.header.frame_id == t.child_frame_id) {
    ROS_FATAL("static_transform_publisher: parent and child are both '%s'", t.child_frame_id.c_str());
    return 1;
  }
  broadcaster.sendTransform(t);
  ros::spin();
  return 0;
}

// Camera to world: static transforms world -> camera_link -> camera_optical_frame from the
// extrinsics (camera_height, camera_tilt_deg: YAML loaded into the private namespace; launch
// arguments override it).
#include <cmath>
#include <string>

#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "omni_description/ros_params.hpp"
#include "omni_vision/camera_model.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "camera_tf_publisher");
  ros::NodeHandle nh, pnh("~");
  try {
    const double height = omni_description::readRange(pnh, "camera_height", 1.83, 0.0, 100.0);
    const double tilt_deg = omni_description::readRange(pnh, "camera_tilt_deg", 45.47, 0.0, 89.9, false);
    const std::string world = omni_description::readParam<std::string>(pnh, "world_frame", "world");
    const std::string link = omni_description::readParam<std::string>(pnh, "camera_frame", "camera_link");
    const std::string optical = omni_description::readParam<std::string>(pnh, "optical_frame", "camera_optical_frame");

    const Eigen::Isometry3d world_from_optical = omni_vision::worldFromOptical(height, tilt_deg * M_PI / 180.0);
    const Eigen::Isometry3d optical_from_link = omni_vision::opticalFromLink();
    geometry_msgs::TransformStamped a = tf2::eigenToTransform(world_from_optical * optical_from_link);
    a.header.stamp = ros::Time::now();
    a.header.frame_id = world;
    a.child_frame_id = link;
    geometry_msgs::TransformStamped b = tf2::eigenToTransform(optical_from_link.inverse());
    b.header.stamp = a.header.stamp;
    b.header.frame_id = link;
    b.child_frame_id = optical;
    tf2_ros::StaticTransformBroadcaster broadcaster;
    broadcaster.sendTransform(std::vector<geometry_msgs::TransformStamped>{a, b});
    ROS_INFO("camera %.3f m above '%s', %.2f deg from the vertical", height, world.c_str(), tilt_deg);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("camera_tf_publisher: %s", e.what());
    return 1;
  }
  return 0;
}

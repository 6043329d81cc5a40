// ROS layer: the camera model of a camera_info message, its pose in the world frame from tf,
// for the nodelets that see the floor through the camera (the tracker, the obstacle sensing).
#pragma once

#include <optional>
#include <string>

#include <sensor_msgs/CameraInfo.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>

#include "omni_vision/camera_model.hpp"

namespace omni_vision {

// Whether two camera_infos describe the same camera (frame, size, K, D).
inline bool sameCamera(const sensor_msgs::CameraInfo& a, const sensor_msgs::CameraInfo& b) {
  return a.header.frame_id == b.header.frame_id && a.width == b.width && a.height == b.height && a.K == b.K &&
         a.D == b.D;
}

// The camera of `info`, at its newest pose in `world_frame`; nullopt with `why` when tf has no
// transform yet or the intrinsics are refused.
inline std::optional<CameraModel> cameraModelOf(const sensor_msgs::CameraInfo& info, const tf2_ros::Buffer& tf,
                                                const std::string& world_frame, std::string& why) {
  geometry_msgs::TransformStamped t;
  try {
    t = tf.lookupTransform(world_frame, info.header.frame_id, ros::Time(0));
  } catch (const tf2::TransformException& e) {
    why = "no transform " + world_frame + " -> " + info.header.frame_id + " yet: " + e.what();
    return std::nullopt;
  }
  CameraIntrinsics in;
  in.width = static_cast<int>(info.width);
  in.height = static_cast<int>(info.height);
  for (int i = 0; i < 9; ++i) in.K(i / 3, i % 3) = info.K[static_cast<std::size_t>(i)];
  in.D.assign(info.D.begin(), info.D.end());
  try {
    return CameraModel(in, tf2::transformToEigen(t));
  } catch (const std::invalid_argument& e) {
    why = std::string("camera model refused: ") + e.what();
    return std::nullopt;
  }
}

}  // namespace omni_vision

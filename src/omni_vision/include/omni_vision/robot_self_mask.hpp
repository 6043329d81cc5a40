// What the robot itself covers, in the image and on the floor grid (ROS-free), so that the
// obstacle map never shows the robot.
//
// The robot is bounded by a vertical cylinder about base_link (omni_description::hullFromUrdf:
// chassis, wheels, marker masts and balls). Being round about the vertical, its image and its
// cells depend only on the robot's position, not its heading. Its image is the convex hull of
// the projections of its bottom and top circles, grown by `margin` (m) in radius and height for
// the pose's error and the robot's motion between the pose and the frame.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/floor_grid.hpp"

namespace omni_vision {

class RobotSelfMask {
 public:
  // Throws std::invalid_argument for a radius or height that is not positive.
  RobotSelfMask(const CameraModel& camera, double hull_radius, double hull_height);

  double radius() const { return radius_; }
  double height() const { return height_; }

  // Sets (255) the robot's pixels in `mask` (CV_8UC1 of the camera's size; created zeroed if
  // empty or of another size). Parts outside the image or behind the camera are clipped.
  void drawImage(const Eigen::Vector2d& position, double margin, cv::Mat& mask) const;
  // Sets (1) the cells whose centre lies under the hull grown by margin. `keep` is resized to
  // the grid's cells.
  void markCells(const GridSpec& grid, const Eigen::Vector2d& position, double margin,
                 std::vector<std::uint8_t>& keep) const;

 private:
  const CameraModel& camera_;
  double radius_, height_;
};

}  // namespace omni_vision

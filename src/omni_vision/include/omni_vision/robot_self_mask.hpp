// What the robot itself covers, in the image and on the floor grid (ROS-free), so that the
// obstacle map never shows the robot.
//
// The robot is bounded link by link by vertical prisms (omni_description::hullFromUrdf: the
// chassis, each wheel, each marker ball on its mast), and as a whole by one vertical cylinder
// about base_link. Its image is the union of its parts' images, each the convex hull of the
// projections of the part's outline at the floor and at its top, grown by `margin` (m) out and
// up for the pose's error and the robot's motion between the pose and the frame. With no
// heading known, the whole cylinder is drawn instead. Its cells, under the whole cylinder,
// depend only on its position.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omni_description/urdf_geometry.hpp"
#include "omni_vision/camera_model.hpp"
#include "omni_vision/floor_grid.hpp"

namespace omni_vision {

class RobotSelfMask {
 public:
  // Throws std::invalid_argument for a radius or height that is not positive. With no parts
  // the robot is the whole cylinder at any heading.
  RobotSelfMask(const CameraModel& camera, const omni_description::RobotHull& hull);
  RobotSelfMask(const CameraModel& camera, double hull_radius, double hull_height);

  double radius() const { return radius_; }
  double height() const { return height_; }

  // Sets (255) the robot's pixels in `mask` (CV_8UC1 of the camera's size; created zeroed if
  // empty or of another size) for the robot at `position` with heading `yaw` (NaN: unknown).
  // `turn` (rad) is how far it may have turned since, either way: each part grows by the arc
  // it sweeps. Parts outside the image or behind the camera are clipped.
  void drawImage(const Eigen::Vector2d& position, double yaw, double margin, double turn, cv::Mat& mask) const;
  void drawImage(const Eigen::Vector2d& position, double margin, cv::Mat& mask) const {
    drawImage(position, std::numeric_limits<double>::quiet_NaN(), margin, 0.0, mask);
  }
  // Sets (1) the cells whose centre lies under the hull grown by margin. `keep` is resized to
  // the grid's cells.
  void markCells(const GridSpec& grid, const Eigen::Vector2d& position, double margin,
                 std::vector<std::uint8_t>& keep) const;

 private:
  struct Part {
    // The outline is linear in its growth (each vertex meets two support lines moved out
    // alike): grown by g it is outline + g * growth, so a frame needs no solve.
    std::vector<Eigen::Vector2d> outline, growth;  // base_link, counter-clockwise; per m grown
    double height;                                 // m
    double reach;                                  // m, its farthest point from base_link's z axis
  };
  // The convex image of a vertical prism on `outline` (world) from the floor to `top` (m).
  void drawPrism(const std::vector<Eigen::Vector2d>& outline, double top, cv::Mat& mask) const;

  const CameraModel& camera_;
  double radius_, height_;
  std::vector<Part> parts_;
};

}  // namespace omni_vision

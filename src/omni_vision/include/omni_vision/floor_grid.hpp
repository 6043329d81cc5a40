// The floor grid of the obstacle map and where each of its cells is in the image (ROS-free).
//
// Geometry. The camera's focal point C stands at height h above its foot F on the floor. The
// ray from C to the floor point P of a cell runs, seen from above, along the radial line from
// F through P, and every vertical segment standing on that line projects onto one image line
// (through the image of the vertical vanishing point): the floor points and "columns" of the
// cells of one radial line lie on one image line, nearest cell lowest. Per cell this table
// holds, computed once with the exact camera model (CameraModel::worldToPixel, distortion
// included):
// - the pixel that sees the cell centre on the floor (z = 0), or none outside the image;
// - its radial distance r from F;
// - the next cell nearer to the camera along its radial line (one resolution step toward F),
//   so that a single pass over the cells in order of r walks every ray from the camera's foot
//   outwards. ObstacleMap (obstacle_map.hpp) reads the cells' states along these rays.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "omni_vision/camera_model.hpp"

namespace omni_vision {

// nav_msgs/OccupancyGrid layout: cell (i, j) spans [x0 + i·res, x0 + (i+1)·res) ×
// [y0 + j·res, y0 + (j+1)·res) in world, and is element j·width + i.
struct GridSpec {
  double origin_x = 0.0;
  double origin_y = 0.0;
  double resolution = 0.02;
  int width = 0;
  int height = 0;

  int cells() const { return width * height; }
  Eigen::Vector2d centre(int index) const {
    return {origin_x + (index % width + 0.5) * resolution, origin_y + (index / width + 0.5) * resolution};
  }
  // The cell holding (x, y), or -1 outside the grid.
  int cellAt(double x, double y) const;
};

// The bounding box, on the floor, of what the camera sees (floorFootprint at z = 0 out to
// max_range), on multiples of the resolution. Throws std::invalid_argument for a resolution
// or range that is not positive, or for more than 4 million cells.
GridSpec gridOverView(const CameraModel& camera, double resolution, double max_range);

class FloorProjection {
 public:
  FloorProjection(const CameraModel& camera, const GridSpec& grid);

  const GridSpec& grid() const { return grid_; }
  cv::Size imageSize() const { return image_size_; }
  const Eigen::Vector2d& cameraFoot() const { return foot_; }
  double cameraHeight() const { return camera_height_; }
  // Per cell: the row-major image index of its floor pixel, or -1 (outside the view).
  const std::vector<int>& floorPixel() const { return floor_pixel_; }
  // Per cell: the horizontal distance of its centre from the camera's foot (m).
  const std::vector<float>& radial() const { return radial_; }
  // Per cell: the next cell toward the camera's foot, or -1 (none in view).
  const std::vector<int>& nearer() const { return nearer_; }
  // The cells in view, nearest to the camera first.
  const std::vector<int>& order() const { return order_; }

 private:
  GridSpec grid_;
  cv::Size image_size_;
  Eigen::Vector2d foot_;
  double camera_height_;
  std::vector<int> floor_pixel_, nearer_, order_;
  std::vector<float> radial_;
};

}  // namespace omni_vision

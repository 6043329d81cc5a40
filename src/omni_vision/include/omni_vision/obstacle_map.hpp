// The obstacle map: floor cells from segmented pixels (ROS-free). Values follow
// nav_msgs/OccupancyGrid: 100 occupied, 0 free, -1 unknown.
//
// The footprint. One oblique camera sees an object's top and near sides, never the floor
// behind it. Each cell is decided by the label of the pixel that sees its floor point
// (FloorProjection), walking every ray from the camera's foot outwards (nearest cell first):
// - floor pixel: the camera sees the floor there, so the cell is FREE;
// - outside the image: UNKNOWN;
// - the robot's image: the floor is hidden only by the robot, the cell keeps its last value,
//   and is free if it has none yet (only obstacles make hidden floor unknown);
// - floor the model never learned: UNKNOWN, except floor only the robot ever hid (it stood
//   there while the floor was learned), which stays free until it is learned;
// - obstacle pixel: something stands on the cell, or stands nearer and hides its floor. Along
//   the ray the obstacle cells form runs. The first cell of a run is where the object meets
//   the floor: its floor point is seen, and the cell nearer to the camera is not covered (it is
//   the lowest obstacle pixel of the image line). An object of depth D <= max_obstacle_depth
//   stands on [s, s + D] from a run starting at radial distance s, so the run's cells up to
//   s + max_obstacle_depth are OCCUPIED. Beyond that the floor is hidden (by the object's sides
//   and top): UNKNOWN. An object no higher than H = max_obstacle_height hides floor only up
//   to (s + D) · h / (h - H) (h: the camera's height); a run that goes on past that holds a
//   second object, and starts again there.
// - cells marked `keep` (under the robot's hull) keep their last value, and are free if they
//   have none yet; they break runs. The robot never appears as an obstacle.
// So no cell an object stands on is free unless its floor pixel is (at the footprint's
// edge, within a pixel's reach), and every floor point the camera sees uncovered is free.
// The edge margin closes that gap: free cells within edge_cells (8-neighbour steps) of an
// occupied one are published at kEdgeMargin, except under the robot. A cell whose centre is just
// inside an edge, whose floor pixel straddles the edge, is then still not free. The margin's
// value, 50, is as likely occupied as not: below ROS's usual occupied threshold (map_server's
// 0.65), so a planner that adds its own safety margin round obstacles need not add this one too.
//
// Known limits: the depth of an object along the ray is not measured, so up to
// max_obstacle_depth behind its near edge counts as occupied even where it is hidden floor,
// and a deeper object's far part as unknown. An object taller than max_obstacle_height can
// make a second, wrongly placed occupied run behind it. The floor pixel is the one nearest the
// cell centre: far from the camera one pixel spans several cells, and a thin object between
// pixel centres can be missed there. Floor points below an overhang are not modelled (the
// obstacles are vertical prisms).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "omni_vision/floor_grid.hpp"

namespace omni_vision {

struct MapConfig {
  double max_obstacle_height = 0.6;  // m, below the camera
  double max_obstacle_depth = 0.35;  // m, along a camera ray
  int edge_cells = 1;                // free cells this near an occupied one are occupied
};

// Empty when usable with a camera at camera_height, else what is wrong.
std::string validate(const MapConfig& config, double camera_height);

class ObstacleMap {
 public:
  static constexpr std::int8_t kOccupied = 100, kEdgeMargin = 50, kFree = 0, kUnknown = -1;

  // Throws std::invalid_argument for a configuration validate() refuses.
  ObstacleMap(const FloorProjection& projection, const MapConfig& config);
  void setConfig(const MapConfig& config);

  // One frame's labels (CV_8UC1 PixelLabel of the projection's image size; else
  // std::invalid_argument) into the map. `keep` (one per cell, non-zero = under the robot)
  // may be empty.
  void update(const cv::Mat& labels, const std::vector<std::uint8_t>& keep);
  // Forgets everything: all unknown.
  void clear();

  // The published map: the cells' values with the edge margin.
  const std::vector<std::int8_t>& values() const { return published_; }
  const GridSpec& grid() const { return projection_.grid(); }
  // Cells published occupied or as the edge margin.
  int occupiedCount() const { return occupied_; }

 private:
  const FloorProjection& projection_;
  MapConfig config_;
  double cover_factor_ = 1.0;  // h / (h - H)
  void addEdgeMargin(const std::vector<std::uint8_t>& keep);

  std::vector<std::int8_t> values_;     // each cell's own value, kept from frame to frame
  std::vector<std::int8_t> published_;  // with the edge margin
  std::vector<float> run_start_;  // per cell: the radial distance where its run began, or -1
  std::vector<std::uint8_t> seen_;  // per cell: decided once from its own floor pixel
  int occupied_ = 0;
};

}  // namespace omni_vision

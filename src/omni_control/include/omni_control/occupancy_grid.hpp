// A plain occupancy grid in `world`, laid out as nav_msgs/OccupancyGrid (ROS-free): row-major
// cells from the origin, +x along a row, +y across rows, no rotation. Values 0–100 are the
// occupancy in per cent, −1 is unknown.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace omni_control {

// Where the cells are.
struct GridGeometry {
  double resolution = 0.02;            // m per cell side
  Eigen::Vector2d origin{0.0, 0.0};    // world position of cell (0, 0)'s lower-left corner (m)
  int width = 0, height = 0;           // cells along x, along y

  int cellCount() const { return width * height; }
  bool contains(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  int index(int cx, int cy) const { return cy * width + cx; }
  // The cell holding p (possibly outside the grid).
  Eigen::Vector2i cellOf(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre(int cx, int cy) const {
    return origin + resolution * Eigen::Vector2d(cx + 0.5, cy + 0.5);
  }
  Eigen::Vector2d centre(int index) const { return centre(index % width, index / width); }
};
// Empty when valid (positive finite resolution, finite origin, non-negative size); otherwise why not.
std::string validate(const GridGeometry& geometry);

class OccupancyGrid {
 public:
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;
  static constexpr std::int8_t kUnknown = -1;

  OccupancyGrid() = default;
  // An all-`fill` grid. Throws std::invalid_argument for an invalid geometry.
  explicit OccupancyGrid(const GridGeometry& geometry, std::int8_t fill = kUnknown);
  // Takes nav_msgs-style data (data[cy * width + cx]). Throws std::invalid_argument for an
  // invalid geometry or a size other than width × height.
  OccupancyGrid(const GridGeometry& geometry, std::vector<std::int8_t> data);

  const GridGeometry& geometry() const { return geometry_; }
  const std::vector<std::int8_t>& data() const { return data_; }
  // kUnknown outside the grid.
  std::int8_t at(int cx, int cy) const { return geometry_.contains(cx, cy) ? data_[geometry_.index(cx, cy)] : kUnknown; }
  std::int8_t at(const Eigen::Vector2d& p) const;
  void set(int cx, int cy, std::int8_t value);

 private:
  GridGeometry geometry_;
  std::vector<std::int8_t> data_;
};

}  // namespace omni_control

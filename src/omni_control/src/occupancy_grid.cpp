#include "omni_control/occupancy_grid.hpp"

#include <cmath>
#include <stdexcept>

namespace omni_control {

Eigen::Vector2i GridGeometry::cellOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d u = (p - origin) / resolution;
  return {static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y()))};
}

std::string validate(const GridGeometry& geometry) {
  if (!std::isfinite(geometry.resolution) || !(geometry.resolution > 0.0)) return "grid: resolution must be > 0";
  if (!geometry.origin.allFinite()) return "grid: the origin must be finite";
  if (geometry.width < 0 || geometry.height < 0) return "grid: width and height must be >= 0";
  return "";
}

OccupancyGrid::OccupancyGrid(const GridGeometry& geometry, std::int8_t fill)
    : OccupancyGrid(geometry, std::vector<std::int8_t>(
                                  validate(geometry).empty() ? static_cast<std::size_t>(geometry.cellCount()) : 0, fill)) {}

OccupancyGrid::OccupancyGrid(const GridGeometry& geometry, std::vector<std::int8_t> data)
    : geometry_(geometry), data_(std::move(data)) {
  const std::string reason = validate(geometry_);
  if (!reason.empty()) throw std::invalid_argument(reason);
  if (data_.size() != static_cast<std::size_t>(geometry_.cellCount()))
    throw std::invalid_argument("grid: " + std::to_string(data_.size()) + " values for " +
                                std::to_string(geometry_.width) + " x " + std::to_string(geometry_.height) + " cells");
}

std::int8_t OccupancyGrid::at(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = geometry_.cellOf(p);
  return at(c.x(), c.y());
}

void OccupancyGrid::set(int cx, int cy, std::int8_t value) {
  if (!geometry_.contains(cx, cy)) throw std::out_of_range("grid: no cell (" + std::to_string(cx) + ", " + std::to_string(cy) + ")");
  data_[geometry_.index(cx, cy)] = value;
}

}  // namespace omni_control

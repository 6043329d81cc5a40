// Where the robot's centre may go on an occupancy grid (ROS-free): occupied cells, and unknown
// ones unless allowed, are inflated by the robot's footprint radius plus a safety margin; the
// centre must also stay inside the allowed goal area (GoalArea: the workspace cut to the
// camera's floor footprint).
//
// Out-of-view cells (outside the grid, or outside the camera's floor footprint when one is
// known) block nothing: they are not inflated, and the allowed area alone bounds the centre
// there, so the view's edge does not shrink the workspace. The planning domain is the grid
// grown to cover the allowed area.
//
// The robot's own footprint is always traversable: blocking cells under it are its own (the
// camera sees the robot, or does not see the floor beneath it) and are ignored, and from a
// start inside the inflation or outside the area the robot may move out along cells whose
// cost does not grow (its escape region).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/goal_validation.hpp"
#include "omni_control/occupancy_grid.hpp"

namespace omni_control {

struct InflationOptions {
  // m from the robot's centre to its farthest point on the floor (footprintRadius() of the URDF).
  double robot_radius = 0.165;
  double safety_margin = 0.05;      // m added to it
  bool unknown_traversable = false;  // unseen floor in view: blocked, or free (not inflated)
  // A value at or above this (0–100) is occupied: map_server's usual occupied_thresh, 0.65.
  // omni_vision's obstacle map publishes its edge margin (cells that may straddle an obstacle's
  // edge) at 50, below it: the safety margin already keeps the robot off the obstacle's edge.
  int occupied_threshold = 65;
};
// Empty when valid; otherwise names the field.
std::string validate(const InflationOptions& options);

class InflatedGrid {
 public:
  enum class Cell : std::uint8_t {
    Free,         // the robot's centre may be here
    Occupied,     // an obstacle, in view
    Unknown,      // unseen floor in view (only when unknown floor is not traversable)
    Inflated,     // within the inflation of an occupied or unknown cell
    OutsideArea,  // outside the allowed goal area (or outside the domain)
  };

  InflatedGrid() = default;
  // `robot`: the robot's centre, whose footprint stays traversable; none clears nothing.
  // Throws std::invalid_argument for invalid options.
  InflatedGrid(const OccupancyGrid& grid, const GoalArea& area, const InflationOptions& options,
               const std::optional<Eigen::Vector2d>& robot = std::nullopt);

  // The planning domain: the grid's cells, grown to cover the allowed area.
  const GridGeometry& geometry() const { return geometry_; }
  const InflationOptions& options() const { return options_; }
  double inflationRadius() const { return options_.robot_radius + options_.safety_margin; }
  // Least distance (m) from the robot's centre to the centre of a blocking cell: the inflation
  // radius plus half a cell, since an obstacle may fill its cell up to the edge facing the robot.
  double clearanceThreshold() const { return threshold_; }

  Cell cell(int index) const { return cells_[index]; }
  // OutsideArea outside the domain.
  Cell cellAt(const Eigen::Vector2d& p) const;
  // m from the cell's centre to the nearest blocking cell's centre; infinite when none blocks.
  double clearance(int index) const { return clearance_[index]; }
  // Clearance at p, interpolated between the four nearest cell centres; 0 outside the domain.
  double clearanceAt(const Eigen::Vector2d& p) const;
  // On the robot's way out of the inflation or into the area (see the file comment).
  bool escape(int index) const { return escape_[index] != 0; }
  bool traversable(int index) const { return cells_[index] == Cell::Free || escape_[index] != 0; }
  // Whether the robot's centre may be at p / move straight from a to b. The clearance is checked
  // every half cell along the segment, interpolated; the area exactly at those points, and near
  // its edges the segment may not cross one (a reflex corner between two samples).
  // `escape` false: the robot's escape region does not count (for goals).
  bool pointFree(const Eigen::Vector2d& p, bool escape = true) const;
  bool segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // The domain cell holding p, or −1 outside the domain.
  int indexOf(const Eigen::Vector2d& p) const;

  // For display, nav_msgs/OccupancyGrid values over geometry(): 100 occupied or unknown, 99
  // inflated, 0 free (escape cells too), −1 outside the area.
  std::vector<std::int8_t> costmap() const;

 private:
  void computeClearance(const std::vector<std::uint8_t>& blocking);
  void computeEscape(const Eigen::Vector2d& robot);
  // What leaving a non-traversable cell is worth: 0 when free, larger further inside the
  // inflation and (far larger) further outside the area.
  double escapeCost(int index) const;
  // Whether a-b properly crosses an edge of the workspace or the footprint.
  bool crossesAreaEdge(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Signed m inside the allowed area less the margin, exact (the polygons'), at p.
  double areaDistance(const Eigen::Vector2d& p) const;

  GridGeometry geometry_;
  InflationOptions options_;
  double threshold_ = 0.0;
  std::vector<Cell> cells_;
  std::vector<double> clearance_;
  std::vector<float> area_distance_;  // at the cell centres: signed m inside the allowed area less the margin
  Workspace workspace_;
  std::optional<Workspace> footprint_;  // the camera's floor footprint, when known
  bool no_area_ = true;                 // nothing is allowed
  std::vector<std::uint8_t> escape_;
};

const char* toString(InflatedGrid::Cell cell);

}  // namespace omni_control

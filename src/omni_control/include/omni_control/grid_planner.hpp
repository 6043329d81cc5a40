// A global planner on an inflated occupancy grid (ROS-free): Lazy Theta*, an any-angle A*
// whose nodes are the cell centres and whose edges are straight segments checked against the
// inflated map, so paths bend only at the corners of the inflated obstacles. The path's few
// vertices are then pulled taut, and the heading is spread along its length.
//
// Goals are refused with the reason, and the nearest free pose when the goal is blocked:
// outside the allowed area, inside an obstacle, on unknown floor, in an obstacle's inflation;
// a goal that cannot be reached gets "no path".
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/goal_validation.hpp"
#include "omni_control/grid_inflation.hpp"
#include "omni_control/kinematics.hpp"
#include "omni_control/occupancy_grid.hpp"

namespace omni_control {

struct PlanResult {
  enum class Status {
    Planned,
    InvalidInput,     // non-finite poses, an empty map
    GoalOutsideArea,  // outside the allowed goal area
    GoalInObstacle,   // on an occupied cell
    GoalOnUnknown,    // on unseen floor (when unknown floor is not traversable)
    GoalInInflation,  // too close to an obstacle or unseen floor for the robot's footprint
    NoPath,
  };
  Status status = Status::InvalidInput;
  std::string message;  // empty when planned; otherwise the reason, as a sentence
  // Start to goal: the start pose, the path's corners, the goal pose; the heading runs from
  // the start's to the goal's the short way, in proportion to the distance travelled.
  std::vector<Pose2D> path;
  double length = 0.0;  // m
  // For a blocked goal: the free pose nearest it that the robot can reach, at the goal's heading.
  std::optional<Pose2D> nearest_free;
  std::size_t expansions = 0;  // search effort, for benchmarks

  bool planned() const { return status == Status::Planned; }
};
const char* toString(PlanResult::Status status);

struct PlannerOptions {
  // 0: the corners only (each a stop for PathTrajectory when sharper than its corner_angle).
  // > 0: poses every this many m between them too.
  double densify_spacing = 0.0;
};

class GridPlanner {
 public:
  explicit GridPlanner(const PlannerOptions& options = {}) : options_(options) {}

  // Plans on `map`, which must have been inflated with its robot at `start` (so that the
  // robot's footprint there is traversable).
  PlanResult plan(const InflatedGrid& map, const Pose2D& start, const Pose2D& goal);
  // Inflates `grid` for `start`, then plans.
  PlanResult plan(const OccupancyGrid& grid, const GoalArea& area, const InflationOptions& inflation,
                  const Pose2D& start, const Pose2D& goal);

 private:
  // Lazy Theta* from the start's cell to the goal's; the corners, start to goal (empty: no path).
  std::vector<Eigen::Vector2d> search(const InflatedGrid& map, const Eigen::Vector2d& start,
                                      const Eigen::Vector2d& goal, std::size_t& expansions);
  // The reachable free pose nearest `goal` (nullopt when there is none).
  std::optional<Pose2D> nearestFree(const InflatedGrid& map, const Pose2D& start, const Pose2D& goal);

  PlannerOptions options_;
  // Search state, kept between plans to spare the allocations.
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<std::uint32_t> visited_;  // == generation_: g_ and parent_ are set in this search
  std::vector<std::uint32_t> closed_;   // == generation_: expanded in this search
  std::uint32_t generation_ = 0;
};

// Pulls a polyline taut: keeps a vertex only where the straight line past it is blocked.
std::vector<Eigen::Vector2d> shortenPath(const InflatedGrid& map, const std::vector<Eigen::Vector2d>& points);
// Poses through `points` (at least two), the heading turned from start_yaw to goal_yaw the
// short way in proportion to the length travelled; spacing > 0 adds a pose every `spacing` m.
std::vector<Pose2D> withHeading(const std::vector<Eigen::Vector2d>& points, double start_yaw, double goal_yaw,
                                double spacing = 0.0);
double pathLength(const std::vector<Pose2D>& path);

}  // namespace omni_control

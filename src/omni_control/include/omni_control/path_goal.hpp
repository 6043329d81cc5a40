// A path as the follower takes it (ROS-free): waypoints in world, whether their times are
// the timing, when a timed path starts, and a speed cap. Also what turns a path message's
// stamps into that timing, and the rviz waypoint collector.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/path_trajectory.hpp"

namespace omni_control {

struct PathGoal {
  std::vector<PathWaypoint> waypoints;  // in world; the first segment starts at the robot
  bool timed = false;                   // the waypoints' times are the timing
  double start_time = -1.0;             // s of ROS time a timed path starts at; < 0: at once
  double max_speed = 0.0;               // m/s along the path; 0: the configured limit
  const Pose2D& last() const { return waypoints.back().pose; }
};

// A goal pose as a path of one waypoint: the robot's pose to it.
PathGoal singleGoal(const Pose2D& goal);

// The timing of a path message: every stamp zero is an untimed path; every stamp later than
// the header's, increasing, is a timed one with times relative to the header stamp, which is
// the start (zero: on receipt). Anything else is refused: empty when taken, otherwise why.
std::string readTiming(double header_stamp, const std::vector<double>& stamps, PathGoal& goal);

// Empty when every waypoint of `goal` is acceptable to `check` (a position check), else the
// first refusal, naming the waypoint.
template <typename Check>
std::string checkWaypoints(const PathGoal& goal, Check check) {
  if (goal.waypoints.empty()) return "the path is empty";
  for (std::size_t i = 0; i < goal.waypoints.size(); ++i) {
    const std::string why = check(goal.waypoints[i].pose);
    if (!why.empty()) return "waypoint " + std::to_string(i) + ": " + why;
  }
  return "";
}

// rviz's waypoints: "Publish Point" clicks add points, the next "2D Nav Goal" ends the path
// there. A clicked point has no heading: the heading turns evenly with the distance from the
// robot's to the goal's, the short way.
class WaypointCollector {
 public:
  // At most this many points are kept; a click beyond is refused.
  static constexpr std::size_t kMaxPoints = 200;
  // False (and nothing kept) for a non-finite point or one too many.
  bool add(const Eigen::Vector2d& point);
  void clear() { points_.clear(); }
  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  bool empty() const { return points_.empty(); }
  // The path from `robot` through the points to `goal`, the points cleared.
  PathGoal finish(const Pose2D& robot, const Pose2D& goal);

 private:
  std::vector<Eigen::Vector2d> points_;
};

}  // namespace omni_control

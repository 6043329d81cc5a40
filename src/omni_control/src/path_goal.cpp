#include "omni_control/path_goal.hpp"

#include <cmath>

#include "omni_description/validation.hpp"

namespace omni_control {

PathGoal singleGoal(const Pose2D& goal) {
  PathGoal g;
  g.waypoints.push_back({goal, 0.0});
  return g;
}

std::string readTiming(double header_stamp, const std::vector<double>& stamps, PathGoal& goal) {
  using omni_description::formatNumber;
  if (stamps.size() != goal.waypoints.size()) return "the path has " + std::to_string(stamps.size()) + " stamps for " +
                                                     std::to_string(goal.waypoints.size()) + " waypoints";
  if (!std::isfinite(header_stamp) || header_stamp < 0.0) return "the header stamp is not a time";
  bool all_zero = true;
  for (double s : stamps) all_zero = all_zero && s == 0.0;
  goal.timed = !all_zero;
  goal.start_time = -1.0;
  if (all_zero) return "";
  double previous = header_stamp;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (!std::isfinite(stamps[i]) || stamps[i] <= previous)
      return "waypoint " + std::to_string(i) + " is stamped " + formatNumber(stamps[i]) + " s, not after " +
             (i == 0 ? "the header's " : "the previous ") + formatNumber(previous) +
             " s (allowed: every stamp zero, untimed, or each later than the one before, from the header's)";
    goal.waypoints[i].time = stamps[i] - header_stamp;
    previous = stamps[i];
  }
  if (header_stamp > 0.0) goal.start_time = header_stamp;
  return "";
}

bool WaypointCollector::add(const Eigen::Vector2d& point) {
  if (!point.allFinite() || points_.size() >= kMaxPoints) return false;
  points_.push_back(point);
  return true;
}

PathGoal WaypointCollector::finish(const Pose2D& robot, const Pose2D& goal) {
  std::vector<Eigen::Vector2d> corners{{robot.x, robot.y}};
  corners.insert(corners.end(), points_.begin(), points_.end());
  corners.emplace_back(goal.x, goal.y);
  double total = 0.0;
  for (std::size_t i = 1; i < corners.size(); ++i) total += (corners[i] - corners[i - 1]).norm();
  const double turn = wrapAngle(goal.yaw - robot.yaw);
  PathGoal path;
  double along = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    along += (corners[i + 1] - corners[i]).norm();
    const double share = total > 0.0 ? along / total : 1.0;
    path.waypoints.push_back({{points_[i].x(), points_[i].y(), wrapAngle(robot.yaw + share * turn)}, 0.0});
  }
  path.waypoints.push_back({goal, 0.0});
  points_.clear();
  return path;
}

}  // namespace omni_control

// Goals planned round the obstacles the camera maps (ROS-free): the newest obstacle map, the
// plan of a goal through every one of its waypoints (each segment planned on the inflated
// map), and, while a planned goal runs, the decision at each new map: go on, plan again from
// where the robot is (an obstacle appeared on the way ahead), or brake at once (it appeared
// nearer than the robot can stop in) and then plan again.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/goal_validation.hpp"
#include "omni_control/grid_inflation.hpp"
#include "omni_control/grid_planner.hpp"
#include "omni_control/path_check.hpp"
#include "omni_control/path_goal.hpp"

namespace omni_control {

struct NavigatorConfig {
  InflationOptions inflation;
  BrakingOptions braking;
  double map_timeout = 0.5;  // s: an older map stops a planned goal, as a stale pose does
};
// Empty when valid; otherwise names the parameter, its value and what is allowed.
std::string validate(const NavigatorConfig& config);

// A goal's plan: the path the follower runs, and where the goal's own waypoints lie on it.
struct NavigationPlan {
  bool ok = false;
  PlanResult::Status status = PlanResult::Status::InvalidInput;
  std::string reason;                // why not, naming the waypoint (and the nearest free pose)
  PathGoal path;                     // the corners of every segment, then the goal's waypoint
  std::vector<std::size_t> goal_waypoint;  // per path waypoint: the goal's waypoint it is, or npos
  std::vector<Pose2D> poses;         // the robot, then path's waypoints (for display)
  double length = 0.0;               // m
};

class Navigator {
 public:
  explicit Navigator(NavigatorConfig config = {});
  // Empty when taken; the config is unchanged otherwise.
  std::string setConfig(const NavigatorConfig& config);
  const NavigatorConfig& config() const { return config_; }

  // The newest map, measured at `stamp` (s).
  void setMap(OccupancyGrid map, double stamp);
  bool hasMap() const { return map_.has_value(); }
  double mapStamp() const { return map_stamp_; }
  // Whether the newest map is younger than map_timeout at `now`.
  bool mapFresh(double now) const;

  // Plans `goal` from `robot` on the newest map: the robot to the first waypoint, then each
  // waypoint to the next, round the inflated obstacles and inside `area`. A timed goal is
  // refused (a detour would break its timing), and so is any goal without a map.
  NavigationPlan plan(const PathGoal& goal, const Pose2D& robot, const GoalArea& area);

  // The running goal's plan, from now on (the goal itself, to plan again its remaining waypoints).
  void follow(const PathGoal& goal, const NavigationPlan& plan);
  void forget();
  bool following() const { return following_; }
  const NavigationPlan& current() const { return current_; }

  enum class Action { Continue, Replan, Brake };
  struct Check {
    Action action = Action::Continue;
    PathBlockage blockage;
    double stopping_distance = 0.0;
    PathGoal remaining;  // the goal's waypoints not yet passed, to plan again
  };
  // The running plan against the newest map, with the robot at `robot` moving at `velocity`
  // (world) and `progress` (0-1) along the plan.
  Check check(const Pose2D& robot, const Eigen::Vector2d& velocity, double progress, const GoalArea& area);

  // The last inflated map (empty before the first check or plan), for display.
  const InflatedGrid& inflated() const { return inflated_; }

 private:
  // The plan's waypoints after `progress` of its length (the index of the first).
  std::size_t nextWaypoint(double progress) const;
  const InflatedGrid& inflate(const GoalArea& area, const Pose2D& robot);

  NavigatorConfig config_;
  std::optional<OccupancyGrid> map_;
  double map_stamp_ = -1.0;
  InflatedGrid inflated_;
  GridPlanner planner_;
  PathMonitor monitor_;
  bool following_ = false;
  PathGoal goal_;
  NavigationPlan current_;
  std::vector<double> cumulative_;  // m along the plan to each of its waypoints
};

const char* toString(Navigator::Action action);

}  // namespace omni_control

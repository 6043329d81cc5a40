#include "omni_control/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <sstream>

#include "omni_description/validation.hpp"

namespace omni_control {

using omni_description::formatNumber;

namespace {
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
}

std::string validate(const NavigatorConfig& c) {
  if (const std::string e = validate(c.inflation); !e.empty()) return e;
  if (const std::string e = validate(c.braking); !e.empty()) return e;
  if (!(std::isfinite(c.map_timeout) && c.map_timeout > 0.0 && c.map_timeout <= 10.0))
    return "navigation/map_timeout is " + formatNumber(c.map_timeout) + " s; allowed: (0, 10]";
  return {};
}

const char* toString(Navigator::Action action) {
  switch (action) {
    case Navigator::Action::Continue: return "continue";
    case Navigator::Action::Replan: return "replan";
    case Navigator::Action::Brake: return "brake";
  }
  return "?";
}

Navigator::Navigator(NavigatorConfig config) : config_(config), monitor_(config.braking) {
  if (const std::string e = validate(config_); !e.empty()) throw std::invalid_argument(e);
}

std::string Navigator::setConfig(const NavigatorConfig& config) {
  if (const std::string e = validate(config); !e.empty()) return e;
  config_ = config;
  monitor_ = PathMonitor(config.braking);
  return {};
}

void Navigator::setMap(OccupancyGrid map, double stamp) {
  map_ = std::move(map);
  map_stamp_ = stamp;
}

bool Navigator::mapFresh(double now) const { return map_ && now - map_stamp_ <= config_.map_timeout; }

const InflatedGrid& Navigator::inflate(const GoalArea& area, const Pose2D& robot) {
  inflated_ = InflatedGrid(*map_, area, config_.inflation, Eigen::Vector2d(robot.x, robot.y));
  return inflated_;
}

NavigationPlan Navigator::plan(const PathGoal& goal, const Pose2D& robot, const GoalArea& area) {
  NavigationPlan out;
  if (!map_) {
    out.reason = "no obstacle map to plan on";
    return out;
  }
  if (goal.waypoints.empty()) {
    out.reason = "the path is empty";
    return out;
  }
  if (goal.timed) {
    out.reason = "a timed path cannot be planned round obstacles (its stamps would no longer hold)";
    return out;
  }
  const InflatedGrid& map = inflate(area, robot);
  out.path.max_speed = goal.max_speed;
  out.poses.push_back(robot);
  // The robot's own footprint counts as free for the first segment only: later segments start
  // where it is not yet (at a waypoint the first segment found free), on one map without it.
  std::optional<InflatedGrid> without_robot;
  Pose2D from = robot;
  for (std::size_t i = 0; i < goal.waypoints.size(); ++i) {
    const Pose2D& to = goal.waypoints[i].pose;
    if (i == 1) without_robot.emplace(*map_, area, config_.inflation);
    const PlanResult r = planner_.plan(i == 0 ? map : *without_robot, from, to);
    if (!r.planned()) {
      out.status = r.status;
      std::ostringstream s;
      if (goal.waypoints.size() > 1) s << "waypoint " << i << ": ";
      s << r.message;
      out.reason = s.str();
      return out;
    }
    for (std::size_t k = 1; k + 1 < r.path.size(); ++k) {
      out.path.waypoints.push_back({r.path[k], 0.0});
      out.goal_waypoint.push_back(kNone);
      out.poses.push_back(r.path[k]);
    }
    // The segment ends at the goal's own pose, whatever the planner interpolated (and even
    // were its path only the start).
    out.path.waypoints.push_back({to, 0.0});
    out.goal_waypoint.push_back(i);
    out.poses.push_back(to);
    out.length += r.length;
    from = to;
  }
  out.ok = true;
  out.status = PlanResult::Status::Planned;
  return out;
}

void Navigator::follow(const PathGoal& goal, const NavigationPlan& plan) {
  following_ = true;
  goal_ = goal;
  current_ = plan;
  cumulative_.assign(plan.path.waypoints.size(), 0.0);
  double s = 0.0;
  Pose2D prev = plan.poses.empty() ? Pose2D{} : plan.poses.front();
  for (std::size_t i = 0; i < plan.path.waypoints.size(); ++i) {
    const Pose2D& p = plan.path.waypoints[i].pose;
    s += std::hypot(p.x - prev.x, p.y - prev.y);
    cumulative_[i] = s;
    prev = p;
  }
}

void Navigator::forget() {
  following_ = false;
  goal_ = PathGoal();
  current_ = NavigationPlan();
  cumulative_.clear();
}

std::size_t Navigator::nextWaypoint(double progress) const {
  const double total = cumulative_.empty() ? 0.0 : cumulative_.back();
  const double s = std::clamp(progress, 0.0, 1.0) * total;
  std::size_t i = 0;
  while (i + 1 < cumulative_.size() && cumulative_[i] <= s + 1e-6) ++i;
  return i;
}

Navigator::Check Navigator::check(const Pose2D& robot, const Eigen::Vector2d& velocity, double progress,
                                  const GoalArea& area) {
  Check c;
  if (!following_ || !map_ || current_.path.waypoints.empty()) return c;
  const std::size_t next = nextWaypoint(progress);
  std::vector<Pose2D> ahead;
  for (std::size_t i = next; i < current_.path.waypoints.size(); ++i) ahead.push_back(current_.path.waypoints[i].pose);
  const PathMonitor::Decision d = monitor_.check(inflate(area, robot), ahead, robot, velocity);
  c.blockage = d.blockage;
  c.stopping_distance = d.stopping_distance;
  c.action = d.action == PathMonitor::Action::Brake    ? Action::Brake
             : d.action == PathMonitor::Action::Replan ? Action::Replan
                                                       : Action::Continue;
  // The goal's waypoints still ahead: those whose place on the plan is at or after `next`.
  std::size_t first_goal = goal_.waypoints.size() - 1;
  for (std::size_t i = next; i < current_.goal_waypoint.size(); ++i)
    if (current_.goal_waypoint[i] != kNone) {
      first_goal = current_.goal_waypoint[i];
      break;
    }
  c.remaining = goal_;
  c.remaining.waypoints.erase(c.remaining.waypoints.begin(),
                              c.remaining.waypoints.begin() + static_cast<std::ptrdiff_t>(first_goal));
  return c;
}

}  // namespace omni_control

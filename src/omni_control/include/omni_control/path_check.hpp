// Whether the path being driven is still free on the latest map, and what to do when it is
// not (ROS-free): replan while the robot can still stop short of the blockage, brake first
// when it cannot.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/grid_inflation.hpp"
#include "omni_control/kinematics.hpp"

namespace omni_control {

struct PathBlockage {
  bool blocked = false;
  // m along the path from the robot's place on it to the first blocked point.
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector2d point{0.0, 0.0};  // the first blocked point
  std::size_t segment = 0;          // the path segment holding it (from path[segment])
};

// Checks the rest of `path` on `map` (inflated with its robot at `robot`): from the point of the
// path nearest the robot to the end, every `step` m (0: half a cell). A path of one pose is
// the straight line from the robot to it.
PathBlockage findBlockage(const InflatedGrid& map, const std::vector<Pose2D>& path, const Eigen::Vector2d& robot,
                          double step = 0.0);

// m the robot needs to stop from `speed`: v² / (2 deceleration) + margin.
double stoppingDistance(double speed, double deceleration, double margin);

struct BrakingOptions {
  double deceleration = 1.14;  // m/s², along the path (the trajectory's linear braking limit)
  double margin = 0.05;        // m added to the braking distance (latency, tracking error)
};
// Empty when valid; otherwise names the field.
std::string validate(const BrakingOptions& options);

class PathMonitor {
 public:
  enum class Action {
    Continue,  // the rest of the path is free
    Replan,    // blocked beyond the stopping distance: plan again, on the move
    Brake,     // blocked within it: stop now, then plan again
  };
  struct Decision {
    Action action = Action::Continue;
    PathBlockage blockage;
    double stopping_distance = 0.0;  // m
  };

  // Throws std::invalid_argument for invalid options.
  explicit PathMonitor(const BrakingOptions& options = {});
  // `velocity`: the robot's world velocity (m/s; the angular part is not used).
  Decision check(const InflatedGrid& map, const std::vector<Pose2D>& path, const Pose2D& robot,
                 const Eigen::Vector2d& velocity) const;

 private:
  BrakingOptions options_;
};

const char* toString(PathMonitor::Action action);

}  // namespace omni_control

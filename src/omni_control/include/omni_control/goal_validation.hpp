// Goal checks before a goal is accepted (ROS-free): finite values, a unit quaternion that
// only turns about z, and a position inside the workspace. The frame check and the
// transform into `world` are the ROS layer's (tf2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/trajectory.hpp"

namespace omni_control {

// A simple polygon in world (x, y); the robot's centre must stay `margin` inside it.
class Workspace {
 public:
  Workspace() = default;
  // Throws std::invalid_argument for fewer than three finite vertices or a zero area.
  explicit Workspace(std::vector<Eigen::Vector2d> vertices, double margin = 0.0);
  static Workspace rectangle(double x_min, double x_max, double y_min, double y_max, double margin = 0.0);
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  double margin() const { return margin_; }
  bool empty() const { return vertices_.empty(); }
  // Signed distance from the boundary: positive inside (m).
  double signedDistance(const Eigen::Vector2d& p) const;
  bool contains(const Eigen::Vector2d& p) const { return signedDistance(p) >= margin_; }

 private:
  std::vector<Eigen::Vector2d> vertices_;
  double margin_ = 0.0;
};

// A goal pose in world from a position and quaternion: nullopt with `reason` set when the
// values are not finite, the quaternion is not of unit length, or it tilts the robot.
std::optional<Pose2D> poseFromQuaternion(double x, double y, double z, double qx, double qy, double qz,
                                         double qw, std::string& reason);

// Empty when `goal` (in world) is acceptable; otherwise why not.
std::string checkGoal(const Pose2D& goal, const Workspace& workspace);

}  // namespace omni_control

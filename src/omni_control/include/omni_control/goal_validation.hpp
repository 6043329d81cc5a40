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

// Twice the signed area of a polygon: positive when its vertices run counter-clockwise.
double twiceSignedArea(const std::vector<Eigen::Vector2d>& polygon);
// True for a convex polygon of at least three vertices, in either orientation (collinear
// vertices allowed).
bool isConvex(const std::vector<Eigen::Vector2d>& polygon);
// Sutherland-Hodgman: the part of `subject` (any simple polygon) inside `convex_clip` (convex,
// either orientation). Counter-clockwise when `subject` is; empty when they do not overlap
// (or touch only along an edge or at a point).
std::vector<Eigen::Vector2d> clipToConvex(const std::vector<Eigen::Vector2d>& subject,
                                          const std::vector<Eigen::Vector2d>& convex_clip);

// Where goals are allowed: the configured workspace and, once the tracker has published it,
// the camera's floor footprint (where it sees the robot's centre ball). With no footprint the
// workspace alone applies.
class GoalArea {
 public:
  GoalArea() = default;
  explicit GoalArea(Workspace workspace);
  const Workspace& workspace() const { return workspace_; }
  // Takes a footprint (world x, y): empty when taken, otherwise why it was refused (too few or
  // non-finite vertices, no area, or neither it nor the workspace convex); a refused one
  // leaves the area as it was.
  std::string setFootprint(const std::vector<Eigen::Vector2d>& footprint);
  void clearFootprint();
  bool hasFootprint() const { return !footprint_.empty(); }
  const std::vector<Eigen::Vector2d>& footprint() const { return footprint_.vertices(); }
  // The workspace cut to the footprint (the workspace itself without one); empty when the
  // two do not overlap, and then no goal is allowed. Counter-clockwise.
  const std::vector<Eigen::Vector2d>& allowed() const { return allowed_; }
  // Empty when `goal` (in world) is acceptable; otherwise why not. The robot's centre must
  // stay the workspace's margin inside both polygons.
  std::string check(const Pose2D& goal) const;

 private:
  Workspace workspace_;
  Workspace footprint_;  // empty: none known
  std::vector<Eigen::Vector2d> allowed_;
};

}  // namespace omni_control

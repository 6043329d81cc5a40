// An obstacle of the simulated world (ROS-free): a vertical box or cylinder standing on the
// floor, still or moving at a constant velocity like a person walking through. Its pose is a
// function of time alone, so that the physics and the simulated camera agree on it exactly.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace omni_sim {

struct Obstacle {
  enum class Shape { Box, Cylinder };
  std::string name;
  Shape shape = Shape::Box;
  double x = 0.0, y = 0.0, yaw = 0.0;  // footprint centre and heading at time `since` (world)
  double size_x = 0.1;                  // m; a cylinder's diameter
  double size_y = 0.1;                  // m; a cylinder's too (kept equal to size_x)
  double height = 0.1;                  // m
  Eigen::Vector3d rgb{0.5, 0.5, 0.5};
  double vx = 0.0, vy = 0.0;            // m/s in world
  double since = 0.0;                   // s of simulated time

  bool moving() const { return vx != 0.0 || vy != 0.0; }
  // The footprint centre at time t.
  Eigen::Vector2d centreAt(double t) const;
  // The footprint's corners at time t (a cylinder's bounding square), counter-clockwise.
  std::vector<Eigen::Vector2d> cornersAt(double t) const;
  // Whether the floor point p (world) is inside the footprint at time t.
  bool covers(const Eigen::Vector2d& p, double t) const;
};

constexpr double kMaxObstacleSpeed = 0.2;  // m/s

// "box" / "cylinder"; throws std::invalid_argument naming the allowed values.
Obstacle::Shape obstacleShapeByName(const std::string& name);
const char* obstacleShapeName(Obstacle::Shape shape);

// Why an obstacle cannot be placed ("" if it can): the name, finite values, sizes in
// (0, 10] m, a height in (0, 5] m, colours in [0, 1], a speed of at most kMaxObstacleSpeed.
std::string validate(const Obstacle& o);

}  // namespace omni_sim

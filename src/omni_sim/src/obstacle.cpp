#include "omni_sim/obstacle.hpp"

#include <cmath>
#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_sim {

using omni_description::formatNumber;

Eigen::Vector2d Obstacle::centreAt(double t) const {
  const double dt = t - since;
  return {x + vx * dt, y + vy * dt};
}

std::vector<Eigen::Vector2d> Obstacle::cornersAt(double t) const {
  const Eigen::Vector2d c = centreAt(t);
  const Eigen::Vector2d ax(std::cos(yaw), std::sin(yaw)), ay(-ax.y(), ax.x());
  const double hx = 0.5 * size_x, hy = 0.5 * (shape == Shape::Cylinder ? size_x : size_y);
  return {c - hx * ax - hy * ay, c + hx * ax - hy * ay, c + hx * ax + hy * ay, c - hx * ax + hy * ay};
}

bool Obstacle::covers(const Eigen::Vector2d& p, double t) const {
  const Eigen::Vector2d d = p - centreAt(t);
  if (shape == Shape::Cylinder) return d.squaredNorm() <= 0.25 * size_x * size_x;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double lx = c * d.x() + s * d.y(), ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= 0.5 * size_x && std::abs(ly) <= 0.5 * size_y;
}

Obstacle::Shape obstacleShapeByName(const std::string& name) {
  if (name == "box") return Obstacle::Shape::Box;
  if (name == "cylinder") return Obstacle::Shape::Cylinder;
  throw std::invalid_argument("shape '" + name + "' is not known; allowed: box, cylinder");
}

const char* obstacleShapeName(Obstacle::Shape shape) { return shape == Obstacle::Shape::Box ? "box" : "cylinder"; }

std::string validate(const Obstacle& o) {
  if (o.name.empty()) return "the name is empty";
  const std::string who = "obstacle '" + o.name + "': ";
  for (double v : {o.x, o.y, o.yaw, o.vx, o.vy, o.since})
    if (!std::isfinite(v)) return who + "a pose or velocity value is " + formatNumber(v);
  auto size_ok = [](double v, double max) { return std::isfinite(v) && v > 0.0 && v <= max; };
  if (!size_ok(o.size_x, 10.0)) return who + "size_x " + formatNumber(o.size_x) + " m is not in (0, 10]";
  if (o.shape == Obstacle::Shape::Box && !size_ok(o.size_y, 10.0))
    return who + "size_y " + formatNumber(o.size_y) + " m is not in (0, 10]";
  if (!size_ok(o.height, 5.0)) return who + "height " + formatNumber(o.height) + " m is not in (0, 5]";
  for (int i = 0; i < 3; ++i)
    if (!(o.rgb[i] >= 0.0 && o.rgb[i] <= 1.0))
      return who + "colour (" + formatNumber(o.rgb[0]) + ", " + formatNumber(o.rgb[1]) + ", " +
             formatNumber(o.rgb[2]) + ") is not RGB in [0, 1]";
  const double speed = std::hypot(o.vx, o.vy);
  if (speed > kMaxObstacleSpeed + 1e-12)
    return who + "speed " + formatNumber(speed) + " m/s is over the " + formatNumber(kMaxObstacleSpeed) +
           " m/s allowed";
  return {};
}

}  // namespace omni_sim

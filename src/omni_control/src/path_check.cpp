#include "omni_control/path_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni_control {

PathBlockage findBlockage(const InflatedGrid& map, const std::vector<Pose2D>& path, const Eigen::Vector2d& robot,
                          double step) {
  PathBlockage out;
  if (path.empty()) return out;
  if (!(step > 0.0)) step = 0.5 * map.geometry().resolution;
  std::vector<Eigen::Vector2d> points;
  if (path.size() == 1) points.push_back(robot);
  for (const Pose2D& p : path) points.push_back({p.x, p.y});

  // Where the robot is along the path: the nearest point of its segments (the first on a tie).
  std::size_t from_segment = 0;
  Eigen::Vector2d from = points.front();
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const Eigen::Vector2d a = points[k], e = points[k + 1] - a;
    const double s = e.squaredNorm() > 0.0 ? std::clamp((robot - a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + s * e;
    const double d = (q - robot).norm();
    if (d < nearest - 1e-12) {
      nearest = d;
      from_segment = k;
      from = q;
    }
  }

  double travelled = 0.0;
  for (std::size_t k = from_segment; k + 1 < points.size(); ++k) {
    const Eigen::Vector2d a = k == from_segment ? from : points[k], b = points[k + 1];
    const double length = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int m = (k == from_segment ? 0 : 1); m <= steps; ++m) {
      const double u = static_cast<double>(m) / steps;
      const Eigen::Vector2d p = a + u * (b - a);
      if (!map.pointFree(p)) {
        out.blocked = true;
        out.distance = travelled + u * length;
        out.point = p;
        out.segment = path.size() == 1 ? 0 : k;
        return out;
      }
    }
    travelled += length;
  }
  return out;
}

double stoppingDistance(double speed, double deceleration, double margin) {
  return speed * speed / (2.0 * deceleration) + margin;
}

std::string validate(const BrakingOptions& options) {
  if (!std::isfinite(options.deceleration) || !(options.deceleration > 0.0)) return "braking: deceleration must be > 0";
  if (!std::isfinite(options.margin) || options.margin < 0.0) return "braking: margin must be >= 0";
  return "";
}

PathMonitor::PathMonitor(const BrakingOptions& options) : options_(options) {
  const std::string reason = validate(options);
  if (!reason.empty()) throw std::invalid_argument(reason);
}

PathMonitor::Decision PathMonitor::check(const InflatedGrid& map, const std::vector<Pose2D>& path, const Pose2D& robot,
                                         const Eigen::Vector2d& velocity) const {
  Decision out;
  const double speed = velocity.allFinite() ? velocity.norm() : std::numeric_limits<double>::infinity();
  out.stopping_distance = stoppingDistance(speed, options_.deceleration, options_.margin);
  out.blockage = findBlockage(map, path, {robot.x, robot.y});
  if (!out.blockage.blocked) return out;
  out.action = out.blockage.distance <= out.stopping_distance ? Action::Brake : Action::Replan;
  return out;
}

const char* toString(PathMonitor::Action action) {
  switch (action) {
    case PathMonitor::Action::Continue: return "continue";
    case PathMonitor::Action::Replan: return "replan";
    case PathMonitor::Action::Brake: return "brake";
  }
  return "?";
}

}  // namespace omni_control

#include "omni_control/goal_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace omni_control {

Workspace::Workspace(std::vector<Eigen::Vector2d> vertices, double margin)
    : vertices_(std::move(vertices)), margin_(margin) {
  if (vertices_.size() < 3) throw std::invalid_argument("workspace: needs at least three vertices");
  double twice_area = 0.0;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Eigen::Vector2d& a = vertices_[i];
    const Eigen::Vector2d& b = vertices_[(i + 1) % vertices_.size()];
    if (!a.allFinite()) throw std::invalid_argument("workspace: vertices must be finite");
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  if (std::abs(twice_area) < 1e-9) throw std::invalid_argument("workspace: the polygon has no area");
  if (!std::isfinite(margin) || margin < 0.0) throw std::invalid_argument("workspace: margin must be >= 0");
}

Workspace Workspace::rectangle(double x_min, double x_max, double y_min, double y_max, double margin) {
  return Workspace({{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}}, margin);
}

double Workspace::signedDistance(const Eigen::Vector2d& p) const {
  if (vertices_.empty() || !p.allFinite()) return -std::numeric_limits<double>::infinity();
  bool inside = false;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = vertices_.size() - 1; i < vertices_.size(); j = i++) {
    const Eigen::Vector2d& a = vertices_[j];
    const Eigen::Vector2d& b = vertices_[i];
    // Even-odd rule: count the edges a horizontal ray from p crosses.
    if ((b.y() > p.y()) != (a.y() > p.y()) && p.x() < (a.x() - b.x()) * (p.y() - b.y()) / (a.y() - b.y()) + b.x())
      inside = !inside;
    const Eigen::Vector2d edge = b - a;
    const double s = std::clamp((p - a).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (p - (a + s * edge)).norm());
  }
  return inside ? nearest : -nearest;
}

std::optional<Pose2D> poseFromQuaternion(double x, double y, double z, double qx, double qy, double qz,
                                         double qw, std::string& reason) {
  const double values[] = {x, y, z, qx, qy, qz, qw};
  for (double v : values) {
    if (!std::isfinite(v)) {
      reason = "the goal has a non-finite value";
      return std::nullopt;
    }
  }
  const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (std::abs(norm - 1.0) > 1e-3) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "the goal's quaternion has length %.4f, not 1", norm);
    reason = buf;
    return std::nullopt;
  }
  // A planar robot: the goal may only turn about z (allow ~1° of tilt from rounding).
  const double tilt = 2.0 * std::asin(std::min(1.0, std::hypot(qx, qy) / norm));
  if (tilt > 0.02) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "the goal is tilted %.1f deg out of the floor plane", tilt * 180.0 / M_PI);
    reason = buf;
    return std::nullopt;
  }
  Pose2D pose;
  pose.x = x;
  pose.y = y;
  pose.yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
  return pose;
}

std::string checkGoal(const Pose2D& goal, const Workspace& workspace) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.yaw))
    return "the goal has a non-finite value";
  if (workspace.empty()) return "no workspace is known";
  const double d = workspace.signedDistance({goal.x, goal.y});
  if (d < workspace.margin()) {
    char buf[160];
    if (d < 0.0)
      std::snprintf(buf, sizeof buf, "the goal (%.3f, %.3f) is outside the workspace, %.3f m beyond its edge",
                    goal.x, goal.y, -d);
    else
      std::snprintf(buf, sizeof buf, "the goal (%.3f, %.3f) is %.3f m from the workspace's edge; the margin is %.3f m",
                    goal.x, goal.y, d, workspace.margin());
    return buf;
  }
  return "";
}

}  // namespace omni_control

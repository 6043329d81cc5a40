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

double twiceSignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  double a = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

namespace {
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

bool isConvex(const std::vector<Eigen::Vector2d>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  double scale = 0.0;
  for (const auto& p : polygon) {
    if (!p.allFinite()) return false;
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  const double eps = 1e-12 * std::max(1.0, scale * scale);
  int sign = 0;
  double turned = 0.0;  // a convex polygon turns once around, not more (no self-crossing star)
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e1 = polygon[(i + 1) % n] - polygon[i];
    const Eigen::Vector2d e2 = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    const double c = cross(e1, e2);
    if (std::abs(c) > eps) {
      const int s = c > 0.0 ? 1 : -1;
      if (sign != 0 && s != sign) return false;
      sign = s;
    }
    if (e1.squaredNorm() > 0.0 && e2.squaredNorm() > 0.0) turned += std::atan2(c, e1.dot(e2));
  }
  return sign != 0 && std::abs(std::abs(turned) - 2.0 * M_PI) < 1e-6;
}

std::vector<Eigen::Vector2d> clipToConvex(const std::vector<Eigen::Vector2d>& subject,
                                          const std::vector<Eigen::Vector2d>& convex_clip) {
  std::vector<Eigen::Vector2d> clip = convex_clip;
  if (twiceSignedArea(clip) < 0.0) std::reverse(clip.begin(), clip.end());
  std::vector<Eigen::Vector2d> out = subject;
  for (std::size_t k = 0; k < clip.size() && !out.empty(); ++k) {
    const Eigen::Vector2d a = clip[k], edge = clip[(k + 1) % clip.size()] - a;
    if (edge.squaredNorm() == 0.0) continue;
    // Inside is to the left of each edge of the counter-clockwise clip polygon.
    auto side = [&](const Eigen::Vector2d& p) { return cross(edge, p - a); };
    std::vector<Eigen::Vector2d> in;
    in.swap(out);
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector2d& p = in[i];
      const Eigen::Vector2d& q = in[(i + 1) % in.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0.0) out.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  // Drop repeated vertices (a vertex on a clip edge is kept and also cut there).
  std::vector<Eigen::Vector2d> clean;
  for (const auto& p : out)
    if (clean.empty() || (p - clean.back()).norm() > 1e-12) clean.push_back(p);
  while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= 1e-12) clean.pop_back();
  if (clean.size() < 3 || std::abs(twiceSignedArea(clean)) < 1e-12) return {};
  return clean;
}

GoalArea::GoalArea(Workspace workspace) : workspace_(std::move(workspace)), allowed_(workspace_.vertices()) {
  if (twiceSignedArea(allowed_) < 0.0) std::reverse(allowed_.begin(), allowed_.end());
}

std::string GoalArea::setFootprint(const std::vector<Eigen::Vector2d>& footprint) {
  Workspace fp;
  try {
    fp = Workspace(footprint, workspace_.margin());
  } catch (const std::invalid_argument& e) {
    return std::string("the footprint is refused: ") + e.what();
  }
  std::vector<Eigen::Vector2d> allowed;
  if (isConvex(footprint)) {
    std::vector<Eigen::Vector2d> ws = workspace_.vertices();
    if (twiceSignedArea(ws) < 0.0) std::reverse(ws.begin(), ws.end());
    allowed = clipToConvex(ws, footprint);
  } else if (isConvex(workspace_.vertices())) {
    std::vector<Eigen::Vector2d> f = footprint;
    if (twiceSignedArea(f) < 0.0) std::reverse(f.begin(), f.end());
    allowed = clipToConvex(f, workspace_.vertices());
  } else {
    return "the footprint is refused: neither it nor the workspace is convex";
  }
  footprint_ = std::move(fp);
  allowed_ = std::move(allowed);
  return "";
}

void GoalArea::clearFootprint() { *this = GoalArea(workspace_); }

std::string GoalArea::check(const Pose2D& goal) const {
  std::string reason = checkGoal(goal, workspace_);
  if (!reason.empty() || !hasFootprint()) return reason;
  if (allowed_.empty()) return "the camera's floor footprint does not overlap the workspace: no goal is allowed";
  const double d = footprint_.signedDistance({goal.x, goal.y});
  if (d >= footprint_.margin()) return "";
  char buf[200];
  if (d < 0.0)
    std::snprintf(buf, sizeof buf,
                  "the goal (%.3f, %.3f) is outside the camera's view, %.3f m beyond the edge of its floor footprint",
                  goal.x, goal.y, -d);
  else
    std::snprintf(buf, sizeof buf,
                  "the goal (%.3f, %.3f) is %.3f m from the edge of the camera's floor footprint; the margin is %.3f m",
                  goal.x, goal.y, d, footprint_.margin());
  return buf;
}

}  // namespace omni_control

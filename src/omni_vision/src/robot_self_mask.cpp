#include "omni_vision/robot_self_mask.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace omni_vision {

RobotSelfMask::RobotSelfMask(const CameraModel& camera, const omni_description::RobotHull& hull)
    : RobotSelfMask(camera, hull.radius, hull.height) {
  for (const omni_description::HullPart& part : hull.parts) {
    bool finite = part.support.size() >= 3;
    for (const double s : part.support) finite = finite && std::isfinite(s);
    if (!finite || !(part.height > 0.0) || !std::isfinite(part.height))
      throw std::invalid_argument("robot hull part '" + part.link + "': " + std::to_string(part.support.size()) +
                                  " support values, height " + std::to_string(part.height) +
                                  " m; allowed: at least three finite values and a positive height");
    Part p{omni_description::outline(part), omni_description::outline(part, 1.0), part.height, 0.0};
    for (std::size_t i = 0; i < p.outline.size(); ++i) {
      p.growth[i] -= p.outline[i];
      p.reach = std::max(p.reach, p.outline[i].norm());
    }
    parts_.push_back(std::move(p));
  }
}

RobotSelfMask::RobotSelfMask(const CameraModel& camera, double hull_radius, double hull_height)
    : camera_(camera), radius_(hull_radius), height_(hull_height) {
  if (!(hull_radius > 0.0) || !(hull_height > 0.0) || !std::isfinite(hull_radius) || !std::isfinite(hull_height))
    throw std::invalid_argument("robot hull " + std::to_string(hull_radius) + " x " + std::to_string(hull_height) +
                                " m must be positive");
}

void RobotSelfMask::drawImage(const Eigen::Vector2d& position, double yaw, double margin, double turn,
                              cv::Mat& mask) const {
  const cv::Size size(camera_.intrinsics().width, camera_.intrinsics().height);
  if (mask.size() != size || mask.type() != CV_8UC1) mask = cv::Mat::zeros(size, CV_8UC1);
  if (!std::isfinite(yaw) || parts_.empty()) {
    // A polygon of 24 sides outside the circle.
    constexpr int kSides = 24;
    const double r = (radius_ + margin) / std::cos(M_PI / kSides);
    std::vector<Eigen::Vector2d> ring;
    for (int k = 0; k < kSides; ++k)
      ring.push_back(position + r * Eigen::Vector2d(std::cos(2.0 * M_PI * k / kSides), std::sin(2.0 * M_PI * k / kSides)));
    drawPrism(ring, height_ + margin, mask);
    return;
  }
  const Eigen::Rotation2Dd rotation(yaw);
  std::vector<Eigen::Vector2d> world;
  for (const Part& part : parts_) {
    // Turning by up to `turn` moves a point of the part by at most that arc of its circle.
    const double grow = margin + std::abs(turn) * part.reach;
    world.clear();
    for (std::size_t i = 0; i < part.outline.size(); ++i)
      world.push_back(position + rotation * (part.outline[i] + grow * part.growth[i]));
    drawPrism(world, part.height + margin, mask);
  }
}

void RobotSelfMask::drawPrism(const std::vector<Eigen::Vector2d>& outline, double top, cv::Mat& mask) const {
  // Rings at the floor, the top and half-way (the silhouette of a prism cut by the near clipping
  // plane is then still covered).
  const Eigen::Isometry3d optical_from_world = camera_.worldFromOptical().inverse();
  std::vector<cv::Point3d> in;
  for (const double z : {0.0, 0.5 * top, top})
    for (const Eigen::Vector2d& v : outline) {
      const Eigen::Vector3d p = optical_from_world * Eigen::Vector3d(v.x(), v.y(), z);
      if (p.z() > 0.05) in.emplace_back(p.x(), p.y(), p.z());  // behind or at the camera: no pixel
    }
  if (in.size() < 3) return;
  std::vector<cv::Point2d> out;
  const CameraIntrinsics& k = camera_.intrinsics();
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(k.K), k.D.empty() ? cv::Mat() : cv::Mat(k.D),
                    out);
  std::vector<cv::Point> points;
  points.reserve(out.size());
  const cv::Size size = mask.size();
  const double limit = 4.0 * (size.width + size.height);  // keeps far projections in int range
  for (const cv::Point2d& p : out)
    points.emplace_back(static_cast<int>(std::lround(std::clamp(p.x, -limit, limit))),
                        static_cast<int>(std::lround(std::clamp(p.y, -limit, limit))));
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
}

void RobotSelfMask::markCells(const GridSpec& grid, const Eigen::Vector2d& position, double margin,
                              std::vector<std::uint8_t>& keep) const {
  keep.assign(static_cast<std::size_t>(grid.cells()), 0);
  const double r = radius_ + margin;
  const int i0 = std::max(0, static_cast<int>(std::floor((position.x() - r - grid.origin_x) / grid.resolution)));
  const int i1 = std::min(grid.width - 1, static_cast<int>(std::floor((position.x() + r - grid.origin_x) / grid.resolution)));
  const int j0 = std::max(0, static_cast<int>(std::floor((position.y() - r - grid.origin_y) / grid.resolution)));
  const int j1 = std::min(grid.height - 1, static_cast<int>(std::floor((position.y() + r - grid.origin_y) / grid.resolution)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int c = j * grid.width + i;
      if ((grid.centre(c) - position).squaredNorm() <= r * r) keep[static_cast<std::size_t>(c)] = 1;
    }
}

}  // namespace omni_vision

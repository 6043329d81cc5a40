#include "omni_vision/robot_self_mask.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace omni_vision {

RobotSelfMask::RobotSelfMask(const CameraModel& camera, double hull_radius, double hull_height)
    : camera_(camera), radius_(hull_radius), height_(hull_height) {
  if (!(hull_radius > 0.0) || !(hull_height > 0.0) || !std::isfinite(hull_radius) || !std::isfinite(hull_height))
    throw std::invalid_argument("robot hull " + std::to_string(hull_radius) + " x " + std::to_string(hull_height) +
                                " m must be positive");
}

void RobotSelfMask::drawImage(const Eigen::Vector2d& position, double margin, cv::Mat& mask) const {
  const cv::Size size(camera_.intrinsics().width, camera_.intrinsics().height);
  if (mask.size() != size || mask.type() != CV_8UC1) mask = cv::Mat::zeros(size, CV_8UC1);
  // Rings at the floor, the top and half-way (the silhouette of a cylinder cut by the near
  // clipping plane is then still covered), a polygon of 24 sides outside the circle.
  constexpr int kSides = 24;
  const double r = (radius_ + margin) / std::cos(M_PI / kSides), top = height_ + margin;
  const Eigen::Isometry3d optical_from_world = camera_.worldFromOptical().inverse();
  std::vector<cv::Point3d> in;
  for (const double z : {0.0, 0.5 * top, top})
    for (int k = 0; k < kSides; ++k) {
      const double a = 2.0 * M_PI * k / kSides;
      const Eigen::Vector3d p =
          optical_from_world * Eigen::Vector3d(position.x() + r * std::cos(a), position.y() + r * std::sin(a), z);
      if (p.z() > 0.05) in.emplace_back(p.x(), p.y(), p.z());  // behind or at the camera: no pixel
    }
  if (in.size() < 3) return;
  std::vector<cv::Point2d> out;
  const CameraIntrinsics& k = camera_.intrinsics();
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(k.K), k.D.empty() ? cv::Mat() : cv::Mat(k.D),
                    out);
  std::vector<cv::Point> points;
  points.reserve(out.size());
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

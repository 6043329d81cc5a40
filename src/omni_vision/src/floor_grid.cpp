#include "omni_vision/floor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

namespace omni_vision {

int GridSpec::cellAt(double x, double y) const {
  const double i = std::floor((x - origin_x) / resolution), j = std::floor((y - origin_y) / resolution);
  if (!(i >= 0 && j >= 0 && i < width && j < height)) return -1;
  return static_cast<int>(j) * width + static_cast<int>(i);
}

GridSpec gridOverView(const CameraModel& camera, double resolution, double max_range) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("grid resolution " + std::to_string(resolution) + " m is not positive");
  const std::vector<Eigen::Vector2d> outline = floorFootprint(camera, 0.0, 0.0, max_range, 4.0);
  Eigen::Vector2d lo = outline.front(), hi = outline.front();
  for (const Eigen::Vector2d& p : outline) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  GridSpec g;
  g.resolution = resolution;
  g.origin_x = std::floor(lo.x() / resolution) * resolution;
  g.origin_y = std::floor(lo.y() / resolution) * resolution;
  const double w = std::ceil((hi.x() - g.origin_x) / resolution), h = std::ceil((hi.y() - g.origin_y) / resolution);
  if (w * h > 4e6)
    throw std::invalid_argument("grid of " + std::to_string(w) + " x " + std::to_string(h) +
                                " cells: too many; raise the resolution or lower the range");
  g.width = static_cast<int>(w);
  g.height = static_cast<int>(h);
  return g;
}

FloorProjection::FloorProjection(const CameraModel& camera, const GridSpec& grid)
    : grid_(grid),
      image_size_(camera.intrinsics().width, camera.intrinsics().height),
      foot_(camera.worldFromOptical().translation().head<2>()),
      camera_height_(camera.worldFromOptical().translation().z()) {
  const int n = grid.cells();
  floor_pixel_.assign(static_cast<std::size_t>(n), -1);
  nearer_.assign(static_cast<std::size_t>(n), -1);
  radial_.assign(static_cast<std::size_t>(n), 0.0f);
  // All cell centres through one projectPoints call (the exact model, with distortion); points
  // behind the camera have no pixel.
  const Eigen::Isometry3d optical_from_world = camera.worldFromOptical().inverse();
  std::vector<cv::Point3d> in;
  std::vector<int> cell_of;
  in.reserve(static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) {
    const Eigen::Vector2d xy = grid.centre(c);
    radial_[static_cast<std::size_t>(c)] = static_cast<float>((xy - foot_).norm());
    const Eigen::Vector3d p = optical_from_world * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    if (p.z() <= 1e-6) continue;
    in.emplace_back(p.x(), p.y(), p.z());
    cell_of.push_back(c);
  }
  if (!in.empty()) {
    std::vector<cv::Point2d> out;
    const CameraIntrinsics& k = camera.intrinsics();
    cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(k.K),
                      k.D.empty() ? cv::Mat() : cv::Mat(k.D), out);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const long u = std::lround(out[i].x), v = std::lround(out[i].y);
      if (u < 0 || v < 0 || u >= image_size_.width || v >= image_size_.height) continue;
      // A distorted lens can fold rays far outside the image back into it: check the way back.
      if (!k.D.empty()) {
        const Eigen::Vector3d ray = camera.rayInWorld(out[i]);
        const Eigen::Vector3d expected =
            (Eigen::Vector3d(grid.centre(cell_of[i]).x(), grid.centre(cell_of[i]).y(), 0.0) -
             camera.worldFromOptical().translation()).normalized();
        if (ray.dot(expected) < 0.9999) continue;
      }
      floor_pixel_[static_cast<std::size_t>(cell_of[i])] = static_cast<int>(v * image_size_.width + u);
    }
  }
  for (int c = 0; c < n; ++c) {
    if (floor_pixel_[static_cast<std::size_t>(c)] < 0) continue;
    order_.push_back(c);
    const Eigen::Vector2d xy = grid.centre(c);
    const Eigen::Vector2d towards = foot_ - xy;
    const double r = towards.norm();
    if (r < grid.resolution) continue;
    const Eigen::Vector2d step = xy + towards * (grid.resolution / r);
    const int m = grid.cellAt(step.x(), step.y());
    if (m >= 0 && m != c && floor_pixel_[static_cast<std::size_t>(m)] >= 0 &&
        radial_[static_cast<std::size_t>(m)] < radial_[static_cast<std::size_t>(c)])
      nearer_[static_cast<std::size_t>(c)] = m;
  }
  std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) {
    return radial_[static_cast<std::size_t>(a)] < radial_[static_cast<std::size_t>(b)];
  });
}

}  // namespace omni_vision

// Synthetic frames of the seed camera for the obstacle sensing's tests and benchmark: a
// textured carpet, obstacles (vertical prisms: boxes, and cylinders as 24-gons) projected with
// the exact camera model and shaded per face, the robot, light and camera noise; and the
// ground truth of which cells an obstacle stands on and which floor the camera sees.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/floor_grid.hpp"

namespace omni_vision::scene {

inline CameraModel seedCamera(int width = 320, int height = 240, double camera_height = 1.83,
                              double tilt_deg = 45.47) {
  CameraIntrinsics in;
  in.width = width;
  in.height = height;
  const double f = 343.0 * width / 320.0;  // the seed camera's field of view at every size
  in.K = cv::Matx33d(f, 0, width / 2.0, 0, f, height / 2.0, 0, 0, 1);
  return CameraModel(in, worldFromOptical(camera_height, tilt_deg * M_PI / 180.0));
}

// A smooth random carpet: mean about `mean` (BGR), texture of a few grey levels in blobs of a
// few pixels and a slow colour drift.
inline cv::Mat carpet(cv::Size size, unsigned seed, cv::Scalar mean = cv::Scalar(112, 124, 138),
                      double texture = 10.0) {
  cv::RNG rng(seed);
  cv::Mat fine(size, CV_32FC3), coarse(cv::Size(size.width / 16 + 2, size.height / 16 + 2), CV_32FC3);
  rng.fill(fine, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(texture));
  cv::GaussianBlur(fine, fine, cv::Size(0, 0), 1.2);
  fine *= 2.0;  // the blur's loss of contrast back
  rng.fill(coarse, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(texture * 0.6));
  cv::resize(coarse, coarse, size, 0, 0, cv::INTER_CUBIC);
  cv::Mat out;
  cv::Mat sum = fine + coarse + mean;
  sum.convertTo(out, CV_8UC3);
  return out;
}

// A vertical prism standing on the floor.
struct Prism {
  std::vector<Eigen::Vector2d> base;  // counter-clockwise, world (m)
  double height = 0.2;
  cv::Scalar bgr{60, 60, 200};  // lit colour (the top); sides are darker

  bool contains(const Eigen::Vector2d& p) const {
    for (std::size_t i = 0; i < base.size(); ++i) {
      const Eigen::Vector2d a = base[i], b = base[(i + 1) % base.size()];
      const Eigen::Vector2d e = b - a, q = p - a;
      if (e.x() * q.y() - e.y() * q.x() < 0.0) return false;
    }
    return true;
  }
};

inline Prism box(double x, double y, double yaw, double sx, double sy, double h, cv::Scalar bgr) {
  Prism p;
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (const auto& [u, v] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}})
    p.base.emplace_back(x + c * u * sx - s * v * sy, y + s * u * sx + c * v * sy);
  p.height = h;
  p.bgr = bgr;
  return p;
}

inline Prism cylinder(double x, double y, double diameter, double h, cv::Scalar bgr, int sides = 24) {
  Prism p;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * M_PI * k / sides;
    p.base.emplace_back(x + 0.5 * diameter * std::cos(a), y + 0.5 * diameter * std::sin(a));
  }
  p.height = h;
  p.bgr = bgr;
  return p;
}

// Draws the prisms' visible faces, far ones first. A face is visible when its outward normal
// points toward the camera; a convex prism's visible faces do not overlap.
inline void drawPrisms(cv::Mat& image, const CameraModel& camera, std::vector<Prism> prisms) {
  const Eigen::Vector3d eye = camera.worldFromOptical().translation();
  auto centre = [](const Prism& p) {
    Eigen::Vector2d c(0, 0);
    for (const auto& v : p.base) c += v;
    return Eigen::Vector2d(c / static_cast<double>(p.base.size()));
  };
  std::sort(prisms.begin(), prisms.end(), [&](const Prism& a, const Prism& b) {
    return (centre(a) - eye.head<2>()).norm() > (centre(b) - eye.head<2>()).norm();
  });
  const Eigen::Vector2d light = Eigen::Vector2d(0.6, -0.8).normalized();
  auto px = [&](const Eigen::Vector2d& xy, double z) {
    const cv::Point2d p = camera.worldToPixel({xy.x(), xy.y(), z});
    return cv::Point(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
  };
  for (const Prism& p : prisms) {
    const std::size_t n = p.base.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d a = p.base[i], b = p.base[(i + 1) % n];
      const Eigen::Vector2d normal(b.y() - a.y(), a.x() - b.x());  // outward for counter-clockwise
      if (normal.dot(eye.head<2>() - 0.5 * (a + b)) <= 0.0) continue;
      const double shade = 0.55 + 0.3 * std::max(0.0, normal.normalized().dot(light));
      const cv::Point quad[4] = {px(a, 0), px(b, 0), px(b, p.height), px(a, p.height)};
      cv::fillConvexPoly(image, quad, 4, p.bgr * shade, cv::LINE_8, 4);
    }
    if (eye.z() > p.height) {
      std::vector<cv::Point> top;
      for (const auto& v : p.base) top.push_back(px(v, p.height));
      cv::fillConvexPoly(image, top, p.bgr, cv::LINE_8, 4);
    }
  }
}

// The robot as the camera sees it: a grey chassis (r 0.13 m, to 0.11 m), dark wheels, masts and
// the blue and green balls (0.2 m up, 0.12 m apart).
inline void drawRobot(cv::Mat& image, const CameraModel& camera, const Eigen::Vector3d& pose) {
  std::vector<Prism> parts;
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  for (int k = 0; k < 4; ++k) {
    const double a = pose.z() + k * M_PI / 2;
    parts.push_back(box(pose.x() + 0.15 * std::cos(a), pose.y() + 0.15 * std::sin(a), a, 0.03, 0.1, 0.1,
                        cv::Scalar(40, 40, 40)));
  }
  Prism chassis = cylinder(pose.x(), pose.y(), 0.26, 0.11, cv::Scalar(158, 153, 153));
  parts.push_back(chassis);
  drawPrisms(image, camera, parts);
  for (const auto& [offset, bgr] : {std::pair{0.0, cv::Scalar(255, 51, 0)}, {0.12, cv::Scalar(25, 204, 0)}}) {
    const Eigen::Vector3d ball(pose.x() + c * offset, pose.y() + s * offset, 0.2);
    const cv::Point2d top = camera.worldToPixel(ball), foot = camera.worldToPixel({ball.x(), ball.y(), 0.11});
    cv::line(image, foot, top, cv::Scalar(204, 204, 204), 1);
    cv::circle(image, cv::Point(std::lround(top.x * 16), std::lround(top.y * 16)),
               std::lround(camera.sphereRadiusPx(ball, 0.02) * 16), bgr, cv::FILLED, cv::LINE_AA, 4);
  }
}

struct Render {
  double light = 1.0;   // global gain of the scene
  double noise = 2.0;   // camera noise, grey levels per channel
};

// floor · light, then the prisms and the robot, then Gaussian noise.
inline cv::Mat render(const cv::Mat& floor, const CameraModel& camera, const std::vector<Prism>& prisms,
                      const Eigen::Vector3d* robot, const Render& how, cv::RNG& rng) {
  cv::Mat lit(floor.size(), CV_8UC3);
  cv::Mat drawn = floor.clone();
  drawPrisms(drawn, camera, prisms);
  if (robot) drawRobot(drawn, camera, *robot);
  cv::Mat f;
  drawn.convertTo(f, CV_32FC3, how.light);
  cv::Mat n(floor.size(), CV_32FC3);
  rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(how.noise));
  f += n;
  f.convertTo(lit, CV_8UC3);
  return lit;
}

// CIELAB ΔE (CIE76) between two BGR colours (0-255).
inline double deltaE(cv::Scalar a, cv::Scalar b) {
  cv::Mat m(1, 2, CV_32FC3);
  m.at<cv::Vec3f>(0, 0) = cv::Vec3f(a[0], a[1], a[2]) / 255.0f;
  m.at<cv::Vec3f>(0, 1) = cv::Vec3f(b[0], b[1], b[2]) / 255.0f;
  cv::cvtColor(m, m, cv::COLOR_BGR2Lab);
  return cv::norm(m.at<cv::Vec3f>(0, 0) - m.at<cv::Vec3f>(0, 1));
}

// Ground truth per cell: whether an obstacle stands on its centre, and whether the camera sees
// its centre along an unobstructed ray.
struct Truth {
  std::vector<bool> footprint, visible;
};

inline Truth truth(const GridSpec& grid, const CameraModel& camera, const std::vector<Prism>& prisms) {
  Truth t;
  t.footprint.assign(static_cast<std::size_t>(grid.cells()), false);
  t.visible.assign(static_cast<std::size_t>(grid.cells()), true);
  const Eigen::Vector3d eye = camera.worldFromOptical().translation();
  for (int c = 0; c < grid.cells(); ++c) {
    const Eigen::Vector2d xy = grid.centre(c);
    for (const Prism& p : prisms) {
      if (p.contains(xy)) t.footprint[static_cast<std::size_t>(c)] = true;
      // Along the ray from the floor point to the eye, up to the prism's height.
      const double reach = std::min(1.0, p.height / eye.z());
      for (int k = 1; k <= 200 && t.visible[static_cast<std::size_t>(c)]; ++k) {
        const double s = reach * k / 200.0;
        const Eigen::Vector2d q = xy + s * (eye.head<2>() - xy);
        if (s * eye.z() < p.height && p.contains(q)) t.visible[static_cast<std::size_t>(c)] = false;
      }
    }
  }
  return t;
}

// The 2-cell band round each footprint, not counted in the visible floor's score.
inline std::vector<bool> nearFootprint(const GridSpec& grid, const std::vector<bool>& footprint, int band = 2) {
  std::vector<bool> out(footprint.size(), false);
  for (int c = 0; c < grid.cells(); ++c) {
    if (!footprint[static_cast<std::size_t>(c)]) continue;
    const int i = c % grid.width, j = c / grid.width;
    for (int dj = -band; dj <= band; ++dj)
      for (int di = -band; di <= band; ++di) {
        const int ii = i + di, jj = j + dj;
        if (ii >= 0 && jj >= 0 && ii < grid.width && jj < grid.height) out[static_cast<std::size_t>(jj * grid.width + ii)] = true;
      }
  }
  return out;
}

// A cell of a footprint farther than one cell inside its edge: every cell within two cells of
// it is in the footprint too.
inline bool deepInside(const GridSpec& grid, const std::vector<bool>& footprint, int c) {
  const int i = c % grid.width, j = c / grid.width;
  for (int dj = -2; dj <= 2; ++dj)
    for (int di = -2; di <= 2; ++di) {
      const int ii = i + di, jj = j + dj;
      if (ii < 0 || jj < 0 || ii >= grid.width || jj >= grid.height) return false;
      if (!footprint[static_cast<std::size_t>(jj * grid.width + ii)]) return false;
    }
  return true;
}

}  // namespace omni_vision::scene

#include "omni_vision/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>

#include "omni_description/box_corner.hpp"

namespace omni_vision {

Eigen::Isometry3d worldFromOptical(double height, double tilt) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const double c = std::cos(tilt), s = std::sin(tilt);
  // Columns: optical x (right), y (down in the image), z (the optical axis).
  t.linear() << 1.0, 0.0, 0.0,  //
      0.0, -c, s,               //
      0.0, -s, -c;
  t.translation() << 0.0, 0.0, height;
  return t;
}

Eigen::Isometry3d opticalFromLink() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // camera_link x = optical z, y = -optical x, z = -optical y.
  t.linear() << 0.0, -1.0, 0.0,  //
      0.0, 0.0, -1.0,            //
      1.0, 0.0, 0.0;
  return t;
}

CameraModel::CameraModel(CameraIntrinsics intrinsics, const Eigen::Isometry3d& world_from_optical)
    : intrinsics_(std::move(intrinsics)), world_from_optical_(world_from_optical) {
  if (intrinsics_.width <= 0 || intrinsics_.height <= 0)
    throw std::invalid_argument("camera image size " + std::to_string(intrinsics_.width) + "x" +
                                std::to_string(intrinsics_.height) + " is not positive");
  const double fx = intrinsics_.K(0, 0), fy = intrinsics_.K(1, 1);
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy))
    throw std::invalid_argument("camera focal length (" + std::to_string(fx) + ", " +
                                std::to_string(fy) + ") must be positive");
  for (double d : intrinsics_.D)
    if (!std::isfinite(d)) throw std::invalid_argument("camera distortion must be finite");
  K_ = cv::Mat(intrinsics_.K);
  D_ = intrinsics_.D.empty() ? cv::Mat() : cv::Mat(intrinsics_.D).clone();
  distorted_ = !D_.empty() && cv::countNonZero(D_) > 0;
}

Eigen::Vector3d CameraModel::rayInWorld(const cv::Point2d& pixel) const {
  Eigen::Vector3d ray;
  if (!distorted_) {
    // No distortion: the pinhole inverse, without undistortPoints' iterations and allocations.
    const cv::Matx33d& k = intrinsics_.K;
    const double yn = (pixel.y - k(1, 2)) / k(1, 1);
    ray << (pixel.x - k(0, 2) - k(0, 1) * yn) / k(0, 0), yn, 1.0;
  } else {
    // Iterated to convergence: undistortPoints' default five iterations leave pixels off by
    // several pixels near the corners of a strongly distorted lens.
    std::vector<cv::Point2d> in{pixel}, out;
    cv::undistortPoints(in, out, K_, D_, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
    ray << out[0].x, out[0].y, 1.0;
  }
  return (world_from_optical_.linear() * ray).normalized();
}

bool CameraModel::pixelToPlane(const cv::Point2d& pixel, double plane_z, Eigen::Vector3d& world) const {
  const Eigen::Vector3d d = rayInWorld(pixel);
  const Eigen::Vector3d& c = world_from_optical_.translation();
  if (std::abs(d.z()) < 1e-12) return false;
  const double s = (plane_z - c.z()) / d.z();
  if (!(s > 0.0)) return false;
  world = c + s * d;
  return true;
}

Eigen::Matrix2d CameraModel::planeJacobian(const cv::Point2d& pixel, double plane_z) const {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  const double h = 0.5;
  for (int axis = 0; axis < 2; ++axis) {
    cv::Point2d lo = pixel, hi = pixel;
    (axis == 0 ? lo.x : lo.y) -= h;
    (axis == 0 ? hi.x : hi.y) += h;
    Eigen::Vector3d a, b;
    if (!pixelToPlane(lo, plane_z, a) || !pixelToPlane(hi, plane_z, b)) continue;
    j.col(axis) = (b - a).head<2>() / (2.0 * h);
  }
  return j;
}

cv::Point2d CameraModel::worldToPixel(const Eigen::Vector3d& world) const {
  const Eigen::Isometry3d optical_from_world = world_from_optical_.inverse();
  const Eigen::Vector3d p = optical_from_world * world;
  std::vector<cv::Point3d> in{cv::Point3d(p.x(), p.y(), p.z())};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_, D_, out);
  return out[0];
}

double CameraModel::sphereRadiusPx(const Eigen::Vector3d& world, double radius) const {
  const double depth = (world_from_optical_.inverse() * world).z();
  return depth > 0.0 ? intrinsics_.K(0, 0) * radius / depth : 0.0;
}

std::vector<Eigen::Vector2d> floorFootprint(const CameraModel& camera, double plane_z, double inset_px,
                                            double max_range, double step_px) {
  const double w = camera.intrinsics().width, h = camera.intrinsics().height;
  const Eigen::Vector3d& c = camera.worldFromOptical().translation();
  if (!std::isfinite(inset_px) || inset_px < 0.0 || 2.0 * inset_px >= std::min(w, h))
    throw std::invalid_argument("footprint inset " + std::to_string(inset_px) + " px leaves no image");
  if (!std::isfinite(plane_z) || !(plane_z < c.z()))
    throw std::invalid_argument("footprint plane z = " + std::to_string(plane_z) + " m is not below the camera");
  if (!(max_range > 0.0) || !std::isfinite(max_range) || !(step_px > 0.0) || !std::isfinite(step_px))
    throw std::invalid_argument("footprint range and step must be positive");
  // The border of the visible pixel area (pixel centres 0 .. w-1), clockwise on the screen:
  // (u0, v0), (u1, v0), (u1, v1), (u0, v1), where boxCorner's bit 0 picks u1 and bit 1 v1.
  const Eigen::Vector2d lo(inset_px, inset_px), hi(w - 1.0 - inset_px, h - 1.0 - inset_px);
  constexpr int kClockwise[4] = {0b00, 0b01, 0b11, 0b10};
  cv::Point2d corners[4];
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d c = omni_description::boxCorner(lo, hi, kClockwise[k]);
    corners[k] = {c.x(), c.y()};
  }
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d a = corners[k], b = corners[(k + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::ceil(cv::norm(b - a) / step_px)));
    for (int i = 0; i < n; ++i) {
      const cv::Point2d px = a + (b - a) * (static_cast<double>(i) / n);
      Eigen::Vector3d p;
      const Eigen::Vector2d foot = c.head<2>();
      if (camera.pixelToPlane(px, plane_z, p) && (p.head<2>() - foot).norm() <= max_range) {
        out.push_back(p.head<2>());
      } else {
        Eigen::Vector2d azimuth = camera.rayInWorld(px).head<2>();
        if (azimuth.norm() < 1e-12) continue;  // straight up: no direction on the plane
        out.push_back(foot + max_range * azimuth.normalized());
      }
    }
  }
  // Counter-clockwise in world, then without the vertices on a straight edge.
  double twice_area = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector2d& p = out[i];
    const Eigen::Vector2d& q = out[(i + 1) % out.size()];
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  if (twice_area < 0.0) std::reverse(out.begin(), out.end());
  bool removed = true;
  while (removed && out.size() > 3) {
    removed = false;
    for (std::size_t i = 0; i < out.size() && out.size() > 3; ++i) {
      const Eigen::Vector2d& prev = out[(i + out.size() - 1) % out.size()];
      const Eigen::Vector2d& next = out[(i + 1) % out.size()];
      const Eigen::Vector2d e1 = out[i] - prev, e2 = next - out[i];
      const double cross = e1.x() * e2.y() - e1.y() * e2.x();
      if (std::abs(cross) <= 1e-9 * e1.norm() * e2.norm() || e1.norm() < 1e-9) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
        removed = true;
      }
    }
  }
  return out;
}

Eigen::Vector2d paperPixelToWorld(const cv::Point2d& pixel, double f, double cx, double cy,
                                  double camera_height, double tilt) {
  const double xp = pixel.x - cx;  // X' right
  const double yp = cy - pixel.y;  // Y' up
  const double theta_cx = std::atan(xp / f);
  const double theta_cy = std::atan(yp / f);
  const double y = camera_height * std::tan(tilt + theta_cy);
  return {y * std::tan(theta_cx), y};
}

}  // namespace omni_vision

#include "omni_vision/extrinsic_check.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace omni_vision {

namespace {

// RMS distance after the best similarity from `a` onto `b` (least squares; in the plane it is
// one complex factor: scale times rotation), and its scale.
double similarityRms(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, double* scale) {
  const double n = static_cast<double>(a.size());
  Eigen::Vector2d ma = Eigen::Vector2d::Zero(), mb = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].allFinite()) return std::numeric_limits<double>::infinity();
    ma += a[i] / n;
    mb += b[i] / n;
  }
  // b - mb = z (a - ma) with z = (re, im): minimised by z = sum(conj(a') b') / sum |a'|^2.
  double re = 0.0, im = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d p = a[i] - ma, q = b[i] - mb;
    re += p.x() * q.x() + p.y() * q.y();
    im += p.x() * q.y() - p.y() * q.x();
    norm += p.squaredNorm();
  }
  if (!(norm > 0.0)) return std::numeric_limits<double>::infinity();
  re /= norm;
  im /= norm;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d p = a[i] - ma, q = b[i] - mb;
    sum += (Eigen::Vector2d(re * p.x() - im * p.y(), im * p.x() + re * p.y()) - q).squaredNorm();
  }
  if (scale) *scale = std::hypot(re, im);
  return std::sqrt(sum / n);
}

}  // namespace

std::vector<Eigen::Vector2d> recastWithTilt(const CameraModel& believed, double marker_height,
                                            const std::vector<Eigen::Vector2d>& camera_xy, double tilt_change) {
  // The tilt turns the optical frame about its own x axis, which is world x for this camera
  // model (worldFromOptical: tilt + d = Rx(d) applied in the optical frame).
  const CameraModel changed(believed.intrinsics(),
                            believed.worldFromOptical() * Eigen::AngleAxisd(tilt_change, Eigen::Vector3d::UnitX()));
  std::vector<Eigen::Vector2d> out;
  out.reserve(camera_xy.size());
  for (const Eigen::Vector2d& p : camera_xy) {
    const cv::Point2d pixel = believed.worldToPixel({p.x(), p.y(), marker_height});
    Eigen::Vector3d w;
    if (changed.pixelToPlane(pixel, marker_height, w)) out.push_back(w.head<2>());
    else out.emplace_back(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

TiltCheck checkTiltAgainstOdometry(const CameraModel& believed, double marker_height,
                                   const std::vector<Eigen::Vector2d>& camera_xy,
                                   const std::vector<Eigen::Vector2d>& odom_xy, double search_deg) {
  if (camera_xy.size() != odom_xy.size())
    throw std::invalid_argument("tilt check: " + std::to_string(camera_xy.size()) + " camera positions against " +
                                std::to_string(odom_xy.size()) + " odometry positions; allowed: one each per instant");
  if (camera_xy.size() < 10)
    throw std::invalid_argument("tilt check: " + std::to_string(camera_xy.size()) +
                                " pairs of positions; allowed: at least 10");
  if (!(search_deg > 0.0 && search_deg <= 20.0))
    throw std::invalid_argument("tilt check: search range " + std::to_string(search_deg) +
                                " deg; allowed: (0, 20]");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < camera_xy.size(); ++i) {
    if (!camera_xy[i].allFinite() || !odom_xy[i].allFinite())
      throw std::invalid_argument("tilt check: position " + std::to_string(i) + " is not finite");
    mean += camera_xy[i];
  }
  mean /= static_cast<double>(camera_xy.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : camera_xy) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(camera_xy.size());
  // The spread across the narrower principal axis: a line cannot show a stretch in depth.
  const double narrow = 2.0 * std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues()(0)));
  if (narrow < 0.1)
    throw std::invalid_argument("tilt check: the track is " + std::to_string(narrow) +
                                " m across its narrower axis; allowed: at least 0.1 m (drive a square, not a line)");
  for (const Eigen::Vector2d& p : camera_xy)
    if (!std::isfinite(believed.worldToPixel({p.x(), p.y(), marker_height}).x))
      throw std::invalid_argument("tilt check: a position the camera cannot see");

  const auto cost = [&](double d_deg) {
    return similarityRms(recastWithTilt(believed, marker_height, camera_xy, d_deg * M_PI / 180.0), odom_xy, nullptr);
  };
  // A scan at 0.1 deg, then golden-section search round the best step.
  double best = 0.0, best_cost = std::numeric_limits<double>::infinity();
  for (double d = -search_deg; d <= search_deg + 1e-9; d += 0.1) {
    const double c = cost(d);
    if (c < best_cost) {
      best_cost = c;
      best = d;
    }
  }
  double lo = best - 0.1, hi = best + 0.1;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), c1 = cost(x1), c2 = cost(x2);
  for (int k = 0; k < 40; ++k) {
    if (c1 < c2) {
      hi = x2;
      x2 = x1;
      c2 = c1;
      x1 = hi - g * (hi - lo);
      c1 = cost(x1);
    } else {
      lo = x1;
      x1 = x2;
      c1 = c2;
      x2 = lo + g * (hi - lo);
      c2 = cost(x2);
    }
  }
  TiltCheck r;
  r.tilt_error_deg = 0.5 * (lo + hi);
  r.corrected_rms = similarityRms(recastWithTilt(believed, marker_height, camera_xy, r.tilt_error_deg * M_PI / 180.0),
                                  odom_xy, &r.scale);
  r.shape_rms = similarityRms(camera_xy, odom_xy, nullptr);
  r.samples = camera_xy.size();
  return r;
}

}  // namespace omni_vision

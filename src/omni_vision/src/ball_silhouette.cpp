#include "omni_vision/ball_silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace omni_vision {
namespace {

constexpr int kEdgeReach = kSilhouetteEdgeReach;
constexpr int kBackgroundReach = kSilhouetteReach;  // the ring beyond kEdgeReach is background
constexpr int kSub = 3;  // sub-pixels per side where the edge crosses a pixel
constexpr int kIterations = 6;
constexpr double kConverged = 0.005;  // px
constexpr double kClipped = 254.0;  // a channel this bright may have been cut off
// px: edge widths (a Gaussian's sigma across the edge) of a sharp image, where the pixel's own
// area is all the blur there is, and of a blurred one. The silhouette model holds in the first.
constexpr double kSharpEdge = 0.4;
constexpr double kBlurredEdge = 1.0;

Eigen::Vector3d colour(const cv::Vec3b& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

double saturation(const Eigen::Vector3d& p) {
  const double mx = p.maxCoeff();
  return mx > 0.0 ? (mx - p.minCoeff()) / mx : 0.0;
}

// Chebyshev distance of every patch pixel to the member pixels, up to kBackgroundReach + 1.
cv::Mat distanceToMember(const cv::Mat& member) {
  constexpr std::uint8_t kFar = kBackgroundReach + 1;
  cv::Mat d(member.size(), CV_8U, cv::Scalar(kFar));
  d.setTo(0, member);
  for (std::uint8_t k = 1; k < kFar; ++k)
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) {
        if (d.at<std::uint8_t>(y, x) != kFar) continue;
        bool next = false;
        for (int dy = -1; dy <= 1 && !next; ++dy)
          for (int dx = -1; dx <= 1 && !next; ++dx) {
            const int u = x + dx, v = y + dy;
            next = u >= 0 && v >= 0 && u < d.cols && v < d.rows && d.at<std::uint8_t>(v, u) == k - 1;
          }
        if (next) d.at<std::uint8_t>(y, x) = k;
      }
  return d;
}

struct Sample {
  Eigen::Vector2d at;
  double signal;
};

// Sum of squared residuals of the silhouette of `shape` at `centre`, seen through a Gaussian
// edge of `sigma` px, times the best plane-plus-dome shading, plus a constant. A blurred curved
// edge lies inside the sharp one by sigma² × curvature / 2 (the blur spreads more of the
// outside than of the inside over a convex edge).
double edgeResidual(const std::vector<Sample>& samples, const Eigen::Vector2d& centre, const SilhouetteShape& shape,
                    double sigma) {
  const Eigen::Vector2d major = shape.major_axis, minor(-major.y(), major.x());
  const Eigen::Vector2d major_a = major / shape.semi_major, minor_b = minor / shape.semi_minor;
  const double a2 = shape.semi_major * shape.semi_major, b2 = shape.semi_minor * shape.semi_minor;
  const double ab = shape.semi_major * shape.semi_minor;
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  for (const Sample& s : samples) {
    const Eigen::Vector2d q = s.at - centre;
    const double a = q.dot(major_a), b = q.dot(minor_b), rho2 = a * a + b * b, rho = std::sqrt(rho2);
    const double g = (a * major_a + b * minor_b).norm();  // ρ |∇ρ|
    double cover = 1.0;
    if (g > 1e-12 && rho > 1e-12) {
      const double ca = a / rho, sb = b / rho;
      const double bend = ab / std::pow(ca * ca * b2 + sb * sb * a2, 1.5);
      const double t = (1.0 - rho) * rho / g - 0.5 * sigma * sigma * bend;  // px inside the edge
      cover = 0.5 * std::erfc(-t / (sigma * M_SQRT2));
    }
    Eigen::Matrix<double, 6, 1> row;
    row << cover, cover * q.x() / shape.semi_major, cover * q.y() / shape.semi_major,
        cover * std::sqrt(std::max(0.0, 1.0 - rho2)), 1.0, s.signal;
    normal += row * row.transpose();
  }
  // The residual of the least-squares solution from the augmented normal matrix.
  const Eigen::Matrix<double, 5, 5> m = normal.topLeftCorner<5, 5>();
  const Eigen::Matrix<double, 5, 1> v = normal.topRightCorner<5, 1>();
  return normal(5, 5) - v.dot(m.ldlt().solve(v));
}

}  // namespace

SilhouetteShape silhouetteShape(const CameraModel& camera, const Eigen::Vector3d& world, double radius) {
  SilhouetteShape shape;
  const Eigen::Vector3d c = camera.worldFromOptical().inverse() * world;
  const double distance = c.norm(), off_axis = c.head<2>().norm();
  if (!(c.z() > 0.0) || !(distance > radius)) return shape;
  // The cone of rays touching the sphere (half-angle α, axis θ off the optical axis) cuts the
  // image plane in an ellipse with semi-axes sin α cos α / (cos²θ − sin²α) along the radial
  // line and sin α / √(cos²θ − sin²α) across it.
  const double sa = radius / distance, ca = std::sqrt(1.0 - sa * sa);
  const double ct = c.z() / distance, k = ct * ct - sa * sa;
  if (!(k > 0.0)) return shape;
  const double f = camera.intrinsics().K(0, 0);
  shape.semi_major = f * sa * ca / k;
  shape.semi_minor = f * sa / std::sqrt(k);
  if (off_axis > 0.0) shape.major_axis = c.head<2>() / off_axis;
  return shape;
}

bool fitSilhouette(const cv::Mat& bgr, const cv::Mat& member, const cv::Point& origin, const SilhouetteShape& shape,
                   const cv::Point2d& start, SilhouetteCentroid& out) {
  if (!(shape.semi_major > 0.0 && shape.semi_minor > 0.0)) return false;
  const cv::Mat patch = bgr(cv::Rect(origin, member.size()));
  const cv::Mat dist = distanceToMember(member);

  // The ball's own colour, from its purest pixels: a mix with a less saturated background
  // only lowers the saturation. Clipped pixels have lost their colour's proportions.
  // Clipped pixels are left out of the fit too, unless the ball has no other.
  double best = -1.0;
  bool skip_clipped = true;
  for (int pass = 0; pass < 2 && best < 0.0; ++pass) {
    skip_clipped = pass == 0;
    for (int y = 0; y < member.rows; ++y)
      for (int x = 0; x < member.cols; ++x)
        if (member.at<std::uint8_t>(y, x)) {
          const Eigen::Vector3d p = colour(patch.at<cv::Vec3b>(y, x));
          if (!skip_clipped || p.maxCoeff() < kClipped) best = std::max(best, saturation(p));
        }
  }
  if (best < 0.0) return false;
  auto clipped = [&](const Eigen::Vector3d& p) { return skip_clipped && p.maxCoeff() >= kClipped; };
  Eigen::Vector3d ball = Eigen::Vector3d::Zero(), background = Eigen::Vector3d::Zero();
  int n_background = 0;
  for (int y = 0; y < member.rows; ++y)
    for (int x = 0; x < member.cols; ++x) {
      const Eigen::Vector3d p = colour(patch.at<cv::Vec3b>(y, x));
      const int d = dist.at<std::uint8_t>(y, x);
      if (d == 0 && !clipped(p) && saturation(p) >= 0.95 * best) ball += p;
      if (d > kEdgeReach && d <= kBackgroundReach) {
        background += p;
        ++n_background;
      }
    }
  if (n_background == 0 || !(ball.squaredNorm() > 0.0) || !(background.squaredNorm() > 0.0)) return false;
  background /= n_background;
  // The signal: the ball's colour along what sets it apart from the background. Darker or
  // brighter background (texture, shadows) and white highlights add nothing to it.
  const Eigen::Vector3d grey = background.normalized();
  Eigen::Vector3d axis = ball - ball.dot(grey) * grey;
  if (!(axis.norm() > 0.05 * ball.norm())) return false;  // the ball's colour is the background's
  axis.normalize();

  // The background's own signal where the ball is, from the ring around it, the nearest pixels
  // counting most: the floor and the chassis differ in tint, and either may be behind a side.
  struct RingPixel {
    int x, y;
    double signal;
  };
  std::vector<RingPixel> ring;
  for (int y = 0; y < member.rows; ++y)
    for (int x = 0; x < member.cols; ++x) {
      const int d = dist.at<std::uint8_t>(y, x);
      if (d > kEdgeReach + 1 && d <= kBackgroundReach)
        ring.push_back({x, y, colour(patch.at<cv::Vec3b>(y, x)).dot(axis)});
    }
  // Weights 1 / distance⁴ by whole-pixel offset, tabulated once per patch.
  const int span_x = 2 * member.cols - 1;
  std::vector<double> inverse_distance(static_cast<std::size_t>(span_x) * (2 * member.rows - 1));
  for (int dy = 1 - member.rows; dy < member.rows; ++dy)
    for (int dx = 1 - member.cols; dx < member.cols; ++dx) {
      const double r2 = dx * dx + dy * dy;
      inverse_distance[static_cast<std::size_t>((dy + member.rows - 1) * span_x + dx + member.cols - 1)] =
          r2 > 0.0 ? 1.0 / (r2 * r2) : 0.0;
    }
  std::vector<Sample> samples;
  for (int y = 0; y < member.rows; ++y)
    for (int x = 0; x < member.cols; ++x) {
      const Eigen::Vector3d p = colour(patch.at<cv::Vec3b>(y, x));
      if (dist.at<std::uint8_t>(y, x) > kEdgeReach + 1 || clipped(p)) continue;
      // The table shifted to this pixel: ring pixel (x', y') reads the entry of (x' − x, y' − y).
      const double* from =
          &inverse_distance[static_cast<std::size_t>((member.rows - 1 - y) * span_x + member.cols - 1 - x)];
      double sum = 0.0, weight = 0.0;
      for (const RingPixel& b : ring) {
        const double w = from[b.y * span_x + b.x];
        sum += w * b.signal;
        weight += w;
      }
      samples.push_back({Eigen::Vector2d(origin.x + x, origin.y + y), p.dot(axis) - sum / weight});
    }
  const int n = static_cast<int>(samples.size());
  if (n < 8) return false;
  // A blurred image spreads a neighbour's edge or the chassis' rim into the fitted pixels,
  // where the background read from the ring is no longer right; there the fit is not to be
  // trusted and the weighted centroid stands. Blurred is where the pixels, at the starting
  // centre, are explained better by a wide edge than by a sharp one.
  const Eigen::Vector2d at_start(start.x, start.y);
  if (edgeResidual(samples, at_start, shape, kBlurredEdge) < edgeResidual(samples, at_start, shape, kSharpEdge))
    return false;

  // The model: the share of each pixel inside the ellipse (a ramp across the edge as wide as
  // the pixel is along the edge's normal) times a shading that is a plane plus a dome over the
  // ball (a Lambertian sphere lit from any side where the light reaches all of it), plus the
  // background's own residue. Linear in the shading, solved for each centre tried; the centre
  // by Gauss-Newton on the residual with the shading held (the gradient is exact there, as the
  // residual is orthogonal to the shading's columns).
  const Eigen::Vector2d major = shape.major_axis, minor(-major.y(), major.x());
  const Eigen::Vector2d major_a = major / shape.semi_major, minor_b = minor / shape.semi_minor;
  const Eigen::Vector2d first(start.x, start.y);
  // Each pixel's ramp width, from its direction seen from the first guess: held fixed so that
  // the model is smooth in the centre.
  std::vector<double> width(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = samples[static_cast<std::size_t>(i)].at - first;
    const double len = q.norm();
    width[static_cast<std::size_t>(i)] = len > 1e-9 ? (std::abs(q.x()) + std::abs(q.y())) / len : 1.0;
  }
  Eigen::Matrix<double, Eigen::Dynamic, 5> design(n, 5);
  Eigen::Matrix<double, Eigen::Dynamic, 8> slope(n, 8);  // d design(i, 0..3) / d centre (x, y)
  Eigen::VectorXd signal(n), r(n);
  for (int i = 0; i < n; ++i) signal(i) = samples[static_cast<std::size_t>(i)].signal;
  Eigen::Matrix<double, 5, 1> k;
  Eigen::Matrix<double, 5, 5> normal;
  auto evaluate = [&](const Eigen::Vector2d& centre) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d q0 = samples[static_cast<std::size_t>(i)].at - centre;
      const double rho0 = std::hypot(q0.dot(major_a), q0.dot(minor_b));
      // Pixels the edge may cross are summed over kSub × kSub sub-pixels, each with its ramp:
      // the curvature of a ball a few pixels across changes how much of a pixel it covers.
      const int sub = std::abs(rho0 - 1.0) * shape.semi_minor < 1.0 ? kSub : 1;
      const double w = width[static_cast<std::size_t>(i)] / sub;
      double f[4] = {0.0, 0.0, 0.0, 0.0};
      Eigen::Vector2d df[4] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                               Eigen::Vector2d::Zero()};
      for (int j = 0; j < sub * sub; ++j) {
        const Eigen::Vector2d q =
            q0 + (sub == 1 ? Eigen::Vector2d::Zero()
                           : Eigen::Vector2d((j % sub + 0.5) / sub - 0.5, (j / sub + 0.5) / sub - 0.5));
        const double a = q.dot(major_a), b = q.dot(minor_b);
        const double rho = std::sqrt(a * a + b * b), len = q.norm();
        // Derivatives with respect to the centre, which moves q by minus as much.
        const Eigen::Vector2d drho = rho > 1e-9 ? Eigen::Vector2d(-(a * major_a + b * minor_b) / rho)
                                                : Eigen::Vector2d::Zero();
        double cover = rho < 1.0 ? 1.0 : 0.0;
        Eigen::Vector2d dcover = Eigen::Vector2d::Zero();
        if (sub > 1 && len > 1e-9 && rho > 1e-9) {
          // (px from the centre to the edge this way) − len, over the ramp's width
          const double t = 0.5 + len * (1.0 / rho - 1.0) / w;
          cover = std::clamp(t, 0.0, 1.0);
          if (t > 0.0 && t < 1.0) dcover = ((-q / len) * (1.0 / rho - 1.0) - len / (rho * rho) * drho) / w;
        }
        const double dome = std::sqrt(std::max(0.0, 1.0 - rho * rho));
        f[0] += cover;
        df[0] += dcover;
        f[1] += cover * q.x();
        df[1] += dcover * q.x() - Eigen::Vector2d(cover, 0.0);
        f[2] += cover * q.y();
        df[2] += dcover * q.y() - Eigen::Vector2d(0.0, cover);
        f[3] += cover * dome;
        // The dome's slope is unbounded at its rim: capped, it only slows the last steps there.
        df[3] += dcover * dome - cover * rho / std::max(dome, 0.2) * drho;
      }
      const double scale = 1.0 / (sub * sub);
      for (int c = 0; c < 4; ++c) {
        const double s = c == 1 || c == 2 ? scale / shape.semi_major : scale;
        design(i, c) = f[c] * s;
        slope(i, 2 * c) = df[c].x() * s;
        slope(i, 2 * c + 1) = df[c].y() * s;
      }
      design(i, 4) = 1.0;
    }
    normal = design.transpose() * design;
    k = normal.ldlt().solve(design.transpose() * signal);
    r = design * k - signal;
  };

  Eigen::Vector2d centre = first;
  Eigen::Matrix<double, Eigen::Dynamic, 2> jac(n, 2);
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    evaluate(centre);
    for (int c = 0; c < 2; ++c)
      jac.col(c) = slope.col(c) * k(0) + slope.col(2 + c) * k(1) + slope.col(4 + c) * k(2) + slope.col(6 + c) * k(3);
    // The part of the slope the shading could absorb is no move of the centre.
    jac -= design * normal.ldlt().solve(design.transpose() * jac);
    const Eigen::Matrix2d jtj = jac.transpose() * jac;
    if (!(std::abs(jtj.determinant()) > 1e-12)) return false;
    Eigen::Vector2d step = -jtj.ldlt().solve(jac.transpose() * r);
    if (!step.allFinite()) return false;
    if (step.norm() > 0.5) step *= 0.5 / step.norm();
    centre += step;
    if (step.norm() < kConverged) break;
  }
  // The fitted shading at the ball's centre must be a ball's, brighter than its background.
  if (!centre.allFinite() || !(k(0) + k(3) > 0.0) || (centre - first).norm() > 1.5) return false;
  out.contrast = k(0) + k(3);
  out.residual = std::sqrt(r.squaredNorm() / n);
  out.centre = cv::Point2d(centre.x(), centre.y());
  out.area = M_PI * shape.semi_major * shape.semi_minor;
  return true;
}

Eigen::Vector2d silhouetteCentreNormalized(const Eigen::Vector3d& centre, double radius) {
  const double distance = centre.norm(), off_axis = centre.head<2>().norm();
  if (!(centre.z() > 0.0) || !(distance > radius)) return Eigen::Vector2d::Zero();
  if (off_axis <= 0.0) return Eigen::Vector2d::Zero();
  // The silhouette's outline meets the radial line at angles θ ± α from the optical axis
  // (α the cone's half-angle); the ellipse's centre is halfway between tan(θ + α) and
  // tan(θ − α): sin 2θ / (cos 2θ + cos 2α).
  const double theta = std::atan2(off_axis, centre.z()), alpha = std::asin(radius / distance);
  const double rho = std::sin(2.0 * theta) / (std::cos(2.0 * theta) + std::cos(2.0 * alpha));
  return centre.head<2>() / off_axis * rho;
}

bool sphereCentreOnPlane(const CameraModel& camera, const cv::Point2d& pixel, double radius, double plane_z,
                         Eigen::Vector3d& world) {
  const Eigen::Isometry3d& wo = camera.worldFromOptical();
  const Eigen::Vector3d ray = wo.linear().transpose() * camera.rayInWorld(pixel);
  if (!(ray.z() > 0.0)) return false;
  const Eigen::Vector2d m = ray.head<2>() / ray.z();
  const double rho = m.norm();
  const Eigen::Vector3d& focal = wo.translation();
  auto meet = [&](const Eigen::Vector3d& direction_optical, Eigen::Vector3d& at) {
    const Eigen::Vector3d d = wo.linear() * direction_optical;
    if (std::abs(d.z()) < 1e-12) return false;
    const double s = (plane_z - focal.z()) / d.z();
    if (!(s > 0.0)) return false;
    at = focal + s * d;
    return true;
  };
  if (!meet(ray, world)) return false;
  if (rho <= 0.0) return true;  // on the optical axis the two centres coincide
  // Inverts sin 2θ / (cos 2θ + cos 2α) = ρ for θ: 2θ = atan ρ + asin(ρ cos 2α / √(1 + ρ²)). The
  // half-angle α depends on the distance, which depends on θ only slightly: a few rounds.
  for (int round = 0; round < 3; ++round) {
    const double distance = (world - focal).norm();
    if (!(distance > radius)) return false;
    const double alpha = std::asin(radius / distance);
    const double theta =
        0.5 * (std::atan(rho) + std::asin(rho * std::cos(2.0 * alpha) / std::sqrt(1.0 + rho * rho)));
    const Eigen::Vector2d radial = m / rho;
    if (!meet(Eigen::Vector3d(radial.x() * std::sin(theta), radial.y() * std::sin(theta), std::cos(theta)), world))
      return false;
  }
  return true;
}

}  // namespace omni_vision

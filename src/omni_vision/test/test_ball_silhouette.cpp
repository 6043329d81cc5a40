#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "omni_vision/ball_silhouette.hpp"
#include "omni_vision/marker_tracker.hpp"

using namespace omni_vision;

namespace {
const double kTilt = 45.47 * M_PI / 180.0;

CameraModel seedCamera() {
  CameraIntrinsics in;
  in.width = 320;
  in.height = 240;
  in.K = cv::Matx33d(343.0, 0, 160.0, 0, 343.0, 120.0, 0, 0, 1);
  return CameraModel(in, worldFromOptical(1.83, kTilt));
}

// A ray-cast renderer of its own, unlike the simulated camera's: Lambertian balls with a
// white highlight, lit from `light` (world), over a floor of two tints split by a line at
// world x = `seam_x` (so that the background changes behind a ball), 6×6 rays per pixel.
struct Shaded {
  Eigen::Vector3d light{0.3, 0.4, 1.0};
  double level = 1.0;     // light factor
  double ambient = 0.3;
  double seam_x = 1e9;
  double specular = 0.25;
};

struct Ball {
  Eigen::Vector3d centre;
  Eigen::Vector3d bgr;  // 0-255 at full light
  double radius = 0.02;
};

cv::Mat render(const CameraModel& cam, const std::vector<Ball>& balls, const Shaded& s) {
  const auto& in = cam.intrinsics();
  cv::Mat img(in.height, in.width, CV_8UC3);
  const Eigen::Vector3d eye = cam.worldFromOptical().translation(), l = s.light.normalized();
  const int n = 6;
  std::vector<cv::Point2d> at;
  for (const Ball& b : balls) at.push_back(cam.worldToPixel(b.centre));
  // Only pixels near a ball are cast finely.
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      bool near = false;
      for (const cv::Point2d& p : at) near |= std::abs(p.x - u) < 12 && std::abs(p.y - v) < 12;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      const int m = near ? n : 1;
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
          const cv::Point2d q(u + (m == 1 ? 0.0 : (i + 0.5) / m - 0.5), v + (m == 1 ? 0.0 : (j + 0.5) / m - 0.5));
          const Eigen::Vector3d d = cam.rayInWorld(q);
          double t_best = 1e9;
          Eigen::Vector3d colour;
          for (const Ball& b : balls) {
            const Eigen::Vector3d oc = eye - b.centre;
            const double bq = oc.dot(d), c = oc.squaredNorm() - b.radius * b.radius, disc = bq * bq - c;
            if (disc < 0.0) continue;
            const double t = -bq - std::sqrt(disc);
            if (t <= 0.0 || t >= t_best) continue;
            t_best = t;
            const Eigen::Vector3d normal = (eye + t * d - b.centre).normalized();
            const Eigen::Vector3d half = (l - d).normalized();
            const double shade = s.ambient + (1.0 - s.ambient) * std::max(0.0, normal.dot(l));
            const double spec = s.specular * std::pow(std::max(0.0, normal.dot(half)), 40.0);
            colour = (b.bgr * shade + Eigen::Vector3d::Constant(255.0 * spec)) * s.level;
          }
          if (t_best == 1e9) {
            const double t = -eye.z() / d.z();
            const Eigen::Vector3d at = eye + t * d;
            colour = (at.x() < s.seam_x ? Eigen::Vector3d(120, 128, 140) : Eigen::Vector3d(150, 140, 125)) * s.level;
          }
          sum += colour;
        }
      sum /= m * m;
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(sum[0]), cv::saturate_cast<uchar>(sum[1]),
                                          cv::saturate_cast<uchar>(sum[2]));
    }
  return img;
}

const Eigen::Vector3d kBlueBgr(255, 51, 0), kGreenBgr(25, 204, 0);

std::vector<Ball> robot(double x, double y, double yaw) {
  return {{{x, y, 0.20}, kBlueBgr}, {{x + 0.12 * std::cos(yaw), y + 0.12 * std::sin(yaw), 0.20}, kGreenBgr}};
}

// The ellipse's centre in pixels, for a sphere centred at `world`.
cv::Point2d silhouettePixel(const CameraModel& cam, const Eigen::Vector3d& world, double radius) {
  const Eigen::Vector2d m = silhouetteCentreNormalized(cam.worldFromOptical().inverse() * world, radius);
  const cv::Matx33d& k = cam.intrinsics().K;
  return {k(0, 0) * m.x() + k(0, 2), k(1, 1) * m.y() + k(1, 2)};
}
}  // namespace

TEST(BallSilhouette, EllipseCentreIsTheCentroidOfTheSilhouette) {
  // Brute force: the directions within the cone's half-angle of the centre's, on a fine grid
  // of the normalized image plane; their centroid is the silhouette's centre.
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.5, 0.4, 1.0), Eigen::Vector3d(-0.3, 0.1, 0.8),
                                   Eigen::Vector3d(0.0, 0.0, 1.0)}) {
    const double radius = 0.1, alpha = std::asin(radius / c.norm());
    const Eigen::Vector3d axis = c.normalized();
    const Eigen::Vector2d guess = c.head<2>() / c.z();
    double sx = 0.0, sy = 0.0, n = 0.0, x_min = 1e9, x_max = -1e9;
    const double step = 2e-4;
    for (double y = guess.y() - 0.2; y <= guess.y() + 0.2; y += step)
      for (double x = guess.x() - 0.2; x <= guess.x() + 0.2; x += step)
        if (Eigen::Vector3d(x, y, 1.0).normalized().dot(axis) >= std::cos(alpha)) {
          sx += x;
          sy += y;
          n += 1.0;
          x_min = std::min(x_min, x);
          x_max = std::max(x_max, x);
        }
    const Eigen::Vector2d e = silhouetteCentreNormalized(c, radius);
    EXPECT_NEAR(e.x(), sx / n, 3e-4) << c.transpose();
    EXPECT_NEAR(e.y(), sy / n, 3e-4) << c.transpose();
    // Off the axis the silhouette's centre lies farther out than the projected centre.
    if (guess.norm() > 0.0) {
      EXPECT_GT(e.norm(), guess.norm() + 1e-3);
    } else {
      EXPECT_EQ(e.norm(), 0.0);
    }
  }
  EXPECT_EQ(silhouetteCentreNormalized({0.0, 0.0, -1.0}, 0.1).norm(), 0.0);  // behind the camera
  EXPECT_EQ(silhouetteCentreNormalized({0.01, 0.0, 0.01}, 0.1).norm(), 0.0); // camera inside
}

TEST(BallSilhouette, SphereCentreOnPlaneInvertsThePerspectiveOffset) {
  const CameraModel cam = seedCamera();
  double worst_naive = 0.0;
  for (double x : {-0.7, 0.0, 0.7})
    for (double y : {1.0, 2.0, 3.0}) {
      const Eigen::Vector3d truth(x, y, 0.20);
      const cv::Point2d pixel = silhouettePixel(cam, truth, 0.02);
      Eigen::Vector3d back, naive;
      ASSERT_TRUE(sphereCentreOnPlane(cam, pixel, 0.02, 0.20, back));
      EXPECT_NEAR((back - truth).norm(), 0.0, 1e-9) << x << " " << y;
      ASSERT_TRUE(cam.pixelToPlane(pixel, 0.20, naive));
      worst_naive = std::max(worst_naive, (naive - truth).norm());
    }
  // The offset it removes: about a tenth of a millimetre at this camera's corners.
  EXPECT_GT(worst_naive, 5e-5);
  Eigen::Vector3d w;
  EXPECT_FALSE(sphereCentreOnPlane(cam, {160.0, 120.0}, 0.02, 5.0, w));  // plane above the camera
}

TEST(BallSilhouette, ShapeMatchesTheSilhouettesExtent) {
  const CameraModel cam = seedCamera();
  const Eigen::Vector3d world(0.6, 1.1, 0.20);
  const SilhouetteShape shape = silhouetteShape(cam, world, 0.02);
  const Eigen::Vector3d c = cam.worldFromOptical().inverse() * world;
  const double alpha = std::asin(0.02 / c.norm()), theta = std::atan2(c.head<2>().norm(), c.z());
  const double f = cam.intrinsics().K(0, 0);
  EXPECT_NEAR(shape.semi_major, f * 0.5 * (std::tan(theta + alpha) - std::tan(theta - alpha)), 1e-9);
  EXPECT_GT(shape.semi_major, shape.semi_minor);
  EXPECT_NEAR(shape.major_axis.dot(c.head<2>().normalized()), 1.0, 1e-12);
  EXPECT_EQ(silhouetteShape(cam, Eigen::Vector3d(0.0, 0.0, 1.83), 0.02).semi_major, 0.0);  // camera inside
}

// The tracker's error with the silhouette fit and with the earlier saturation-weighted
// centroid, over the workspace on this file's renderer, lit from the side at three levels.
TEST(BallSilhouette, TrackerBiasOnAnotherRendererAtThreeLights) {
  const CameraModel cam = seedCamera();
  TrackerConfig fit_config, old_config;
  fit_config.use_roi = old_config.use_roi = false;
  old_config.centroid = CentroidMethod::SaturationWeighted;
  MarkerTracker fit(cam, MarkerLayout{}, fit_config), old(cam, MarkerLayout{}, old_config);
  for (double level : {0.6, 1.0, 1.3}) {
    Shaded s;
    s.level = level;
    double se_fit = 0.0, se_old = 0.0, sy_fit = 0.0, sy_old = 0.0, worst = 0.0;
    int n = 0;
    for (double x : {-0.6, 0.0, 0.6})
      for (double y : {1.1, 2.0, 2.9})
        for (double yaw : {0.3, 2.0, -1.2}) {
          const cv::Mat img = render(cam, robot(x, y, yaw), s);
          const Detection a = fit.process(img), b = old.process(img);
          ASSERT_TRUE(a.valid) << a.reason << " at " << x << " " << y << " light " << level;
          ASSERT_TRUE(b.valid) << b.reason;
          const double e = std::hypot(a.x - x, a.y - y);
          se_fit += e * e;
          worst = std::max(worst, e);
          se_old += std::pow(std::hypot(b.x - x, b.y - y), 2);
          sy_fit += std::pow(std::remainder(a.yaw - yaw, 2 * M_PI), 2);
          sy_old += std::pow(std::remainder(b.yaw - yaw, 2 * M_PI), 2);
          ++n;
        }
    const double rms_fit = std::sqrt(se_fit / n), rms_old = std::sqrt(se_old / n);
    const double yaw_fit = std::sqrt(sy_fit / n) * 180 / M_PI, yaw_old = std::sqrt(sy_old / n) * 180 / M_PI;
    RecordProperty("light_" + std::to_string(level), std::to_string(rms_fit * 1e3) + " mm");
    std::printf("light %.1f: silhouette fit RMS %.2f mm (max %.2f), yaw RMS %.3f deg; saturation-weighted RMS "
                "%.2f mm, yaw RMS %.3f deg\n",
                level, rms_fit * 1e3, worst * 1e3, yaw_fit, rms_old * 1e3, yaw_old);
    EXPECT_LT(rms_fit, 0.0010) << "light " << level;
    EXPECT_LT(yaw_fit, 0.3) << "light " << level;
    EXPECT_LT(rms_fit, rms_old) << "light " << level;
  }
}

TEST(BallSilhouette, BackgroundChangingBehindTheBall) {
  // A floor seam right behind the blue ball: a background estimated as one colour would pull
  // the fit toward one side.
  const CameraModel cam = seedCamera();
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  Shaded s;
  for (double dx : {-0.004, 0.0, 0.004}) {
    s.seam_x = 0.3 + dx;
    tracker.reset();
    const Detection d = tracker.process(render(cam, robot(0.3, 2.0, 1.2), s));
    ASSERT_TRUE(d.valid) << d.reason;
    EXPECT_NEAR(d.x, 0.3, 0.0015);
    EXPECT_NEAR(d.y, 2.0, 0.0015);
  }
}

TEST(BallSilhouette, FitRefusesWhatIsNoBall) {
  const CameraModel cam = seedCamera();
  const Eigen::Vector3d world(0.0, 2.0, 0.20);
  const SilhouetteShape shape = silhouetteShape(cam, world, 0.02);
  const cv::Point2d at = cam.worldToPixel(world);
  const cv::Rect patch(int(at.x) - 8, int(at.y) - 8, 17, 17);
  SilhouetteCentroid out;
  // A ball of the background's own colour: nothing sets it apart.
  {
    Shaded s;
    cv::Mat img = render(cam, {{world, Eigen::Vector3d(120, 128, 140)}}, s);
    cv::Mat member(patch.size(), CV_8U, cv::Scalar(0));
    cv::circle(member, {8, 8}, 2, cv::Scalar(255), cv::FILLED);
    EXPECT_FALSE(fitSilhouette(img, member, patch.tl(), shape, at, out));
  }
  // A tiny blob: one pixel of colour is too little to fit.
  {
    cv::Mat img(240, 320, CV_8UC3, cv::Scalar(120, 128, 140));
    img.at<cv::Vec3b>(int(at.y), int(at.x)) = cv::Vec3b(255, 51, 0);
    cv::Mat member(3, 3, CV_8U, cv::Scalar(0));
    member.at<std::uint8_t>(1, 1) = 255;
    EXPECT_FALSE(fitSilhouette(img, member, cv::Point(int(at.x) - 1, int(at.y) - 1), shape, at, out));
  }
  // No shape (the camera inside the sphere).
  {
    Shaded s;
    const cv::Mat img = render(cam, {{world, kBlueBgr}}, s);
    cv::Mat member(patch.size(), CV_8U, cv::Scalar(0));
    cv::circle(member, {8, 8}, 2, cv::Scalar(255), cv::FILLED);
    EXPECT_FALSE(fitSilhouette(img, member, patch.tl(), SilhouetteShape{}, at, out));
    EXPECT_TRUE(fitSilhouette(img, member, patch.tl(), shape, at, out));
  }
}

TEST(BallSilhouette, PartialOrHiddenBallsGiveNoPose) {
  const CameraModel cam = seedCamera();
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  Shaded s;
  // The green ball cut by the image's left border: the robot at the left edge of the view.
  const double y = 2.0;
  Eigen::Vector3d left;
  ASSERT_TRUE(cam.pixelToPlane({0.0, cam.worldToPixel({0.0, y, 0.2}).y}, 0.2, left));
  for (double shift : {0.0, 0.01}) {
    tracker.reset();
    const Detection d = tracker.process(render(cam, robot(left.x() + 0.12 + shift, y, M_PI), s));
    EXPECT_FALSE(d.valid) << "ball at the border reported, shift " << shift;
  }
  // The same robot well inside the view is found.
  tracker.reset();
  EXPECT_TRUE(tracker.process(render(cam, robot(left.x() + 0.2, y, M_PI), s)).valid);
  // The blue ball half hidden behind a grey post standing in front of it.
  tracker.reset();
  cv::Mat hidden = render(cam, robot(0.0, 2.0, 0.5), s);
  const cv::Point2d b = cam.worldToPixel({0.0, 2.0, 0.2});
  cv::rectangle(hidden, cv::Point(int(b.x), int(b.y) - 6), cv::Point(int(b.x) + 6, int(b.y) + 6),
                cv::Scalar(120, 128, 140), cv::FILLED);
  EXPECT_FALSE(tracker.process(hidden).valid);
}

TEST(BallSilhouette, BlurredImageFallsBackToTheWeightedCentroid) {
  // Under a 1 px blur the fit leaves the ball to the weighted centroid, so the tracker gives
  // the earlier method's pose; on the sharp image it fits.
  const CameraModel cam = seedCamera();
  TrackerConfig fit_config, old_config;
  fit_config.use_roi = old_config.use_roi = false;
  old_config.centroid = CentroidMethod::SaturationWeighted;
  MarkerTracker fit(cam, MarkerLayout{}, fit_config), old(cam, MarkerLayout{}, old_config);
  Shaded s;
  for (double x : {-0.4, 0.3})
    for (double y : {1.3, 2.6}) {
      const cv::Mat sharp = render(cam, robot(x, y, 0.7), s);
      cv::Mat blurred;
      cv::GaussianBlur(sharp, blurred, cv::Size(7, 7), 1.0, 1.0, cv::BORDER_REFLECT_101);
      const Detection a = fit.process(sharp);
      ASSERT_TRUE(a.valid) << a.reason;
      EXPECT_TRUE(a.centre.silhouette && a.heading.silhouette) << x << " " << y;
      const Detection b = fit.process(blurred), c = old.process(blurred);
      ASSERT_TRUE(b.valid && c.valid) << b.reason << " / " << c.reason;
      EXPECT_FALSE(b.centre.silhouette || b.heading.silhouette) << x << " " << y;
      EXPECT_DOUBLE_EQ(b.x, c.x);
      EXPECT_DOUBLE_EQ(b.y, c.y);
      EXPECT_DOUBLE_EQ(b.yaw, c.yaw);
    }
}

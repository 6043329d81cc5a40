// The simulated camera's renderer: balls land where cv::projectPoints puts them (with the
// camera pose computed here from h and θ), frames are deterministic, noise changes per frame,
// distractors appear, distortion is honoured, bad inputs are refused.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "omni_sim/sim_camera_renderer.hpp"

namespace {

using omni_sim::SimBall;
using omni_sim::SimCameraIntrinsics;
using omni_sim::SimCameraPose;
using omni_sim::SimCameraRenderer;
using omni_sim::SimRenderSettings;
using omni_sim::SimRobotScene;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTilt = 45.47 * kPi / 180.0;
constexpr double kHeight = 1.83;

// The seed camera, scaled: 1 = 320×240, 2 = 640×480.
SimCameraIntrinsics seedCamera(int scale, std::vector<double> D = {}) {
  SimCameraIntrinsics in;
  in.width = 320 * scale;
  in.height = 240 * scale;
  in.K = cv::Matx33d(343.0 * scale, 0.0, 160.0 * scale, 0.0, 343.0 * scale, 120.0 * scale, 0.0, 0.0, 1.0);
  in.D = std::move(D);
  return in;
}

// The robot of omni.urdf.
SimRobotScene omniRobot() {
  SimRobotScene robot;
  SimBall blue, green;
  blue.centre = Eigen::Vector3d(0.0, 0.0, 0.20);
  blue.radius = 0.02;
  blue.rgb = Eigen::Vector3d(0.0, 0.2, 1.0);
  green.centre = Eigen::Vector3d(0.12, 0.0, 0.20);
  green.radius = 0.02;
  green.rgb = Eigen::Vector3d(0.0, 0.8, 0.1);
  robot.markers = {blue, green};
  return robot;
}

Eigen::Isometry3d robotAt(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// cv::projectPoints with the camera pose built here from h and θ (world → optical: the
// transpose of R_world_from_optical = [x_opt y_opt z_opt], camera centre (0, 0, h)).
cv::Point2d projectHere(const SimCameraIntrinsics& in, const Eigen::Vector3d& p_world,
                        double h = kHeight, double tilt = kTilt) {
  const double s = std::sin(tilt), c = std::cos(tilt);
  const cv::Matx33d R_ow(1.0, 0.0, 0.0,  //
                         0.0, -c, -s,    //
                         0.0, s, -c);
  const cv::Vec3d C(0.0, 0.0, h);
  const cv::Vec3d t = -(R_ow * C);
  cv::Vec3d rvec;
  cv::Rodrigues(R_ow, rvec);
  std::vector<cv::Point3d> object{cv::Point3d(p_world.x(), p_world.y(), p_world.z())};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, t, in.K, in.D, image);
  return image.front();
}

// Pixels within a hue range (degrees), S >= 100, V >= 40 (OpenCV 8-bit HSV).
cv::Mat hueMask(const cv::Mat& bgr, double hue_lo_deg, double hue_hi_deg) {
  cv::Mat hsv, mask;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(std::ceil(hue_lo_deg / 2.0), 100, 40), cv::Scalar(std::floor(hue_hi_deg / 2.0), 255, 255),
              mask);
  return mask;
}

// The centroid of the mask's pixels within `radius` of `near` (-1, -1 when none).
cv::Point2d centroidNear(const cv::Mat& mask, const cv::Point2d& near, double radius, int* count = nullptr) {
  double su = 0.0, sv = 0.0;
  int n = 0;
  for (int v = std::max(0, static_cast<int>(near.y - radius)); v <= std::min(mask.rows - 1, static_cast<int>(near.y + radius)); ++v)
    for (int u = std::max(0, static_cast<int>(near.x - radius)); u <= std::min(mask.cols - 1, static_cast<int>(near.x + radius)); ++u)
      if (mask.at<uchar>(v, u) && std::hypot(u - near.x, v - near.y) <= radius) {
        su += u;
        sv += v;
        ++n;
      }
  if (count) *count = n;
  return n ? cv::Point2d(su / n, sv / n) : cv::Point2d(-1.0, -1.0);
}

const double kBlueHue[2] = {205.0, 250.0};
const double kGreenHue[2] = {100.0, 150.0};

double blueCentroidError(SimCameraRenderer& renderer, const SimCameraIntrinsics& in, const Eigen::Isometry3d& pose,
                         std::uint64_t frame) {
  const cv::Mat image = renderer.render(pose, frame);
  const cv::Point2d expected = projectHere(in, pose * Eigen::Vector3d(0.0, 0.0, 0.20));
  int n = 0;
  const cv::Point2d found = centroidNear(hueMask(image, kBlueHue[0], kBlueHue[1]), expected, 15.0 * in.width / 320, &n);
  EXPECT_GT(n, 5) << "no blue ball near " << expected;
  return std::hypot(found.x - expected.x, found.y - expected.y);
}

class Sizes : public ::testing::TestWithParam<int> {};

TEST_P(Sizes, BlueBallLiesAtItsProjectedCentre) {
  const int scale = GetParam();
  const SimCameraIntrinsics in = seedCamera(scale);
  SimCameraRenderer renderer(in, SimCameraPose{kHeight, kTilt}, omniRobot());
  double worst = 0.0, sum2 = 0.0;
  int n = 0;
  std::uint64_t frame = 0;
  for (double x : {-0.6, -0.2, 0.0, 0.35, 0.6})
    for (double y : {1.05, 1.5, 2.0, 2.5, 2.95})
      for (double yaw : {0.0, 1.3, -2.4}) {
        const double e = blueCentroidError(renderer, in, robotAt(x, y, yaw), frame++);
        EXPECT_LT(e, 0.3) << "at (" << x << ", " << y << ", " << yaw << ")";
        worst = std::max(worst, e);
        sum2 += e * e;
        ++n;
      }
  std::printf("[ %dx%d ] blue centroid vs projectPoints over %d poses: rms %.3f px, max %.3f px\n", in.width,
              in.height, n, std::sqrt(sum2 / n), worst);
}

TEST_P(Sizes, GreenBallLiesAtItsProjectedCentre) {
  const int scale = GetParam();
  const SimCameraIntrinsics in = seedCamera(scale);
  SimCameraRenderer renderer(in, SimCameraPose{kHeight, kTilt}, omniRobot());
  double worst = 0.0;
  for (double x : {-0.5, 0.0, 0.5})
    for (double y : {1.2, 2.0, 2.8}) {
      const Eigen::Isometry3d pose = robotAt(x, y, 0.7);
      const cv::Mat image = renderer.render(pose, 3);
      const cv::Point2d expected = projectHere(in, pose * Eigen::Vector3d(0.12, 0.0, 0.20));
      const cv::Point2d found = centroidNear(hueMask(image, kGreenHue[0], kGreenHue[1]), expected, 15.0 * scale);
      const double e = std::hypot(found.x - expected.x, found.y - expected.y);
      EXPECT_LT(e, 0.3) << "at (" << x << ", " << y << ")";
      worst = std::max(worst, e);
    }
  std::printf("[ %dx%d ] green centroid: max %.3f px\n", in.width, in.height, worst);
}

// The ball moves in sub-pixel steps and its centroid follows (no pixel locking).
TEST_P(Sizes, CentroidFollowsSubPixelMotion) {
  const int scale = GetParam();
  const SimCameraIntrinsics in = seedCamera(scale);
  SimRenderSettings clean;
  clean.noise = 0.0;
  SimCameraRenderer renderer(in, SimCameraPose{kHeight, kTilt}, omniRobot(), clean);
  double worst = 0.0;
  for (int i = 0; i <= 20; ++i) {
    const double e = blueCentroidError(renderer, in, robotAt(0.1 + 0.0005 * i, 2.0, 0.0), 0);
    worst = std::max(worst, e);
  }
  EXPECT_LT(worst, 0.25);
  std::printf("[ %dx%d ] 0.5 mm steps: max centroid error %.3f px\n", in.width, in.height, worst);
}

INSTANTIATE_TEST_SUITE_P(SeedCamera, Sizes, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& i) { return i.param == 1 ? "320x240" : "640x480"; });

TEST(SimCameraRenderer, FramesAreDeterministicPerSeedAndFrame) {
  const SimCameraIntrinsics in = seedCamera(1);
  SimRenderSettings s;
  s.distractors = true;
  s.seed = 7;
  SimCameraRenderer a(in, SimCameraPose{}, omniRobot(), s), b(in, SimCameraPose{}, omniRobot(), s);
  const Eigen::Isometry3d pose = robotAt(0.1, 1.8, 0.4);
  const cv::Mat a5 = a.render(pose, 5);
  a.render(pose, 6);
  EXPECT_EQ(cv::norm(a5, b.render(pose, 5), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a5, a.render(pose, 5), cv::NORM_INF), 0.0);
  ASSERT_EQ(a5.type(), CV_8UC3);
  ASSERT_EQ(a5.cols, 320);
  ASSERT_EQ(a5.rows, 240);

  // Another seed: another floor and other distractors.
  s.seed = 8;
  SimCameraRenderer c(in, SimCameraPose{}, omniRobot(), s);
  EXPECT_GT(cv::norm(a5, c.render(pose, 5), cv::NORM_L1) / a5.total(), 1.0);
}

TEST(SimCameraRenderer, NoiseChangesWithTheFrameAndHasTheGivenSigma) {
  const SimCameraIntrinsics in = seedCamera(1);
  for (double sigma : {1.0, 4.0}) {
    SimRenderSettings s;
    s.noise = sigma;
    SimCameraRenderer renderer(in, SimCameraPose{}, omniRobot(), s);
    const Eigen::Isometry3d pose = robotAt(0.0, 2.0, 0.0);
    cv::Mat f1, f2, diff;
    renderer.render(pose, 1).convertTo(f1, CV_32F);
    renderer.render(pose, 2).convertTo(f2, CV_32F);
    cv::subtract(f1, f2, diff);
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff.reshape(1), mean, stddev);
    // The difference of two frames has σ√2 (plus a little rounding).
    EXPECT_NEAR(stddev[0], sigma * std::sqrt(2.0), 0.15 * sigma + 0.1) << "sigma " << sigma;
    EXPECT_NEAR(mean[0], 0.0, 0.05);
  }
  // No noise: frames are equal.
  SimRenderSettings quiet;
  quiet.noise = 0.0;
  SimCameraRenderer renderer(in, SimCameraPose{}, omniRobot(), quiet);
  const Eigen::Isometry3d pose = robotAt(0.0, 2.0, 0.0);
  EXPECT_EQ(cv::norm(renderer.render(pose, 1), renderer.render(pose, 2), cv::NORM_INF), 0.0);
}

TEST(SimCameraRenderer, DistractorsAppearWhenEnabled) {
  const SimCameraIntrinsics in = seedCamera(2);
  SimRenderSettings s;
  s.distractors = true;
  s.robot_start = Eigen::Vector2d(0.2, 2.0);
  SimCameraRenderer with(in, SimCameraPose{}, omniRobot(), s);
  s.distractors = false;
  SimCameraRenderer without(in, SimCameraPose{}, omniRobot(), s);
  EXPECT_TRUE(without.distractors().empty());
  ASSERT_EQ(with.distractors().size(), 7u);

  const Eigen::Isometry3d pose = robotAt(0.2, 2.0, 0.5);
  const cv::Mat image = with.render(pose, 0), plain = without.render(pose, 0);
  cv::Mat hsv, plain_hsv;
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV_FULL);
  cv::cvtColor(plain, plain_hsv, cv::COLOR_BGR2HSV_FULL);
  const double hues[] = {185.0, 262.0, 160.0, 85.0, 75.0, 195.0, 228.0};
  for (std::size_t i = 0; i < with.distractors().size(); ++i) {
    const SimBall& b = with.distractors()[i];
    // On the floor, in the workspace (the big blue one just beyond its far edge), 0.35 m
    // from the start and from each other.
    const bool big_one = i + 1 == with.distractors().size();
    const double edge = big_one ? 0.2 : 0.0;
    EXPECT_NEAR(b.centre.z(), b.radius, 1e-12);
    EXPECT_GE(b.centre.x(), -0.7 - edge);
    EXPECT_LE(b.centre.x(), 0.7 + edge);
    EXPECT_GE(b.centre.y(), 1.0);
    EXPECT_LE(b.centre.y(), 3.0 + edge);
    EXPECT_GE((b.centre.head<2>() - s.robot_start).norm(), 0.35);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((b.centre.head<2>() - with.distractors()[j].centre.head<2>()).norm(), 0.35);
    const cv::Point2d p = projectHere(in, b.centre);
    const cv::Vec3b& c = hsv.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x));
    const double hue = c[0] * 360.0 / 256.0;
    EXPECT_LT(std::abs(std::remainder(hue - hues[i], 360.0)), 6.0) << "distractor " << i << " hue " << hue;
    EXPECT_GT(c[1], 150) << "distractor " << i;
    EXPECT_LT(plain_hsv.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x))[1], 100) << "floor at distractor " << i;
  }
  // None of the six coloured ones is in the tracker's default ranges.
  for (int i = 0; i < 6; ++i) {
    const double h = hues[i];
    EXPECT_FALSE(h >= kBlueHue[0] && h <= kBlueHue[1]);
    EXPECT_FALSE(h >= kGreenHue[0] && h <= kGreenHue[1]);
  }
  // The big blue one: blue, about four times the marker's area at its distance, far from
  // the start.
  const SimBall& big = with.distractors().back();
  EXPECT_DOUBLE_EQ(big.radius, 0.04);
  EXPECT_GE((big.centre.head<2>() - s.robot_start).norm(), 0.6);
  const cv::Mat blue = hueMask(image, kBlueHue[0], kBlueHue[1]);
  int n_big = 0;
  const cv::Point2d big_px = projectHere(in, big.centre);
  const cv::Point2d centroid = centroidNear(blue, big_px, 40.0, &n_big);
  EXPECT_LT(std::hypot(centroid.x - big_px.x, centroid.y - big_px.y), 0.5);
  EXPECT_GT(n_big, 60);
  // The floor alone has no saturated blue or green.
  EXPECT_GT(cv::countNonZero(hueMask(plain, kBlueHue[0], kBlueHue[1])), 0);  // the marker
  EXPECT_EQ(cv::countNonZero(hueMask(without.background(), kBlueHue[0], kBlueHue[1])), 0);
  EXPECT_EQ(cv::countNonZero(hueMask(without.background(), kGreenHue[0], kGreenHue[1])), 0);
}

TEST(SimCameraRenderer, TheRobotHidesDistractorsBehindIt) {
  // A robot parked right in front of a distractor (toward the camera) hides it.
  const SimCameraIntrinsics in = seedCamera(1);
  SimRenderSettings s;
  s.distractors = true;
  s.noise = 0.0;
  SimCameraRenderer renderer(in, SimCameraPose{}, omniRobot(), s);
  const SimBall& b = renderer.distractors().front();
  const Eigen::Isometry3d pose = robotAt(b.centre.x(), b.centre.y() - 0.06, 0.0);
  const cv::Mat image = renderer.render(pose, 0);
  const cv::Point2d p = projectHere(in, b.centre);
  const cv::Vec3b c = image.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x));
  // Grey chassis, not the cyan ball.
  EXPECT_LT(std::abs(int(c[0]) - int(c[2])), 20);
  EXPECT_GT(c[1], 100);
}

TEST(SimCameraRenderer, DistortedBallLiesAtItsProjectPointsPixel) {
  const SimCameraIntrinsics in = seedCamera(1, {-0.1, 0.0, 0.0, 0.0, 0.0});
  SimCameraRenderer renderer(in, SimCameraPose{kHeight, kTilt}, omniRobot());
  const SimCameraIntrinsics pinhole = seedCamera(1);
  double worst = 0.0, moved = 0.0;
  for (double x : {-0.6, 0.0, 0.6})
    for (double y : {1.05, 2.0, 2.95}) {
      const Eigen::Isometry3d pose = robotAt(x, y, 0.3);
      const double e = blueCentroidError(renderer, in, pose, 0);
      EXPECT_LT(e, 0.3) << "at (" << x << ", " << y << ")";
      worst = std::max(worst, e);
      const cv::Point2d a = projectHere(in, pose * Eigen::Vector3d(0, 0, 0.2));
      const cv::Point2d b = projectHere(pinhole, pose * Eigen::Vector3d(0, 0, 0.2));
      moved = std::max(moved, std::hypot(a.x - b.x, a.y - b.y));
    }
  EXPECT_GT(moved, 1.5);  // the distortion matters where it is tested
  std::printf("[ k1 = -0.1 ] blue centroid vs projectPoints: max %.3f px (distortion moves it up to %.1f px)\n",
              worst, moved);
}

TEST(SimCameraRenderer, RendererPoseMatchesTheConvention) {
  const SimCameraIntrinsics in = seedCamera(1);
  SimCameraRenderer renderer(in, SimCameraPose{kHeight, kTilt}, omniRobot());
  // The optical axis meets the floor at y = h tan θ, in the image centre.
  const Eigen::Vector3d on_axis(0.0, kHeight * std::tan(kTilt), 0.0);
  const cv::Point2d p = renderer.project(on_axis);
  EXPECT_NEAR(p.x, 160.0, 1e-9);
  EXPECT_NEAR(p.y, 120.0, 1e-9);
  const cv::Point2d q = projectHere(in, Eigen::Vector3d(0.3, 1.4, 0.2));
  const cv::Point2d r = renderer.project(Eigen::Vector3d(0.3, 1.4, 0.2));
  EXPECT_NEAR(q.x, r.x, 1e-9);
  EXPECT_NEAR(q.y, r.y, 1e-9);
  // x to the right, farther away is higher in the image.
  EXPECT_GT(renderer.project(Eigen::Vector3d(0.2, 2.0, 0.0)).x, renderer.project(Eigen::Vector3d(0.0, 2.0, 0.0)).x);
  EXPECT_LT(renderer.project(Eigen::Vector3d(0.0, 2.5, 0.0)).y, renderer.project(Eigen::Vector3d(0.0, 2.0, 0.0)).y);
}

TEST(SimCameraRenderer, BlurAroundTheRobotEqualsBlurringTheWholeFrame) {
  const SimCameraIntrinsics in = seedCamera(1);
  SimRenderSettings sharp;
  sharp.noise = 0.0;
  sharp.distractors = true;
  SimRenderSettings blurred = sharp;
  blurred.blur = 1.2;
  SimCameraRenderer a(in, SimCameraPose{}, omniRobot(), sharp), b(in, SimCameraPose{}, omniRobot(), blurred);
  for (const auto& pose : {robotAt(0.0, 2.0, 0.3), robotAt(-0.68, 1.0, 1.0), robotAt(0.5, 3.2, -1.0)}) {
    cv::Mat expected;
    const int k = static_cast<int>(std::ceil(3.0 * blurred.blur));
    cv::GaussianBlur(a.render(pose, 0), expected, cv::Size(2 * k + 1, 2 * k + 1), blurred.blur, blurred.blur,
                     cv::BORDER_REFLECT_101);
    EXPECT_LE(cv::norm(expected, b.render(pose, 0), cv::NORM_INF), 1.0);
  }
}

TEST(SimCameraRenderer, LightScalesTheImage) {
  const SimCameraIntrinsics in = seedCamera(1);
  SimRenderSettings s;
  s.noise = 0.0;
  SimCameraRenderer normal(in, SimCameraPose{}, omniRobot(), s);
  s.light = 0.5;
  SimCameraRenderer dim(in, SimCameraPose{}, omniRobot(), s);
  const Eigen::Isometry3d pose = robotAt(0.0, 2.0, 0.0);
  const cv::Scalar m1 = cv::mean(normal.render(pose, 0)), m2 = cv::mean(dim.render(pose, 0));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m2[c], 0.5 * m1[c], 1.0);
  // The ball keeps its hue when dimmed.
  EXPECT_LT(blueCentroidError(dim, in, pose, 0), 0.3);
}

TEST(SimCameraRenderer, TheRobotIsDrawnWithShadedBalls) {
  const SimCameraIntrinsics in = seedCamera(2);
  SimRenderSettings s;
  s.noise = 0.0;
  SimCameraRenderer renderer(in, SimCameraPose{}, omniRobot(), s);
  const Eigen::Isometry3d pose = robotAt(0.0, 2.0, 0.0);
  const cv::Mat image = renderer.render(pose, 0);
  // The chassis top (seen between the centre and the rim, away from the masts) is grey.
  const cv::Point2d top = projectHere(in, pose * Eigen::Vector3d(-0.07, -0.05, 0.11));
  const cv::Vec3b c = image.at<cv::Vec3b>(cvRound(top.y), cvRound(top.x));
  EXPECT_LT(std::abs(int(c[0]) - int(c[2])), 12);
  EXPECT_GT(c[1], 110);
  // The ball's brightness varies over it (shading), its hue does not.
  const cv::Mat blue = hueMask(image, kBlueHue[0], kBlueHue[1]);
  cv::Mat hsv;
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
  double vmin = 255, vmax = 0;
  cv::Mat inner;
  cv::erode(blue, inner, cv::Mat());
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u)
      if (inner.at<uchar>(v, u)) {
        vmin = std::min<double>(vmin, hsv.at<cv::Vec3b>(v, u)[2]);
        vmax = std::max<double>(vmax, hsv.at<cv::Vec3b>(v, u)[2]);
        EXPECT_NEAR(hsv.at<cv::Vec3b>(v, u)[0], 114, 2);  // 228° / 2
      }
  EXPECT_GT(vmax - vmin, 30.0);
}

void expectRefused(const SimCameraIntrinsics& in, const SimCameraPose& pose, const std::string& names,
                   const std::string& value) {
  try {
    SimCameraRenderer renderer(in, pose, omniRobot());
    ADD_FAILURE() << "accepted " << names << " = " << value;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(names), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(SimCameraRenderer, BadInputsAreRefusedNamingTheValue) {
  const SimCameraPose good;
  SimCameraIntrinsics in = seedCamera(1);
  in.width = 0;
  expectRefused(in, good, "width", "0");
  in = seedCamera(1);
  in.height = -3;
  expectRefused(in, good, "height", "-3");
  in = seedCamera(1);
  in.K(0, 0) = 0.0;
  expectRefused(in, good, "fx", "0");
  in = seedCamera(1);
  in.K(1, 1) = -343.0;
  expectRefused(in, good, "fy", "-343");
  in = seedCamera(1);
  in.D = {0.1, 0.2, 0.3};
  expectRefused(in, good, "distortion", "3");
  in = seedCamera(1);
  expectRefused(in, SimCameraPose{0.0, kTilt}, "height", "0");
  expectRefused(in, SimCameraPose{-1.5, kTilt}, "height", "-1.5");
  expectRefused(in, SimCameraPose{kHeight, 0.0}, "tilt", "0");
  expectRefused(in, SimCameraPose{kHeight, 0.5 * kPi}, "tilt", "90");
  expectRefused(in, SimCameraPose{kHeight, 95.0 * kPi / 180.0}, "tilt", "95");
  expectRefused(in, SimCameraPose{kHeight, -10.0 * kPi / 180.0}, "tilt", "-10");
  // Settings.
  SimRenderSettings s;
  s.noise = -1.0;
  EXPECT_THROW(SimCameraRenderer(in, good, omniRobot(), s), std::invalid_argument);
  s = SimRenderSettings();
  s.light = std::nan("");
  EXPECT_THROW(SimCameraRenderer(in, good, omniRobot(), s), std::invalid_argument);
  SimRobotScene robot = omniRobot();
  robot.markers[0].radius = 0.0;
  EXPECT_THROW(SimCameraRenderer(in, good, robot), std::invalid_argument);
  s = SimRenderSettings();
  s.extra_balls.push_back(omniRobot().markers[0]);
  s.extra_balls[0].rgb = Eigen::Vector3d(0.0, 1.5, 0.0);
  EXPECT_THROW(SimCameraRenderer(in, good, omniRobot(), s), std::invalid_argument);
  s.extra_balls[0].rgb = Eigen::Vector3d(0.0, 0.5, 0.0);
  s.extra_balls[0].radius = -0.01;
  EXPECT_THROW(SimCameraRenderer(in, good, omniRobot(), s), std::invalid_argument);
}

TEST(SimCameraRenderer, ExtraBallsStandInTheWorld) {
  // A second pair of marker balls, at marker height with no robot under them: drawn into the
  // background where the camera sees them, blue where the blue one is.
  const SimCameraIntrinsics in = seedCamera(1);
  SimRenderSettings s;
  s.noise = 0.0;
  const SimRobotScene robot = omniRobot();
  for (const SimBall& m : robot.markers) {
    SimBall b = m;
    b.centre += Eigen::Vector3d(-0.4, 1.6, 0.0);
    s.extra_balls.push_back(b);
  }
  SimCameraRenderer renderer(in, SimCameraPose{}, robot, s);
  const cv::Mat image = renderer.render(robotAt(0.3, 2.2, 0.0), 0);
  for (const SimBall& b : s.extra_balls) {
    const cv::Point2d p = projectHere(in, b.centre);
    int n = 0;
    const bool blue = b.rgb.z() > b.rgb.y();
    const cv::Point2d c = centroidNear(hueMask(renderer.background(), blue ? kBlueHue[0] : kGreenHue[0],
                                               blue ? kBlueHue[1] : kGreenHue[1]),
                                       p, 6.0, &n);
    EXPECT_GT(n, 10);
    EXPECT_LT(std::hypot(c.x - p.x, c.y - p.y), 0.5);
    EXPECT_EQ(image.at<cv::Vec3b>(cvRound(p.y), cvRound(p.x)), renderer.background().at<cv::Vec3b>(cvRound(p.y), cvRound(p.x)));
  }
}

}  // namespace

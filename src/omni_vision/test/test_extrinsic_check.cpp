#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "omni_vision/extrinsic_check.hpp"

using namespace omni_vision;

namespace {

constexpr double kMarker = 0.2;  // m, the centre ball's height

CameraModel seedCamera(double tilt_deg) {
  CameraIntrinsics in;
  in.width = 320;
  in.height = 240;
  in.K = cv::Matx33d(343, 0, 160, 0, 343, 120, 0, 0, 1);
  return CameraModel(in, worldFromOptical(1.83, tilt_deg * M_PI / 180.0));
}

// The square the camera-guided robot drives, as the camera sees it: side `side` about (0, 2).
std::vector<Eigen::Vector2d> square(double side, int per_side = 50) {
  std::vector<Eigen::Vector2d> out;
  const Eigen::Vector2d c(0.0, 2.0);
  const Eigen::Vector2d corners[4] = {c + Eigen::Vector2d(-side / 2, -side / 2), c + Eigen::Vector2d(side / 2, -side / 2),
                                      c + Eigen::Vector2d(side / 2, side / 2), c + Eigen::Vector2d(-side / 2, side / 2)};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < per_side; ++i)
      out.push_back(corners[k] + (corners[(k + 1) % 4] - corners[k]) * i / per_side);
  return out;
}

// Where the robot really was, in an odometry frame turned, shifted and scaled against world.
std::vector<Eigen::Vector2d> odometry(const std::vector<Eigen::Vector2d>& truth, double scale, double noise,
                                      unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  const Eigen::Rotation2Dd turn(0.7);
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : truth)
    out.push_back(scale * (turn * (p - Eigen::Vector2d(0.0, 1.2))) + Eigen::Vector2d(n(rng), n(rng)));
  return out;
}

}  // namespace

TEST(TiltCheck, RecastingWithTheTiltChangeIsTheCameraOfThatTilt) {
  const CameraModel believed = seedCamera(45.47), other = seedCamera(46.47);
  const std::vector<Eigen::Vector2d> seen = square(0.5);
  const std::vector<Eigen::Vector2d> recast = recastWithTilt(believed, kMarker, seen, M_PI / 180.0);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    // The same pixel, cast by a camera 1 deg more tilted.
    Eigen::Vector3d w;
    ASSERT_TRUE(other.pixelToPlane(believed.worldToPixel({seen[i].x(), seen[i].y(), kMarker}), kMarker, w));
    EXPECT_NEAR((recast[i] - w.head<2>()).norm(), 0.0, 1e-9);
  }
}

TEST(TiltCheck, FindsATiltErrorOfOneDegreeEitherWay) {
  const CameraModel believed = seedCamera(45.47);
  const std::vector<Eigen::Vector2d> seen = square(0.5);
  for (const double error_deg : {1.0, -1.0, 0.3}) {
    // The robot drove the square the believed camera saw; it really was where the true camera
    // casts those pixels.
    const std::vector<Eigen::Vector2d> truth = recastWithTilt(believed, kMarker, seen, error_deg * M_PI / 180.0);
    const TiltCheck exact = checkTiltAgainstOdometry(believed, kMarker, seen, odometry(truth, 1.0, 0.0, 1));
    EXPECT_NEAR(exact.tilt_error_deg, error_deg, 1e-3);
    EXPECT_LT(exact.corrected_rms, 1e-5);
    if (std::abs(error_deg) >= 1.0) {
      EXPECT_GT(exact.shape_rms, 0.0025) << error_deg;  // 3 mm RMS on a 0.5 m square
    }
    // With 2 mm of odometry noise per axis (2.8 mm in the plane) and a 3 % scale error (the
    // mean wheel radius).
    const TiltCheck noisy = checkTiltAgainstOdometry(believed, kMarker, seen, odometry(truth, 1.03, 0.002, 2));
    EXPECT_NEAR(noisy.tilt_error_deg, error_deg, 0.1) << error_deg;
    EXPECT_NEAR(noisy.scale, 1.03, 0.002);
    EXPECT_NEAR(noisy.corrected_rms, 0.0028, 0.0004);
  }
  // A right camera: no error found, and the shape fits to the noise.
  const TiltCheck right = checkTiltAgainstOdometry(believed, kMarker, seen, odometry(seen, 0.98, 0.002, 3));
  EXPECT_NEAR(right.tilt_error_deg, 0.0, 0.1);
  EXPECT_NEAR(right.shape_rms, 0.0028, 0.0004);
  EXPECT_NEAR(right.scale, 0.98, 0.002);
}

TEST(TiltCheck, RefusesWhatCannotShowATilt) {
  const CameraModel believed = seedCamera(45.47);
  const std::vector<Eigen::Vector2d> seen = square(0.5);
  const std::vector<Eigen::Vector2d> odom = odometry(seen, 1.0, 0.0, 1);
  EXPECT_THROW(checkTiltAgainstOdometry(believed, kMarker, seen, {odom.begin(), odom.end() - 1}), std::invalid_argument);
  EXPECT_THROW(checkTiltAgainstOdometry(believed, kMarker, {seen.begin(), seen.begin() + 5}, {odom.begin(), odom.begin() + 5}),
               std::invalid_argument);
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.01 * i, 2.0);
  EXPECT_THROW(checkTiltAgainstOdometry(believed, kMarker, line, line), std::invalid_argument);
  std::vector<Eigen::Vector2d> bad = seen;
  bad[3].x() = std::nan("");
  EXPECT_THROW(checkTiltAgainstOdometry(believed, kMarker, bad, odom), std::invalid_argument);
  EXPECT_THROW(checkTiltAgainstOdometry(believed, kMarker, seen, odom, 0.0), std::invalid_argument);
}

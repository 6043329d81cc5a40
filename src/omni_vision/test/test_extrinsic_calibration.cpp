// Extrinsic calibration: poses recovered from synthetic floor points projected with
// cv::projectPoints, with and without distortion and pixel noise, and the failure cases.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/extrinsic_calibration.hpp"

namespace omni_vision {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSeedHeight = 1.83;
constexpr double kSeedTiltDeg = 45.47;

cv::Matx33d seedK() { return cv::Matx33d(343, 0, 160, 0, 343, 120, 0, 0, 1); }

cv::Matx33d rotZ(double a) {
  return cv::Matx33d(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
}

// A synthetic camera: R = Rz(yaw) * R_ideal(tilt) * Rz(roll), focal point at (x, y, height).
struct TruePose {
  double height = kSeedHeight;
  double tilt_deg = kSeedTiltDeg;
  double yaw_deg = 0.0;
  double roll_deg = 0.0;
  double x = 0.0;
  double y = 0.0;

  cv::Matx33d worldROptical() const {
    return rotZ(yaw_deg * kDeg) * idealWorldROptical(tilt_deg * kDeg) * rotZ(roll_deg * kDeg);
  }
};

std::vector<cv::Point2d> project(const TruePose& pose, const std::vector<cv::Point2d>& world,
                                 const cv::Matx33d& K, const std::vector<double>& D) {
  const cv::Matx33d R = pose.worldROptical().t();  // world -> optical
  const cv::Vec3d t = -(R * cv::Vec3d(pose.x, pose.y, pose.height));
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  std::vector<cv::Point3d> object;
  for (const auto& p : world) object.emplace_back(p.x, p.y, 0.0);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(object, rvec, t, K, D.empty() ? cv::Mat() : cv::Mat(D), pixels);
  return pixels;
}

// Floor points spread over the seed camera's image (it sees y from 0.9 to 3.9 m).
std::vector<cv::Point2d> grid(const std::vector<double>& xs, const std::vector<double>& ys) {
  std::vector<cv::Point2d> pts;
  for (double y : ys)
    for (double x : xs) pts.emplace_back(x, y);
  return pts;
}
std::vector<cv::Point2d> grid16() { return grid({-0.8, -0.27, 0.27, 0.8}, {1.0, 1.7, 2.5, 3.5}); }
std::vector<cv::Point2d> grid12() { return grid({-0.85, -0.3, 0.3, 0.85}, {0.95, 1.8, 3.7}); }

void expectInside(const std::vector<cv::Point2d>& pixels) {
  for (const auto& p : pixels) {
    EXPECT_GT(p.x, 0.0);
    EXPECT_LT(p.x, 320.0);
    EXPECT_GT(p.y, 0.0);
    EXPECT_LT(p.y, 240.0);
  }
}

void expectPose(const ExtrinsicEstimate& e, const TruePose& truth, double pos_tol, double angle_tol) {
  EXPECT_NEAR(e.camera_height, truth.height, pos_tol);
  EXPECT_NEAR(e.tilt_deg, truth.tilt_deg, angle_tol);
  EXPECT_NEAR(e.yaw_deg, truth.yaw_deg, angle_tol);
  EXPECT_NEAR(e.roll_deg, truth.roll_deg, angle_tol);
  EXPECT_NEAR(e.cameraX(), truth.x, pos_tol);
  EXPECT_NEAR(e.cameraY(), truth.y, pos_tol);
}

struct Case {
  const char* name;
  TruePose pose;
  std::vector<double> D;
};

std::vector<Case> exactCases() {
  TruePose skewed;
  skewed.yaw_deg = 2.0;
  skewed.roll_deg = 1.0;
  skewed.x = 0.05;
  return {{"seed", TruePose{}, {}},
          {"seed, k1 = -0.1", TruePose{}, {-0.1, 0, 0, 0, 0}},
          {"yaw 2, roll 1, x 0.05", skewed, {}},
          {"yaw 2, roll 1, x 0.05, k1 = -0.1", skewed, {-0.1, 0, 0, 0, 0}}};
}

TEST(ExtrinsicCalibration, RecoversExactPoses) {
  for (const auto& c : exactCases()) {
    SCOPED_TRACE(c.name);
    const auto world = grid16();
    const auto pixels = project(c.pose, world, seedK(), c.D);
    expectInside(pixels);
    const ExtrinsicEstimate e = estimateExtrinsics(world, pixels, seedK(), c.D);
    expectPose(e, c.pose, 1e-6, 1e-6);
    EXPECT_LT(e.reprojection_rms_px, 1e-6);
    EXPECT_EQ(e.num_points, world.size());
    std::printf("[ exact    ] %-34s height err %.2e m, tilt err %.2e deg, yaw %.6f, roll %.6f deg, "
                "x %.6f m, residual %.4f deg, rms %.1e px\n",
                c.name, e.camera_height - c.pose.height, e.tilt_deg - c.pose.tilt_deg, e.yaw_deg,
                e.roll_deg, e.cameraX(), e.residual_rotation_deg, e.reprojection_rms_px);
  }
}

TEST(ExtrinsicCalibration, FourPointsAreEnough) {
  const std::vector<cv::Point2d> world = {{-0.6, 1.2}, {0.6, 1.2}, {0.6, 3.0}, {-0.5, 2.7}};
  TruePose pose;
  pose.yaw_deg = -3.0;
  pose.roll_deg = 2.0;
  pose.y = -0.04;
  const auto pixels = project(pose, world, seedK(), {});
  expectPose(estimateExtrinsics(world, pixels, seedK()), pose, 1e-6, 1e-6);
}

// With 0.3 px of noise on 12 points the estimate scatters (about 3 mm in height, 0.06 deg in
// tilt, one sigma, for this layout): the bounds hold for the RMS error over many draws, and every
// single draw stays within a few sigma.
TEST(ExtrinsicCalibration, NoisyPixelsOnTwelvePoints) {
  for (const auto& c : exactCases()) {
    SCOPED_TRACE(c.name);
    const auto world = grid12();
    const auto clean = project(c.pose, world, seedK(), c.D);
    expectInside(clean);
    cv::RNG rng(20240601);
    double worst_height = 0.0, worst_tilt = 0.0, sum_height = 0.0, sum_tilt = 0.0;
    double sum_yaw = 0.0, sum_roll = 0.0;
    const int trials = 200;
    for (int trial = 0; trial < trials; ++trial) {
      auto pixels = clean;
      for (auto& p : pixels) {
        p.x += rng.gaussian(0.3);
        p.y += rng.gaussian(0.3);
      }
      const ExtrinsicEstimate e = estimateExtrinsics(world, pixels, seedK(), c.D);
      const double dh = e.camera_height - c.pose.height, dt = e.tilt_deg - c.pose.tilt_deg;
      EXPECT_LT(std::abs(dh), 0.015);
      EXPECT_LT(std::abs(dt), 0.4);
      EXPECT_LT(e.reprojection_rms_px, 1.0);
      worst_height = std::max(worst_height, std::abs(dh));
      worst_tilt = std::max(worst_tilt, std::abs(dt));
      sum_height += dh * dh;
      sum_tilt += dt * dt;
      sum_yaw += std::pow(e.yaw_deg - c.pose.yaw_deg, 2);
      sum_roll += std::pow(e.roll_deg - c.pose.roll_deg, 2);
    }
    const double rms_height = std::sqrt(sum_height / trials), rms_tilt = std::sqrt(sum_tilt / trials);
    EXPECT_LT(rms_height, 0.005);
    EXPECT_LT(rms_tilt, 0.2);
    std::printf("[ 0.3 px   ] %-34s %d draws: height RMS %.2f mm (worst %.2f), tilt RMS %.3f deg "
                "(worst %.3f), yaw RMS %.3f deg, roll RMS %.3f deg\n",
                c.name, trials, rms_height * 1e3, worst_height * 1e3, rms_tilt, worst_tilt,
                std::sqrt(sum_yaw / trials), std::sqrt(sum_roll / trials));
  }
}

// The decomposition agrees with the stack's own camera model for the ideal camera.
TEST(ExtrinsicCalibration, IdealRotationMatchesCameraModel) {
  for (double tilt_deg : {0.0, 20.0, 45.47, 70.0}) {
    const Eigen::Isometry3d model = worldFromOptical(1.5, tilt_deg * kDeg);
    const cv::Matx33d mine = idealWorldROptical(tilt_deg * kDeg);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(mine(r, c), model.linear()(r, c), 1e-12);
    EXPECT_NEAR(model.translation().z(), 1.5, 1e-12);
  }
}

TEST(ExtrinsicCalibration, LooksStraightDown) {
  TruePose pose;
  pose.tilt_deg = 0.0;
  pose.height = 2.5;
  const auto world = grid({-0.6, 0.0, 0.6}, {-0.4, 0.0, 0.5});
  const auto pixels = project(pose, world, seedK(), {});
  const ExtrinsicEstimate e = estimateExtrinsics(world, pixels, seedK());
  EXPECT_NEAR(e.camera_height, 2.5, 1e-6);
  EXPECT_NEAR(e.tilt_deg, 0.0, 1e-4);
  EXPECT_NEAR(e.residual_rotation_deg, 0.0, 1e-4);
}

TEST(ExtrinsicCalibration, ResidualRotationOfTheIdealCameraIsZero) {
  const auto world = grid16();
  const auto e = estimateExtrinsics(world, project(TruePose{}, world, seedK(), {}), seedK());
  EXPECT_NEAR(e.residual_rotation_deg, 0.0, 1e-6);
  TruePose yawed;
  yawed.yaw_deg = 2.0;
  const auto y = estimateExtrinsics(world, project(yawed, world, seedK(), {}), seedK());
  EXPECT_GT(y.residual_rotation_deg, 1.0);
}

void expectInvalid(const std::vector<cv::Point2d>& world, const std::vector<cv::Point2d>& pixels,
                   const std::string& expected, const cv::Matx33d& K = seedK(),
                   const std::vector<double>& D = {}) {
  try {
    estimateExtrinsics(world, pixels, K, D);
    ADD_FAILURE() << "no exception; expected one mentioning '" << expected << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(ExtrinsicCalibration, RejectsBadInput) {
  const auto world = grid16();
  const auto pixels = project(TruePose{}, world, seedK(), {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  std::vector<cv::Point2d> w3(world.begin(), world.begin() + 3), p3(pixels.begin(), pixels.begin() + 3);
  expectInvalid(w3, p3, "at least 4");
  expectInvalid(world, std::vector<cv::Point2d>(pixels.begin(), pixels.end() - 1), "16 world points but 15 pixels");

  auto wn = world;
  wn[3].x = nan;
  expectInvalid(wn, pixels, "world point 3 is not finite");
  auto pn = pixels;
  pn[5].y = inf;
  expectInvalid(world, pn, "pixel 5 is not finite");

  // Collinear: every point on one line.
  const std::vector<cv::Point2d> line = {{0, 1.0}, {0, 1.5}, {0, 2.0}, {0, 2.5}, {0, 3.0}};
  expectInvalid(line, project(TruePose{}, line, seedK(), {}), "degenerate");
  // All but one on a line: still no homography.
  const std::vector<cv::Point2d> almost = {{-0.5, 1.5}, {0, 1.5}, {0.5, 1.5}, {0.3, 1.5}, {0, 2.5}};
  expectInvalid(almost, project(TruePose{}, almost, seedK(), {}), "degenerate");
  // Four points, three of them collinear.
  const std::vector<cv::Point2d> three = {{-0.5, 1.5}, {0, 1.5}, {0.5, 1.5}, {0, 2.5}};
  expectInvalid(three, project(TruePose{}, three, seedK(), {}), "degenerate");
  // A repeated point.
  auto dup = world;
  auto dup_px = pixels;
  dup[7] = dup[2];
  dup_px[7] = dup_px[2];
  expectInvalid(dup, dup_px, "world points 2 and 7 coincide");
  // Every pixel the same.
  expectInvalid(world, std::vector<cv::Point2d>(world.size(), {100, 100}), "all pixels are the same point");

  // Intrinsics.
  cv::Matx33d K0 = seedK();
  K0(0, 0) = 0.0;
  expectInvalid(world, pixels, "fx = 0", K0);
  cv::Matx33d Knan = seedK();
  Knan(0, 2) = nan;
  expectInvalid(world, pixels, "non-finite", Knan);
  expectInvalid(world, pixels, "distortion has 3 coefficients", seedK(), {0.1, 0.0, 0.0});
  expectInvalid(world, pixels, "non-finite coefficient", seedK(), {nan, 0, 0, 0, 0});
}

// World x measured to the left instead of the right: only a camera under the floor would fit.
TEST(ExtrinsicCalibration, RejectsMirroredWorld) {
  const auto world = grid16();
  const auto pixels = project(TruePose{}, world, seedK(), {});
  auto mirrored = world;
  for (auto& p : mirrored) p.x = -p.x;
  expectInvalid(mirrored, pixels, "mirrored");
  auto flipped = world;  // y measured towards the camera
  for (auto& p : flipped) p.y = -p.y;
  expectInvalid(flipped, pixels, "mirrored");
}

TEST(ExtrinsicCalibration, YamlHasTheKeysTheStackReads) {
  TruePose pose;
  pose.yaw_deg = 2.0;
  pose.roll_deg = 1.0;
  pose.x = 0.05;
  const auto world = grid16();
  const ExtrinsicEstimate e = estimateExtrinsics(world, project(pose, world, seedK(), {}), seedK());
  const std::string path = testing::TempDir() + "omni_vision_extrinsics_test.yaml";
  writeExtrinsicsYaml(path, e, "test line one\ntest line two");
  cv::FileStorage fs = openYaml(path);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_NEAR(static_cast<double>(fs["camera_height"]), pose.height, 1e-8);
  EXPECT_NEAR(static_cast<double>(fs["camera_tilt_deg"]), pose.tilt_deg, 1e-8);
  EXPECT_NEAR(static_cast<double>(fs["camera_yaw_deg"]), 2.0, 1e-8);
  EXPECT_NEAR(static_cast<double>(fs["camera_roll_deg"]), 1.0, 1e-8);
  EXPECT_NEAR(static_cast<double>(fs["camera_x"]), 0.05, 1e-8);
  EXPECT_NEAR(static_cast<double>(fs["camera_y"]), 0.0, 1e-8);
  EXPECT_FALSE(fs["reprojection_rms_px"].empty());
  fs.release();
  std::remove(path.c_str());
  const std::string text = extrinsicsYaml(e, "a comment");
  EXPECT_EQ(text.rfind("# a comment\n", 0), 0u);
  EXPECT_EQ(text.find("%YAML"), std::string::npos);  // rosparam (PyYAML) rejects OpenCV's header
  EXPECT_THROW(writeExtrinsicsYaml("/nonexistent_dir/x.yaml", e), std::runtime_error);
  EXPECT_NE(describeExtrinsics(e).find("1.8300 m"), std::string::npos);
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return path;
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

TEST(ExtrinsicCalibration, ReadsPointsFile) {
  const std::string path = writeTemp("omni_vision_points_ok.yaml",
                                     "# tape marks\n"
                                     "points:\n"
                                     "  - {world: [0.0, 1.2], pixel: [160.5, 200]}\n"
                                     "  - {world: [-0.5, 2, 0], pixel: [100, 120.25]}\n"
                                     "  - world: [0.5, 2.5]\n"
                                     "    pixel: [250, 90]\n");
  const auto pts = readFloorPoints(path);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_DOUBLE_EQ(pts[0].world.y, 1.2);
  EXPECT_DOUBLE_EQ(pts[0].pixel.x, 160.5);
  EXPECT_DOUBLE_EQ(pts[1].world.x, -0.5);
  EXPECT_DOUBLE_EQ(pts[1].pixel.y, 120.25);
  EXPECT_DOUBLE_EQ(pts[2].pixel.x, 250.0);
  std::remove(path.c_str());
}

void expectPointsError(const std::string& text, const std::string& expected) {
  const std::string path = writeTemp("omni_vision_points_bad.yaml", text);
  try {
    readFloorPoints(path);
    ADD_FAILURE() << "no exception for:\n" << text;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(ExtrinsicCalibration, RejectsBadPointsFile) {
  EXPECT_THROW(readFloorPoints("/nonexistent_dir/points.yaml"), std::runtime_error);
  expectPointsError("pts: []\n", "no list 'points'");
  expectPointsError("points:\n  - {world: [0, 1], pixel: [1]}\n", "points[0] pixel has 1 values");
  expectPointsError("points:\n  - {world: [0, 1, 0.2], pixel: [1, 2]}\n", "z = 0.2");
  expectPointsError("points:\n  - {world: [0, 1], pixel: [1, 2]}\n  - {pixel: [1, 2]}\n",
                    "points[1] world is missing");
  expectPointsError("points:\n  - {world: [0, abc], pixel: [1, 2]}\n", "not a number");
}

}  // namespace
}  // namespace omni_vision

// The colour calibration on synthetic frames: colours the default ranges miss are fitted and
// then detected in every fresh frame, exact and noisy, among distractors; an ambiguous scene,
// a scene with no pair and a robot that moves are refused with the reason.
#include <gtest/gtest.h>

#include "colour_scene.hpp"
#include "omni_vision/colour_calibration.hpp"

using namespace omni_vision;
using namespace colour_scene;

namespace {

const Eigen::Vector3d kCyan(0.0, 0.7, 1.0), kLime(0.45, 0.9, 0.0);  // hues 198 and 90: outside the defaults

struct Scene {
  std::vector<Ball> balls;
  double noise = 0.0;
  double light = 1.0;
};

ColourCalibration calibrate(const Scene& scene, int frames = 20) {
  const CameraModel cam = seedCamera();
  ColourCalibration c(cam, layout(), MarkerHues{}, TrackerConfig{});
  for (int i = 0; i < frames; ++i) c.addFrame(frame(cam, scene.balls, scene.noise, i + 1, scene.light));
  return c;
}

void checkOn(ColourCalibration& c, const Scene& scene, int frames = 100) {
  const CameraModel cam = seedCamera();
  for (int i = 0; i < frames; ++i) c.check(frame(cam, scene.balls, scene.noise, 1000 + i, scene.light));
}

}  // namespace

TEST(ColourCalibration, ShiftedColoursAreFittedAndThenDetected) {
  Scene scene{robot(0.25, 2.1, 2.0, kCyan, kLime), 0.0, 0.7};
  ColourCalibration c = calibrate(scene);
  const ColourFit& fit = c.fit();
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_EQ(fit.frames_with_pair, 20u);
  EXPECT_TRUE(fit.config.blue.contains(198.0, 250, 150));
  EXPECT_TRUE(fit.config.green.contains(90.0, 250, 150));
  EXPECT_FALSE(fit.config.blue.contains(228.0, 250, 150));  // the URDF's blue is another colour now
  EXPECT_NEAR(fit.spacing, 0.12, 0.003);
  const cv::Point2d centre = seedCamera().worldToPixel(scene.balls[0].centre);
  EXPECT_LT(cv::norm(fit.centre_px - centre), 0.6);
  checkOn(c, scene);
  EXPECT_EQ(c.checked().frames, 100u);
  EXPECT_EQ(c.checked().detected, 100u);
  EXPECT_EQ(c.checked().wrong, 0u);
  EXPECT_EQ(c.checked().base_detected, 0u);  // the defaults see neither ball
  EXPECT_GT(c.checked().rateLowerBound(), 0.96);
  EXPECT_TRUE(c.passed());
  EXPECT_EQ(c.confidence().rfind("sure", 0), 0u) << c.confidence();
  EXPECT_NE(c.describeFit().find("fitted ranges"), std::string::npos);
  EXPECT_NE(c.describeCheck().find("detected in 100 (100.0 %"), std::string::npos) << c.describeCheck();
}

TEST(ColourCalibration, NoisyDimFramesAmongDistractors) {
  // Noise 3, light 0.6; on the floor: a ball of each marker colour, two of nearby hues, and a
  // ball of the centre's colour twice its size.
  Scene scene{robot(-0.3, 1.6, -0.7, kCyan, kLime), 3.0, 0.6};
  scene.balls.push_back({Eigen::Vector3d(0.4, 2.5, 0.02), kCyan});
  scene.balls.push_back({Eigen::Vector3d(0.1, 2.9, 0.02), kLime});
  scene.balls.push_back({Eigen::Vector3d(0.5, 1.4, 0.02), Eigen::Vector3d(0.0, 1.0, 0.75)});   // hue 165
  scene.balls.push_back({Eigen::Vector3d(-0.5, 2.6, 0.02), Eigen::Vector3d(0.9, 0.95, 0.0)});  // hue 63
  scene.balls.push_back({Eigen::Vector3d(0.6, 3.0, 0.04), kCyan, 0.04});
  ColourCalibration c = calibrate(scene, 30);
  const ColourFit& fit = c.fit();
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_EQ(fit.ball_like, 6);
  EXPECT_EQ(fit.other_balls, 4);  // the big one is no marker ball
  // Kept half-way to the nearby hues (as measured: in dim noisy frames a hue is off by a degree).
  EXPECT_GE(fit.config.blue.hue_min, (198.0 + 165.0) / 2 - 1.5);
  EXPECT_LE(fit.config.green.hue_min, 90.0);
  EXPECT_GE(fit.config.green.hue_min, (90.0 + 63.0) / 2 - 1.5);
  checkOn(c, scene);
  EXPECT_GE(c.checked().rate(), 0.99) << c.describeCheck();
  EXPECT_EQ(c.checked().wrong, 0u);
  EXPECT_TRUE(c.passed());
}

TEST(ColourCalibration, AnAmbiguousSceneIsRefused) {
  Scene scene{robot(-0.4, 2.0, 0.0, kCyan, kLime), 2.0};
  for (const Ball& b : robot(0.3, 1.5, 1.2, kCyan, kLime)) scene.balls.push_back(b);
  ColourCalibration c = calibrate(scene);
  const ColourFit& fit = c.fit();
  EXPECT_FALSE(fit.ok);
  EXPECT_EQ(fit.reason.rfind("two candidate pairs at the balls' spacing", 0), 0u) << fit.reason;
  EXPECT_NE(fit.reason.find("(in 20 of 20 frames)"), std::string::npos) << fit.reason;
  EXPECT_EQ(c.confidence().rfind("refused: two candidate pairs", 0), 0u);
  EXPECT_THROW(c.check(frame(seedCamera(), scene.balls)), std::logic_error);
}

TEST(ColourCalibration, NoPairAtTheSpacingIsRefused) {
  // The balls 0.2 m apart (a wrong URDF, or two loose balls).
  Scene scene{{{Eigen::Vector3d(0.0, 2.0, 0.2), kCyan}, {Eigen::Vector3d(0.2, 2.0, 0.2), kLime}}, 2.0};
  ColourCalibration c = calibrate(scene);
  EXPECT_FALSE(c.fit().ok);
  EXPECT_EQ(c.fit().reason.rfind("no pair at the right spacing", 0), 0u) << c.fit().reason;
  // Nothing in view.
  ColourCalibration empty = calibrate(Scene{{}, 2.0});
  EXPECT_EQ(empty.fit().reason.rfind("no saturated round blob", 0), 0u) << empty.fit().reason;
}

TEST(ColourCalibration, ARobotThatMovesIsRefused) {
  const CameraModel cam = seedCamera();
  ColourCalibration c(cam, layout(), MarkerHues{}, TrackerConfig{});
  for (int i = 0; i < 20; ++i) c.addFrame(frame(cam, robot(0.01 * i, 2.0, 0.0, kCyan, kLime)));
  EXPECT_FALSE(c.fit().ok);
  EXPECT_NE(c.fit().reason.find("the robot must stand still"), std::string::npos) << c.fit().reason;
  // Before any frame.
  ColourCalibration none(cam, layout(), MarkerHues{}, TrackerConfig{});
  EXPECT_FALSE(none.fit().ok);
  EXPECT_FALSE(none.passed());
  TrackerConfig bad;
  bad.pair_tolerance = 0.5;
  EXPECT_THROW(ColourCalibration(cam, layout(), MarkerHues{}, bad), std::invalid_argument);
}

TEST(ColourCalibration, TheWilsonBound) {
  ColourCheck c;
  EXPECT_DOUBLE_EQ(c.rateLowerBound(), 0.0);
  c.frames = 100;
  c.detected = 100;
  EXPECT_NEAR(c.rateLowerBound(), 0.963, 0.001);
  c.detected = 50;
  EXPECT_NEAR(c.rateLowerBound(), 0.4038, 0.0005);
}

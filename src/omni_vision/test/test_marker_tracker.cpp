#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "omni_vision/marker_tracker.hpp"

using namespace omni_vision;

namespace {
const double kTilt = 45.47 * M_PI / 180.0;

CameraModel seedCamera(int scale = 1) {
  CameraIntrinsics in;
  in.width = 320 * scale;
  in.height = 240 * scale;
  in.K = cv::Matx33d(343.0 * scale, 0, 160.0 * scale, 0, 343.0 * scale, 120.0 * scale, 0, 0, 1);
  return CameraModel(in, worldFromOptical(1.83, kTilt));
}

// A quick synthetic frame: grey floor, the balls as anti-aliased discs of the marker
// colours (the accuracy tests use the simulated camera; these check the logic).
void drawBall(cv::Mat& img, const CameraModel& cam, const Eigen::Vector3d& w, const cv::Scalar& bgr,
              double radius = 0.02) {
  const cv::Point2d c = cam.worldToPixel(w);
  const double r = cam.sphereRadiusPx(w, radius);
  const int shift = 4;
  cv::circle(img, cv::Point(std::lround(c.x * 16), std::lround(c.y * 16)), std::lround(r * 16), bgr, cv::FILLED,
             cv::LINE_AA, shift);
}

const cv::Scalar kBlue(255, 51, 0), kGreen(25, 204, 0);

cv::Mat frame(const CameraModel& cam, double x, double y, double yaw, bool heading = true) {
  cv::Mat img(cam.intrinsics().height, cam.intrinsics().width, CV_8UC3, cv::Scalar(120, 125, 130));
  drawBall(img, cam, {x, y, 0.20}, kBlue);
  if (heading) drawBall(img, cam, {x + 0.12 * std::cos(yaw), y + 0.12 * std::sin(yaw), 0.20}, kGreen);
  return img;
}
}  // namespace

TEST(Hsv, ConversionAndWrapAround) {
  double h, s, v;
  bgrToHsv(255, 51, 0, h, s, v);
  EXPECT_NEAR(h, 228.0, 0.1);
  EXPECT_NEAR(s, 255.0, 1e-9);
  EXPECT_NEAR(v, 255.0, 1e-9);
  const HsvRange red{340.0, 20.0, 50, 255, 50, 255};  // wraps through 0
  EXPECT_TRUE(red.contains(350.0, 200, 200));
  EXPECT_TRUE(red.contains(10.0, 200, 200));
  EXPECT_FALSE(red.contains(180.0, 200, 200));
  EXPECT_FALSE(red.contains(350.0, 20, 200));
}

TEST(TrackerConfig, ValidationNamesTheParameter) {
  TrackerConfig c;
  EXPECT_EQ(validate(c), "");
  c.blue.hue_max = 400;
  EXPECT_NE(validate(c).find("blue_hue_max"), std::string::npos);
  c = TrackerConfig{};
  c.green.sat_min = 300;
  EXPECT_NE(validate(c).find("green_sat_min"), std::string::npos);
  c = TrackerConfig{};
  c.pair_tolerance = 0;
  EXPECT_NE(validate(c).find("pair_tolerance"), std::string::npos);
  for (double margin : {-1.0, 91.0, std::nan("")}) {
    c = TrackerConfig{};
    c.neighbour_hue_margin = margin;
    EXPECT_NE(validate(c).find("neighbour_hue_margin"), std::string::npos) << margin;
  }
}

TEST(MarkerTracker, FindsThePoseAcrossTheWorkspace) {
  for (int scale : {1, 2}) {
    const CameraModel cam = seedCamera(scale);
    MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
    for (double x : {-0.6, 0.0, 0.6})
      for (double y : {1.1, 2.0, 2.9})
        for (double yaw : {0.0, 1.0, -2.5}) {
          tracker.reset();
          const Detection d = tracker.process(frame(cam, x, y, yaw));
          ASSERT_TRUE(d.valid) << d.reason << " at " << x << " " << y << " scale " << scale;
          // Drawn discs, not shaded spheres: a few millimetres is what this checks.
          EXPECT_NEAR(d.x, x, 0.006);
          EXPECT_NEAR(d.y, y, 0.006);
          EXPECT_NEAR(std::remainder(d.yaw - yaw, 2 * M_PI), 0.0, 0.06);
          EXPECT_GT(d.covariance(0, 0), 0.0);
          EXPECT_GT(d.covariance(2, 2), 0.0);
        }
  }
}

TEST(MarkerTracker, UsesTheRegionOfInterestThenFallsBack) {
  const CameraModel cam = seedCamera(2);
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  EXPECT_FALSE(tracker.process(frame(cam, 0.0, 2.0, 0.3)).used_roi);
  const Detection near = tracker.process(frame(cam, 0.01, 2.01, 0.32));
  EXPECT_TRUE(near.valid);
  EXPECT_TRUE(near.used_roi);
  // A jump far away: the ROI misses, the full frame finds it.
  const Detection far = tracker.process(frame(cam, -0.5, 1.3, 0.3));
  EXPECT_TRUE(far.valid);
  EXPECT_FALSE(far.used_roi);
  EXPECT_NEAR(far.x, -0.5, 0.006);
}

TEST(MarkerTracker, SaysNothingWhenUnsure) {
  const CameraModel cam = seedCamera();
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  // No robot.
  cv::Mat empty(240, 320, CV_8UC3, cv::Scalar(120, 125, 130));
  EXPECT_FALSE(tracker.process(empty).valid);
  // Only the blue ball.
  EXPECT_FALSE(tracker.process(frame(cam, 0.0, 2.0, 0.0, false)).valid);
  // Two robots: two pairs fit.
  cv::Mat two = frame(cam, -0.4, 2.0, 0.0);
  drawBall(two, cam, {0.4, 2.0, 0.2}, kBlue);
  drawBall(two, cam, {0.52, 2.0, 0.2}, kGreen);
  const Detection ambiguous = tracker.process(two);
  EXPECT_FALSE(ambiguous.valid);
  EXPECT_NE(ambiguous.reason.find("ambiguous"), std::string::npos);
  // The green ball half hidden (a grey box over its lower half): too small for where it is.
  tracker.reset();
  cv::Mat hidden = frame(cam, 0.0, 2.0, 0.0);
  const cv::Point2d g = cam.worldToPixel({0.12, 2.0, 0.2});
  const double r = cam.sphereRadiusPx({0.12, 2.0, 0.2}, 0.02);
  cv::rectangle(hidden, cv::Point(int(g.x - 2 * r), int(g.y - 0.5 * r)), cv::Point(int(g.x + 2 * r), int(g.y + 2 * r)),
                cv::Scalar(120, 125, 130), cv::FILLED);
  EXPECT_FALSE(tracker.process(hidden).valid);
  // A wrong image size.
  EXPECT_FALSE(tracker.process(cv::Mat(100, 100, CV_8UC3, cv::Scalar(0, 0, 0))).valid);
}

TEST(MarkerTracker, ABallBesideAnObjectOfItsColourIsNotMeasured) {
  // The seed camera at 2x: a ball's radius is about 6 px, and a degree of heading a fifth of
  // a pixel across the 0.12 m between the balls. A face of the ball's colour a few pixels
  // beside its edge (a box behind it, seen past it) leaves its edge unmeasured on that side.
  const CameraModel cam = seedCamera(2);
  const Eigen::Vector3d blue{0.16, 1.98, 0.2}, green{0.28, 1.98, 0.2};
  const cv::Mat clean = frame(cam, blue.x(), blue.y(), 0.0);
  // A face of `colour` `gap` px beside the ball at `ball`, on the side away from the other ball.
  auto beside = [&](const Eigen::Vector3d& ball, double side, double gap, const cv::Scalar& colour) {
    cv::Mat img = clean.clone();
    const cv::Point2d c = cam.worldToPixel(ball);
    const double r = cam.sphereRadiusPx(ball, 0.02);
    const int near = static_cast<int>(std::lround(c.x + side * (r + gap)));
    const int far = static_cast<int>(std::lround(c.x + side * (r + gap + 8 * r)));
    cv::rectangle(img, cv::Point(std::min(near, far), int(c.y - 4 * r)), cv::Point(std::max(near, far), int(c.y + 4 * r)),
                  colour, cv::FILLED);
    return img;
  };
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  const Detection reference = tracker.process(clean);
  ASSERT_TRUE(reference.valid) << reference.reason;
  for (double gap : {1.0, 2.0, 3.0}) {
    tracker.reset();
    const Detection d = tracker.process(beside(green, 1.0, gap, kGreen));
    EXPECT_FALSE(d.valid) << "green face " << gap << " px from the heading ball";
    EXPECT_EQ(d.reason, "no green ball");
    tracker.reset();
    const Detection b = tracker.process(beside(blue, -1.0, gap, kBlue));
    EXPECT_FALSE(b.valid) << "blue face " << gap << " px from the centre ball";
    EXPECT_EQ(b.reason, "no blue ball");
  }
  // Far enough for the edge to be read against the floor: measured as without the face.
  for (double gap : {7.0, 10.0}) {
    tracker.reset();
    const Detection d = tracker.process(beside(green, 1.0, gap, kGreen));
    ASSERT_TRUE(d.valid) << d.reason << " green face " << gap << " px away";
    EXPECT_NEAR(d.yaw, reference.yaw, 1e-3);
    EXPECT_NEAR(d.x, reference.x, 1e-4);
  }
  // A face of another colour beside the ball changes nothing either.
  tracker.reset();
  const Detection other = tracker.process(beside(green, 1.0, 1.0, cv::Scalar(60, 60, 160)));
  ASSERT_TRUE(other.valid) << other.reason;
  // A violet face (hue 266 deg, outside the blue range 205-250) beside the centre ball: its
  // edge blends into blue. Measured by default; refused with a hue margin of 30 deg.
  const cv::Scalar violet(224, 36, 117);
  TrackerConfig margin;
  margin.neighbour_hue_margin = 30.0;
  MarkerTracker strict(cam, MarkerLayout{}, margin);
  for (double gap : {0.0, 1.0, 2.0}) {
    strict.reset();
    const Detection d = strict.process(beside(blue, -1.0, gap, violet));
    EXPECT_FALSE(d.valid) << "violet face " << gap << " px from the centre ball";
  }
  strict.reset();
  EXPECT_TRUE(strict.process(beside(blue, -1.0, 8.0, violet)).valid);
  tracker.reset();
  EXPECT_TRUE(tracker.process(beside(blue, -1.0, 2.0, violet)).valid);
  // While tracking, the heading ball beside a face of its colour gives the position alone.
  tracker.reset();
  ASSERT_TRUE(tracker.process(clean).valid);
  const Detection held = tracker.process(beside(green, 1.0, 2.0, kGreen));
  EXPECT_FALSE(held.valid);
  EXPECT_TRUE(held.position_only);
}

TEST(MarkerTracker, TheCentreBallAloneGivesThePositionWhileTheHeadingBallIsHidden) {
  const CameraModel cam = seedCamera();
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  const Detection first = tracker.process(frame(cam, 0.16, 1.98, 0.0));
  ASSERT_TRUE(first.valid) << first.reason;
  // A green box standing behind the heading ball: in the image the ball is drawn over the
  // box's face, and their blobs are one, not ball-shaped.
  auto merged = [&](double x) {
    cv::Mat img(240, 320, CV_8UC3, cv::Scalar(120, 125, 130));
    const cv::Point2d g = cam.worldToPixel({x + 0.12, 1.98, 0.2});
    const double r = cam.sphereRadiusPx({x + 0.12, 1.98, 0.2}, 0.02);
    cv::rectangle(img, cv::Point(int(g.x - 2 * r), int(g.y - 8 * r)), cv::Point(int(g.x + 6 * r), int(g.y)), kGreen,
                  cv::FILLED);
    drawBall(img, cam, {x, 1.98, 0.20}, kBlue);
    drawBall(img, cam, {x + 0.12, 1.98, 0.20}, kGreen);
    return img;
  };
  const Detection d = tracker.process(merged(0.165));
  EXPECT_FALSE(d.valid);
  ASSERT_TRUE(d.position_only) << d.reason;
  EXPECT_NEAR(d.x, 0.165, 0.006);
  EXPECT_NEAR(d.y, 1.98, 0.006);
  EXPECT_DOUBLE_EQ(d.yaw, first.yaw);
  EXPECT_GT(d.covariance(0, 0), 0.0);
  EXPECT_EQ(d.covariance(2, 2), 0.0);
  // Not for ever: the region of interest follows the centre ball for a bounded run of frames.
  for (int i = 1; i < MarkerTracker::kMaxPositionOnlyFrames; ++i)
    ASSERT_TRUE(tracker.process(merged(0.165)).position_only) << i;
  EXPECT_FALSE(tracker.process(merged(0.165)).position_only);
  // Never from a cold start: a blue ball alone is not a robot.
  tracker.reset();
  EXPECT_FALSE(tracker.process(merged(0.165)).position_only);
  // The heading ball back in the clear: the whole pose again.
  ASSERT_TRUE(tracker.process(frame(cam, 0.16, 1.98, 0.0)).valid);
  ASSERT_TRUE(tracker.process(merged(0.165)).position_only);
  const Detection back = tracker.process(frame(cam, 0.17, 1.98, 0.0));
  EXPECT_TRUE(back.valid);
  EXPECT_FALSE(back.position_only);
  // The centre ball off base_link's axis would need the heading: no position-only pose then.
  MarkerLayout off;
  off.centre = {0.02, 0.0, 0.20};
  off.heading = {0.14, 0.0, 0.20};
  MarkerTracker shifted(cam, off, TrackerConfig{});
  ASSERT_TRUE(shifted.process(frame(cam, 0.16, 1.98, 0.0)).valid);
  EXPECT_FALSE(shifted.process(merged(0.165)).position_only);
}

TEST(MarkerTracker, RejectsDistractorsOfNearbyColourOrWrongSize) {
  const CameraModel cam = seedCamera(2);
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  cv::Mat img = frame(cam, 0.2, 2.2, 0.7);
  // Cyan and yellow-green balls (outside the hue ranges), and a blue ball twice the size.
  drawBall(img, cam, {-0.5, 1.5, 0.02}, cv::Scalar(230, 200, 0));
  drawBall(img, cam, {-0.38, 1.5, 0.02}, cv::Scalar(0, 220, 160));
  drawBall(img, cam, {0.5, 1.3, 0.04}, kBlue, 0.04);
  drawBall(img, cam, {0.62, 1.3, 0.02}, kGreen);
  const Detection d = tracker.process(img);
  ASSERT_TRUE(d.valid) << d.reason;
  EXPECT_NEAR(d.x, 0.2, 0.006);
  EXPECT_NEAR(d.y, 2.2, 0.006);
}

TEST(MarkerTracker, LayoutAndViewAreChecked) {
  MarkerLayout same;
  same.heading = same.centre;
  EXPECT_THROW(MarkerTracker(seedCamera(), same, TrackerConfig{}), std::invalid_argument);
  TrackerConfig bad;
  bad.min_fill = 2.0;
  EXPECT_THROW(MarkerTracker(seedCamera(), MarkerLayout{}, bad), std::invalid_argument);
}

TEST(TrackerConfig, PairToleranceIsBelowTheBallSpacing) {
  const MarkerLayout layout;  // 0.12 m apart, as in the URDF
  EXPECT_NEAR(markerSpacing(layout), 0.12, 1e-12);
  TrackerConfig c;
  EXPECT_EQ(validate(c, layout), "");
  c.pair_tolerance = 0.119;
  EXPECT_EQ(validate(c, layout), "");
  c.pair_tolerance = 0.12;
  const std::string e = validate(c, layout);
  EXPECT_NE(e.find("parameter 'pair_tolerance' is 0.12; allowed: > 0 and < the balls' spacing 0.12 m"),
            std::string::npos)
      << e;
  c.pair_tolerance = INFINITY;
  EXPECT_NE(validate(c, layout).find("pair_tolerance"), std::string::npos);
  // The tracker refuses it at construction and on a live change, keeping its config.
  c.pair_tolerance = 0.2;
  EXPECT_THROW(MarkerTracker(seedCamera(), layout, c), std::invalid_argument);
  MarkerTracker tracker(seedCamera(), layout, TrackerConfig{});
  EXPECT_THROW(tracker.setConfig(c), std::invalid_argument);
  EXPECT_EQ(tracker.config().pair_tolerance, TrackerConfig{}.pair_tolerance);
  // A smaller spacing tightens the bound.
  MarkerLayout close;
  close.heading.x() = 0.02;
  c.pair_tolerance = 0.025;
  EXPECT_NE(validate(c, close).find("pair_tolerance"), std::string::npos);
}

TEST(TrackerConfig, NonFiniteValuesAreRefused) {
  TrackerConfig c;
  c.centroid_sigma = INFINITY;  // would make every covariance infinite
  EXPECT_NE(validate(c).find("centroid_sigma"), std::string::npos);
  c = TrackerConfig{};
  c.size_tolerance = INFINITY;
  EXPECT_NE(validate(c).find("size_tolerance"), std::string::npos);
}

TEST(MarkerTracker, NeverReportsANonFinitePose) {
  Detection d;
  d.x = 0.1;
  d.y = 2.0;
  EXPECT_EQ(checkFinite(d), "");
  d.yaw = NAN;
  EXPECT_EQ(checkFinite(d), "non-finite pose");
  d.yaw = 0.0;
  d.covariance(2, 2) = INFINITY;
  EXPECT_EQ(checkFinite(d), "non-finite covariance");
  d.covariance(2, 2) = 0.0;
  d.covariance(0, 1) = NAN;
  EXPECT_EQ(checkFinite(d), "non-finite covariance");
  // Every pose the tracker reports passes it.
  const CameraModel cam = seedCamera();
  MarkerTracker tracker(cam, MarkerLayout{}, TrackerConfig{});
  const Detection found = tracker.process(frame(cam, 0.1, 2.0, 0.3));
  ASSERT_TRUE(found.valid) << found.reason;
  EXPECT_EQ(checkFinite(found), "");
}

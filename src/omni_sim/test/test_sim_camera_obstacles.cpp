// The simulated camera draws the world's obstacles: where cv::projectPoints puts them, shaded,
// hiding what stands behind them; standing ones in the background, moving ones per frame; and
// the light changes at run time.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omni_sim/sim_camera_renderer.hpp"
#include "sim_camera_scene.hpp"

namespace {

using namespace omni_sim;

using omni_sim::test::omniRobot;
using omni_sim::test::seedCamera;

Eigen::Isometry3d robotAt(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

Obstacle redBox(double x, double y, double size = 0.2, double height = 0.3) {
  Obstacle o;
  o.name = "crate";
  o.x = x;
  o.y = y;
  o.size_x = o.size_y = size;
  o.height = height;
  o.rgb = Eigen::Vector3d(0.8, 0.1, 0.1);
  return o;
}

// Red pixels: R well above G and B.
int redCount(const cv::Mat& bgr, const cv::Rect& roi) {
  int n = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v)
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      n += p[2] > 2 * p[1] + 20 && p[2] > 2 * p[0] + 20;
    }
  return n;
}

bool isRed(const cv::Mat& bgr, const cv::Point2d& p) {
  return redCount(bgr, cv::Rect(static_cast<int>(std::round(p.x)), static_cast<int>(std::round(p.y)), 1, 1)) == 1;
}

bool isBlue(const cv::Mat& bgr, const cv::Point2d& p) {
  const cv::Vec3b c = bgr.at<cv::Vec3b>(static_cast<int>(std::round(p.y)), static_cast<int>(std::round(p.x)));
  return c[0] > 2 * c[2] + 30 && c[0] > c[1] + 30;
}

SimRenderSettings clean() {
  SimRenderSettings s;
  s.noise = 0.0;
  return s;
}

}  // namespace

TEST(SimCameraObstacles, ABoxLiesWhereItsCornersProjectAndIsShaded) {
  SimCameraRenderer r(seedCamera(), SimCameraPose{}, omniRobot(), clean());
  const cv::Mat empty = r.render(robotAt(-0.5, 1.5), 0).clone();
  r.setObstacles({redBox(0.3, 2.2)}, 0.0);
  const cv::Mat image = r.render(robotAt(-0.5, 1.5), 0);
  // Its top face's centre and a point just inside each top corner are red; the floor just
  // outside the footprint's far side (seen past the top) is not.
  EXPECT_TRUE(isRed(image, r.project({0.3, 2.2, 0.3})));
  for (double dx : {-0.09, 0.09})
    for (double dy : {-0.09, 0.09}) EXPECT_TRUE(isRed(image, r.project({0.3 + dx, 2.2 + dy, 0.3}))) << dx << " " << dy;
  EXPECT_FALSE(isRed(image, r.project({0.3, 2.2 + 0.13, 0.3 + 0.03})));
  EXPECT_FALSE(isRed(image, r.project({0.45, 2.2, 0.0})));
  // The face toward the camera (normal -y) is lit less than the top (normal +z).
  const cv::Point2d top = r.project({0.3, 2.2, 0.3}), side = r.project({0.3, 2.1, 0.1});
  EXPECT_GT(image.at<cv::Vec3b>(cv::Point(top))[2], image.at<cv::Vec3b>(cv::Point(side))[2] + 10);
  // Away from it the image is as before.
  EXPECT_EQ(cv::norm(image(cv::Rect(0, 0, 60, 60)), empty(cv::Rect(0, 0, 60, 60)), cv::NORM_INF), 0.0);
}

TEST(SimCameraObstacles, ACylinderIsRoundAndANearObstacleHidesTheMarker) {
  SimCameraRenderer r(seedCamera(), SimCameraPose{}, omniRobot(), clean());
  Obstacle c = redBox(-0.3, 2.0, 0.2, 0.2);
  c.shape = Obstacle::Shape::Cylinder;
  r.setObstacles({c}, 0.0);
  const cv::Mat image = r.render(robotAt(0.4, 2.2), 0);
  EXPECT_TRUE(isRed(image, r.project({-0.3, 2.0, 0.2})));
  EXPECT_TRUE(isRed(image, r.project({-0.3 + 0.095, 2.0, 0.2})));
  EXPECT_FALSE(isRed(image, r.project({-0.3 + 0.075, 2.0 + 0.075, 0.2})));  // the square's corner
  EXPECT_TRUE(isBlue(image, r.project({0.4, 2.2, 0.2})));

  // A tall box between the camera and the robot: the blue ball is gone, the box is in front.
  const Eigen::Vector3d ball(0.4, 2.2, 0.2);
  const Eigen::Vector3d camera(0.0, 0.0, 1.83);
  const Eigen::Vector3d between = camera + 0.8 * (ball - camera);  // on the line of sight
  r.setObstacles({redBox(between.x(), between.y(), 0.12, between.z() + 0.05)}, 0.0);
  const cv::Mat hidden = r.render(robotAt(0.4, 2.2), 0);
  EXPECT_FALSE(isBlue(hidden, r.project(ball)));
  EXPECT_TRUE(isRed(hidden, r.project(ball)));
}

TEST(SimCameraObstacles, StandingObstaclesAreTheBackgroundAndMovingOnesMove) {
  SimCameraRenderer r(seedCamera(), SimCameraPose{}, omniRobot(), clean());
  Obstacle walker = redBox(-0.4, 2.4, 0.2, 0.4);
  walker.vx = 0.2;
  walker.since = 1.0;
  r.setObstacles({walker}, 3.0);  // 0.4 m on: at (0.0, 2.4)
  EXPECT_EQ(redCount(r.background(), cv::Rect(0, 0, 320, 240)), 0);
  const cv::Mat image = r.render(robotAt(0.5, 1.5), 0);
  EXPECT_TRUE(isRed(image, r.project({0.0, 2.4, 0.4})));
  EXPECT_FALSE(isRed(image, r.project({-0.4, 2.4, 0.4})));

  Obstacle crate = redBox(-0.4, 2.4);
  r.setObstacles({crate}, 3.0);
  EXPECT_GT(redCount(r.background(), cv::Rect(0, 0, 320, 240)), 100);
  // The robot passing behind it is hidden where the box covers it, and the frame matches a
  // renderer that had the box from the start (the background path and the cast path agree).
  SimCameraRenderer fresh(seedCamera(), SimCameraPose{}, omniRobot(), clean());
  fresh.setObstacles({crate}, 0.0);
  const Eigen::Isometry3d behind = robotAt(-0.45, 2.7);
  EXPECT_EQ(cv::norm(r.render(behind, 0), fresh.render(behind, 0), cv::NORM_INF), 0.0);
  r.setObstacles({}, 3.0);
  EXPECT_EQ(redCount(r.background(), cv::Rect(0, 0, 320, 240)), 0);
}

TEST(SimCameraObstacles, TheLightChangesAtRunTime) {
  SimCameraRenderer r(seedCamera(), SimCameraPose{}, omniRobot(), clean());
  r.setObstacles({redBox(0.3, 2.2)}, 0.0);
  const Eigen::Isometry3d pose = robotAt(-0.3, 1.8);
  const cv::Scalar bright = cv::mean(r.render(pose, 0));
  r.setLight(0.7);
  const cv::Scalar dim = cv::mean(r.render(pose, 0));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(dim[c], 0.7 * bright[c], 1.0);
  SimRenderSettings s = clean();
  s.light = 0.7;
  SimCameraRenderer launched_dim(seedCamera(), SimCameraPose{}, omniRobot(), s);
  launched_dim.setObstacles({redBox(0.3, 2.2)}, 0.0);
  EXPECT_EQ(cv::norm(r.render(pose, 0), launched_dim.render(pose, 0), cv::NORM_INF), 0.0);
  EXPECT_THROW(r.setLight(-1.0), std::invalid_argument);
  Obstacle bad = redBox(0.0, 2.0);
  bad.height = -1.0;
  EXPECT_THROW(r.setObstacles({bad}, 0.0), std::invalid_argument);
}

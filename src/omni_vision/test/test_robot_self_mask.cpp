#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "obstacle_scene.hpp"
#include "omni_vision/obstacle_sensor.hpp"

using namespace omni_vision;

namespace {

// The URDF's hull (hullFromUrdf): the wheels' outer corners at 0.172 m, the balls' tops at 0.22 m.
constexpr double kHullRadius = 0.173, kHullHeight = 0.22;

struct Fixture {
  CameraModel camera = scene::seedCamera();
  cv::Mat floor = scene::carpet({320, 240}, 31);
  cv::RNG rng{4};
  ObstacleSensor sensor{camera, kHullRadius, kHullHeight, ObstacleSensorConfig{}};

  // Learns with the robot standing at `robot` (its pixels not learned).
  explicit Fixture(const Eigen::Vector3d& robot) {
    sensor.startLearning(30);
    bool learned = false;
    while (!learned)
      sensor.process(scene::render(floor, camera, {}, &robot, {1.0, 2.0}, rng), RobotPlacement{robot.head<2>(), 0.0},
                     0.0, &learned);
  }
  void see(const Eigen::Vector3d* robot, const std::vector<scene::Prism>& prisms = {}) {
    std::optional<RobotPlacement> at;
    if (robot) at = RobotPlacement{robot->head<2>(), 0.0};
    ASSERT_TRUE(sensor.process(scene::render(floor, camera, prisms, robot, {1.0, 2.0}, rng), at, 0.0));
  }
  std::int8_t at(const Eigen::Vector2d& p) const {
    return sensor.map().values()[static_cast<std::size_t>(sensor.map().grid().cellAt(p.x(), p.y()))];
  }
};

}  // namespace

TEST(RobotSelfMask, ImageCoversTheDrawnRobot) {
  const CameraModel camera = scene::seedCamera();
  const RobotSelfMask mask(camera, kHullRadius, kHullHeight);
  for (const Eigen::Vector3d& pose : {Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(0.6, 1.1, 2.0), Eigen::Vector3d(-0.7, 3.0, -1.0)}) {
    cv::Mat drawn = cv::Mat::zeros(240, 320, CV_8UC3);
    scene::drawRobot(drawn, camera, pose);
    cv::Mat robot_pixels, covered;
    cv::cvtColor(drawn, robot_pixels, cv::COLOR_BGR2GRAY);
    robot_pixels = robot_pixels > 0;
    // 1 cm round the hull covers the drawing's anti-aliased edges.
    mask.drawImage(pose.head<2>(), 0.01, covered);
    EXPECT_GT(cv::countNonZero(robot_pixels), 100);
    EXPECT_EQ(cv::countNonZero(robot_pixels & ~covered), 0) << pose.transpose();
  }
  EXPECT_THROW(RobotSelfMask(camera, 0.0, 0.2), std::invalid_argument);
}

omni_description::RobotHull urdfHull() {
  std::ifstream in(OMNI_URDF_PATH);
  std::stringstream text;
  text << in.rdbuf();
  return omni_description::hullFromUrdf(text.str());
}

TEST(RobotSelfMask, PartsCoverTheDrawnRobotAtAnyHeadingAndLessFloor) {
  const CameraModel camera = scene::seedCamera();
  const omni_description::RobotHull hull = urdfHull();
  const RobotSelfMask parts(camera, hull), whole(camera, hull.radius, hull.height);
  for (const Eigen::Vector3d& pose : {Eigen::Vector3d(0, 1.2, 0), Eigen::Vector3d(0.6, 1.1, 2.0),
                                      Eigen::Vector3d(-0.7, 3.0, -1.0), Eigen::Vector3d(0.2, 2.2, M_PI)}) {
    cv::Mat drawn = cv::Mat::zeros(240, 320, CV_8UC3);
    scene::drawRobot(drawn, camera, pose);
    cv::Mat robot_pixels, by_parts, by_whole;
    cv::cvtColor(drawn, robot_pixels, cv::COLOR_BGR2GRAY);
    robot_pixels = robot_pixels > 0;
    parts.drawImage(pose.head<2>(), pose.z(), 0.01, 0.0, by_parts);
    whole.drawImage(pose.head<2>(), 0.01, by_whole);
    EXPECT_EQ(cv::countNonZero(robot_pixels & ~by_parts), 0) << pose.transpose();
    // Inside the whole hull's image, to a pixel of rasterisation.
    cv::Mat whole_grown;
    cv::dilate(by_whole, whole_grown, cv::Mat::ones(3, 3, CV_8UC1));
    EXPECT_EQ(cv::countNonZero(by_parts & ~whole_grown), 0) << pose.transpose();
    // The balls on their masts are not a drum 0.22 m high: a fifth of the image or more is floor
    // seen past them.
    EXPECT_LT(cv::countNonZero(by_parts), 0.8 * cv::countNonZero(by_whole)) << pose.transpose();
    // Turned by up to 0.3 rad since the pose, the mask still covers the robot.
    for (const double dyaw : {-0.3, 0.3}) {
      cv::Mat turned = cv::Mat::zeros(240, 320, CV_8UC3), covered;
      scene::drawRobot(turned, camera, {pose.x(), pose.y(), pose.z() + dyaw});
      cv::cvtColor(turned, robot_pixels, cv::COLOR_BGR2GRAY);
      robot_pixels = robot_pixels > 0;
      parts.drawImage(pose.head<2>(), pose.z(), 0.01, 0.3, covered);
      EXPECT_EQ(cv::countNonZero(robot_pixels & ~covered), 0) << pose.transpose() << " turned " << dyaw;
    }
  }
  // The floor 0.37 m beyond the robot, seen over its chassis, is not the robot's.
  cv::Mat by_parts, by_whole;
  parts.drawImage({0.0, 1.2}, 0.0, 0.03, 0.0, by_parts);
  whole.drawImage({0.0, 1.2}, 0.03, by_whole);
  const cv::Point2d behind = camera.worldToPixel({-0.07, 1.57, 0.0});
  const cv::Point px(static_cast<int>(std::lround(behind.x)), static_cast<int>(std::lround(behind.y)));
  EXPECT_EQ(by_parts.at<std::uint8_t>(px), 0);
  EXPECT_EQ(by_whole.at<std::uint8_t>(px), 255);
  omni_description::RobotHull bad = hull;
  bad.parts.front().height = 0.0;
  EXPECT_THROW(RobotSelfMask(camera, bad), std::invalid_argument);
}

TEST(RobotSelfMask, CellsUnderTheHull) {
  const CameraModel camera = scene::seedCamera();
  const RobotSelfMask mask(camera, kHullRadius, kHullHeight);
  const GridSpec grid = gridOverView(camera, 0.02, 6.0);
  std::vector<std::uint8_t> keep;
  mask.markCells(grid, {0.1, 2.0}, 0.03, keep);
  int n = 0;
  for (int c = 0; c < grid.cells(); ++c) {
    const bool inside = (grid.centre(c) - Eigen::Vector2d(0.1, 2.0)).norm() <= kHullRadius + 0.03;
    EXPECT_EQ(keep[static_cast<std::size_t>(c)] != 0, inside);
    n += inside;
  }
  EXPECT_NEAR(n, M_PI * std::pow(kHullRadius + 0.03, 2) / (0.02 * 0.02), 10);
}

TEST(RobotSelfMask, TheRobotNeverMapsItselfAndItsHullIsFreeUnseen) {
  const Eigen::Vector3d start(0.0, 1.6, 0.0);
  Fixture f(start);
  // Drives a circle, turning: never an occupied cell, the hull always free.
  for (int k = 0; k < 40; ++k) {
    const double a = 2.0 * M_PI * k / 40;
    const Eigen::Vector3d pose(0.4 * std::sin(a), 1.6 + 0.6 * (1 - std::cos(a)), 2 * a);
    f.see(&pose);
    ASSERT_EQ(f.sensor.map().occupiedCount(), 0) << "step " << k;
    EXPECT_EQ(f.at(pose.head<2>()), ObstacleMap::kFree);
  }
  // The floor under the robot while the floor was learned had no model: it was learned while
  // the robot drove away from it (seen for as many frames as the floor was learned from), and
  // is free.
  const Eigen::Vector3d away(0.5, 2.8, 0.0);
  f.see(&away);
  EXPECT_GT(f.sensor.lateLearned(), 100u);
  EXPECT_EQ(f.at(start.head<2>()), ObstacleMap::kFree);
  EXPECT_EQ(f.sensor.map().occupiedCount(), 0);
}

TEST(RobotSelfMask, FloorTheRobotStoodOnIsUnknownUntilSeenLongEnough) {
  const Eigen::Vector3d start(0.0, 1.6, 0.0);
  Fixture f(start);
  const Eigen::Vector3d away(0.5, 2.8, 0.0);
  f.see(&away);
  EXPECT_EQ(f.at(start.head<2>()), ObstacleMap::kUnknown);
  for (int k = 0; k < 28; ++k) f.see(&away);
  EXPECT_EQ(f.at(start.head<2>()), ObstacleMap::kUnknown);
  for (int k = 0; k < 2; ++k) f.see(&away);
  EXPECT_EQ(f.at(start.head<2>()), ObstacleMap::kFree);
  EXPECT_EQ(f.sensor.map().occupiedCount(), 0);
}

TEST(RobotSelfMask, FloorLearnedLateKeepsAnObjectPutThereAfterIt) {
  const Eigen::Vector3d start(0.0, 1.6, 0.0);
  Fixture f(start);
  const Eigen::Vector3d away(0.5, 2.8, 0.0);
  for (int k = 0; k < 32; ++k) f.see(&away);
  ASSERT_EQ(f.at(start.head<2>()), ObstacleMap::kFree);
  // A box where the robot stood, after that floor was learned: an obstacle, for good.
  const scene::Prism box = scene::box(0.0, 1.6, 0.0, 0.12, 0.12, 0.1, cv::Scalar(200, 200, 200));
  for (int k = 0; k < 60; ++k) f.see(&away, {box});
  EXPECT_EQ(f.at(start.head<2>()), ObstacleMap::kOccupied);
}

TEST(RobotSelfMask, FloorHiddenOnlyByTheRobotKeepsItsLastValue) {
  const Eigen::Vector3d away(0.6, 1.2, 0.0);
  Fixture f(away);
  const scene::Prism box = scene::box(0.0, 2.4, 0.0, 0.12, 0.12, 0.1, cv::Scalar(40, 40, 200));
  f.see(&away, {box});
  ASSERT_EQ(f.at({0.0, 2.4}), ObstacleMap::kOccupied);
  ASSERT_EQ(f.at({0.0, 2.29}), ObstacleMap::kFree);
  // The robot stops just in front of the box, hiding it and the floor in front of it.
  const Eigen::Vector3d front(0.0, 2.12, 0.0);
  f.see(&front, {box});
  EXPECT_EQ(f.at({0.0, 2.4}), ObstacleMap::kOccupied);
  EXPECT_EQ(f.at({0.0, 2.29}), ObstacleMap::kFree);
  // Without a pose, the robot is an obstacle like any other: why its pose is needed.
  f.sensor.process(scene::render(f.floor, f.camera, {box}, &front, {1.0, 2.0}, f.rng), std::nullopt, 0.0);
  EXPECT_EQ(f.at({0.0, 2.0}), ObstacleMap::kOccupied);
}

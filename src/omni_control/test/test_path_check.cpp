#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/path_check.hpp"

using namespace omni_control;

namespace {

const GoalArea kArea(Workspace::rectangle(-0.7, 0.7, 1.0, 3.0));

InflationOptions inflation() {
  InflationOptions o;
  o.robot_radius = 0.165;
  o.safety_margin = 0.05;
  return o;
}

OccupancyGrid freeGrid() {
  GridGeometry geo;
  geo.origin = {-0.9, 0.8};
  geo.width = 90;
  geo.height = 120;
  return OccupancyGrid(geo, OccupancyGrid::kFree);
}

// A box dropped on the floor: every cell whose centre is inside it.
void drop(OccupancyGrid& grid, double x0, double x1, double y0, double y1) {
  const GridGeometry& geo = grid.geometry();
  for (int cy = 0; cy < geo.height; ++cy)
    for (int cx = 0; cx < geo.width; ++cx) {
      const Eigen::Vector2d c = geo.centre(cx, cy);
      if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1) grid.set(cx, cy, OccupancyGrid::kOccupied);
    }
}

// The path straight up the workspace, with a corner.
const std::vector<Pose2D> kPath{{0.0, 1.2, 0.0}, {0.0, 2.2, 0.0}, {0.4, 2.8, 0.0}};

}  // namespace

TEST(PathCheck, StoppingDistance) {
  EXPECT_DOUBLE_EQ(stoppingDistance(0.0, 1.0, 0.05), 0.05);
  EXPECT_DOUBLE_EQ(stoppingDistance(0.38, 1.14, 0.05), 0.38 * 0.38 / 2.28 + 0.05);
  EXPECT_THROW(PathMonitor(BrakingOptions{0.0, 0.05}), std::invalid_argument);
  EXPECT_NE(validate(BrakingOptions{1.0, -1.0}).find("margin"), std::string::npos);
}

TEST(PathCheck, AFreePathGoesOn) {
  const OccupancyGrid grid = freeGrid();
  const InflatedGrid map(grid, kArea, inflation(), Eigen::Vector2d(0.0, 1.2));
  const PathMonitor monitor;
  const auto d = monitor.check(map, kPath, {0.0, 1.2, 0.0}, {0.0, 0.3});
  EXPECT_EQ(d.action, PathMonitor::Action::Continue);
  EXPECT_FALSE(d.blockage.blocked);
}

TEST(PathCheck, AnObstacleFarAheadIsAReplan) {
  OccupancyGrid grid = freeGrid();
  drop(grid, -0.1, 0.1, 1.9, 2.0);  // on the first segment, 0.7 m ahead
  const InflatedGrid map(grid, kArea, inflation(), Eigen::Vector2d(0.0, 1.2));
  const auto d = PathMonitor().check(map, kPath, {0.0, 1.2, 0.0}, {0.0, 0.38});
  EXPECT_EQ(d.action, PathMonitor::Action::Replan);
  ASSERT_TRUE(d.blockage.blocked);
  // The first blocked point is where the inflation starts: 0.225 m (the threshold) before the
  // box's first cell centre at y = 1.91.
  EXPECT_NEAR(d.blockage.distance, 1.91 - 0.225 - 1.2, 0.011);
  EXPECT_EQ(d.blockage.segment, 0u);
  EXPECT_NEAR(d.stopping_distance, 0.38 * 0.38 / 2.28 + 0.05, 1e-12);
}

TEST(PathCheck, AnObstacleWithinTheStoppingDistanceIsABrake) {
  OccupancyGrid grid = freeGrid();
  drop(grid, -0.1, 0.1, 1.9, 2.0);
  // The robot has come up to 0.085 m before the inflation, at full speed.
  const Pose2D robot{0.0, 1.60, 0.0};
  const InflatedGrid map(grid, kArea, inflation(), Eigen::Vector2d(robot.x, robot.y));
  const auto fast = PathMonitor().check(map, kPath, robot, {0.0, 0.38});
  EXPECT_EQ(fast.action, PathMonitor::Action::Brake);
  EXPECT_NEAR(fast.blockage.distance, 0.085, 0.011);
  // Slowly, the same blockage leaves room to replan.
  const auto slow = PathMonitor().check(map, kPath, robot, {0.0, 0.1});
  EXPECT_EQ(slow.action, PathMonitor::Action::Replan);
}

TEST(PathCheck, OnlyThePathAheadCounts) {
  OccupancyGrid grid = freeGrid();
  drop(grid, -0.1, 0.1, 1.3, 1.4);  // behind the robot, which has passed it
  const Pose2D robot{0.1, 2.35, 0.0};  // on the second segment
  const InflatedGrid map(grid, kArea, inflation(), Eigen::Vector2d(robot.x, robot.y));
  EXPECT_EQ(PathMonitor().check(map, kPath, robot, {0.2, 0.3}).action, PathMonitor::Action::Continue);
  // On the last segment, ahead of the robot.
  drop(grid, 0.3, 0.45, 2.6, 2.7);
  const InflatedGrid later(grid, kArea, inflation(), Eigen::Vector2d(robot.x, robot.y));
  const PathBlockage b = findBlockage(later, kPath, {robot.x, robot.y});
  ASSERT_TRUE(b.blocked);
  EXPECT_EQ(b.segment, 1u);
  EXPECT_LT(b.distance, 0.3);
}

TEST(PathCheck, OnePoseIsTheLineFromTheRobot) {
  OccupancyGrid grid = freeGrid();
  drop(grid, -0.1, 0.1, 1.9, 2.0);
  const InflatedGrid map(grid, kArea, inflation(), Eigen::Vector2d(0.0, 1.2));
  const PathBlockage b = findBlockage(map, {{0.0, 2.6, 0.0}}, {0.0, 1.2});
  ASSERT_TRUE(b.blocked);
  EXPECT_NEAR(b.distance, 1.91 - 0.225 - 1.2, 0.011);
  EXPECT_FALSE(findBlockage(map, {{0.5, 1.2, 0.0}}, {0.0, 1.2}).blocked);
  EXPECT_FALSE(findBlockage(map, {}, {0.0, 1.2}).blocked);
}

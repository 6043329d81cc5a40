#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/path_goal.hpp"

using namespace omni_control;

namespace {
PathGoal threePoints() {
  PathGoal g;
  for (double x : {0.1, 0.2, 0.3}) g.waypoints.push_back({{x, 2.0, 0.0}, 0.0});
  return g;
}
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST(PathTiming, AllStampsZeroIsAnUntimedPath) {
  PathGoal g = threePoints();
  EXPECT_EQ(readTiming(0.0, {0.0, 0.0, 0.0}, g), "");
  EXPECT_FALSE(g.timed);
  EXPECT_LT(g.start_time, 0.0);
  // A header stamp alone (rviz stamps its messages) does not make it timed.
  EXPECT_EQ(readTiming(123.0, {0.0, 0.0, 0.0}, g), "");
  EXPECT_FALSE(g.timed);
}

TEST(PathTiming, IncreasingStampsAreTheTimingFromTheHeaderStamp) {
  PathGoal g = threePoints();
  ASSERT_EQ(readTiming(100.0, {101.0, 102.5, 104.0}, g), "");
  EXPECT_TRUE(g.timed);
  EXPECT_DOUBLE_EQ(g.start_time, 100.0);  // a future header stamp: start then
  EXPECT_DOUBLE_EQ(g.waypoints[0].time, 1.0);
  EXPECT_DOUBLE_EQ(g.waypoints[1].time, 2.5);
  EXPECT_DOUBLE_EQ(g.waypoints[2].time, 4.0);
  // A zero header stamp: start on receipt, the stamps are relative to it.
  ASSERT_EQ(readTiming(0.0, {1.0, 2.0, 3.0}, g), "");
  EXPECT_TRUE(g.timed);
  EXPECT_LT(g.start_time, 0.0);
  EXPECT_DOUBLE_EQ(g.waypoints[2].time, 3.0);
}

TEST(PathTiming, StampsThatDoNotIncreaseAreRefusedNamingTheWaypoint) {
  PathGoal g = threePoints();
  const std::string back = readTiming(100.0, {101.0, 100.5, 104.0}, g);
  EXPECT_TRUE(contains(back, "waypoint 1")) << back;
  EXPECT_TRUE(contains(back, "allowed")) << back;
  const std::string at_header = readTiming(100.0, {100.0, 101.0, 102.0}, g);
  EXPECT_TRUE(contains(at_header, "waypoint 0")) << at_header;
  const std::string some_zero = readTiming(0.0, {1.0, 0.0, 2.0}, g);
  EXPECT_TRUE(contains(some_zero, "waypoint 1")) << some_zero;
  EXPECT_TRUE(contains(readTiming(0.0, {1.0, NAN, 2.0}, g), "waypoint 1"));
  EXPECT_TRUE(contains(readTiming(0.0, {1.0, 2.0}, g), "2 stamps for 3 waypoints"));
  EXPECT_TRUE(contains(readTiming(-1.0, {1.0, 2.0, 3.0}, g), "header stamp"));
}

TEST(PathWaypoints, CheckNamesTheFirstRefusedWaypoint) {
  const PathGoal g = threePoints();
  const auto far = [](const Pose2D& p) { return p.x > 0.15 ? std::string("outside") : std::string(); };
  EXPECT_EQ(checkWaypoints(g, far), "waypoint 1: outside");
  EXPECT_EQ(checkWaypoints(g, [](const Pose2D&) { return std::string(); }), "");
  EXPECT_EQ(checkWaypoints(PathGoal(), [](const Pose2D&) { return std::string(); }), "the path is empty");
}

TEST(WaypointCollector, ClickedPointsEndAtTheGoalWithHeadingsTurningByDistance) {
  WaypointCollector c;
  ASSERT_TRUE(c.add({1.0, 0.0}));
  ASSERT_TRUE(c.add({2.0, 0.0}));
  // Robot at the origin facing 0; the goal 4 m along at 80°: each point turns by its share.
  const PathGoal path = c.finish({0.0, 0.0, 0.0}, {4.0, 0.0, 80.0 * M_PI / 180.0});
  ASSERT_EQ(path.waypoints.size(), 3u);
  EXPECT_NEAR(path.waypoints[0].pose.yaw, 20.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(path.waypoints[1].pose.yaw, 40.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(path.waypoints[2].pose.yaw, 80.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(path.waypoints[1].pose.x, 2.0);
  EXPECT_FALSE(path.timed);
  EXPECT_TRUE(c.empty());  // the points went into the path
}

TEST(WaypointCollector, HeadingsTurnTheShortWay) {
  WaypointCollector c;
  ASSERT_TRUE(c.add({1.0, 0.0}));
  // From 170° to −170°: 20° through 180°, not 340° back through 0.
  const PathGoal path = c.finish({0.0, 0.0, 170.0 * M_PI / 180.0}, {2.0, 0.0, -170.0 * M_PI / 180.0});
  EXPECT_NEAR(std::abs(path.waypoints[0].pose.yaw), M_PI, 1e-9);
}

TEST(WaypointCollector, NoPointsIsThePlainGoalAndBadPointsAreRefused) {
  WaypointCollector c;
  EXPECT_FALSE(c.add({NAN, 1.0}));
  EXPECT_FALSE(c.add({1.0, INFINITY}));
  EXPECT_TRUE(c.empty());
  const PathGoal path = c.finish({0.0, 0.0, 0.0}, {1.0, 2.0, 0.5});
  ASSERT_EQ(path.waypoints.size(), 1u);
  EXPECT_DOUBLE_EQ(path.last().yaw, 0.5);
  for (std::size_t i = 0; i < WaypointCollector::kMaxPoints; ++i) ASSERT_TRUE(c.add({0.01 * i, 1.0}));
  EXPECT_FALSE(c.add({0.0, 1.0}));
  c.clear();
  EXPECT_TRUE(c.empty());
}

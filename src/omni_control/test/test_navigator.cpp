// The navigator: goals planned through their waypoints round a map's obstacles, its refusals,
// and the decision at each new map while a planned goal runs.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "omni_control/navigator.hpp"
#include "planner_maps.hpp"

using namespace omni_control;

namespace {

const Workspace kWorkspace = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0);

OccupancyGrid mapOf(const std::vector<planner_maps::Polygon>& obstacles) {
  return planner_maps::rasterise(obstacles, -0.9, 0.8, 0.9, 3.2);
}

PathGoal goalAt(std::initializer_list<Pose2D> poses) {
  PathGoal g;
  for (const Pose2D& p : poses) g.waypoints.push_back({p, 0.0});
  return g;
}

NavigatorConfig config() {
  NavigatorConfig c;
  c.inflation.robot_radius = 0.165;
  c.inflation.safety_margin = 0.05;
  return c;
}

// The least distance from the path's segments to the box's centre region: > its half size +
// the inflation means the path went round it.
double clearanceFromBox(const NavigationPlan& plan, const Eigen::Vector2d& centre, double half) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < plan.poses.size(); ++i) {
    const Eigen::Vector2d a(plan.poses[i].x, plan.poses[i].y), b(plan.poses[i + 1].x, plan.poses[i + 1].y);
    for (int k = 0; k <= 200; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (k / 200.0);
      const Eigen::Vector2d d = (p - centre).cwiseAbs() - Eigen::Vector2d::Constant(half);
      best = std::min(best, d.cwiseMax(0.0).norm());
    }
  }
  return best;
}

}  // namespace

TEST(Navigator, PlansEachSegmentRoundTheObstacles) {
  Navigator nav(config());
  EXPECT_FALSE(nav.hasMap());
  const GoalArea area(kWorkspace);
  // No map: nothing is planned.
  NavigationPlan none = nav.plan(goalAt({{0.4, 2.0, 0.0}}), {0.0, 1.2, 0.0}, area);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("no obstacle map"), std::string::npos);

  // The seed line (0, 1.2) -> (0.4, 2.0) with a 0.25 m box at (0.2, 1.6) on it.
  nav.setMap(mapOf({planner_maps::box(0.2, 1.6, 0.25, 0.25)}), 10.0);
  EXPECT_TRUE(nav.mapFresh(10.4));
  EXPECT_FALSE(nav.mapFresh(10.6));
  const NavigationPlan plan = nav.plan(goalAt({{0.4, 2.0, 0.3}}), {0.0, 1.2, 0.0}, area);
  ASSERT_TRUE(plan.ok) << plan.reason;
  ASSERT_GE(plan.path.waypoints.size(), 2u);  // a corner round the box, then the goal
  EXPECT_DOUBLE_EQ(plan.path.waypoints.back().pose.yaw, 0.3);
  EXPECT_GT(plan.length, std::hypot(0.4, 0.8));
  // Clear of the box by the inflation (0.215 m), less a cell for the grid.
  EXPECT_GT(clearanceFromBox(plan, {0.2, 1.6}, 0.125), 0.215 - 0.02);
  EXPECT_EQ(plan.goal_waypoint.back(), 0u);

  // Two waypoints: each segment planned; the first waypoint is a waypoint of the plan.
  const NavigationPlan two = nav.plan(goalAt({{0.4, 2.0, 0.0}, {-0.4, 2.4, 0.0}}), {0.0, 1.2, 0.0}, area);
  ASSERT_TRUE(two.ok) << two.reason;
  std::size_t marked = 0;
  for (std::size_t i = 0; i < two.goal_waypoint.size(); ++i)
    if (two.goal_waypoint[i] != static_cast<std::size_t>(-1)) {
      EXPECT_EQ(two.goal_waypoint[i], marked);
      ++marked;
    }
  EXPECT_EQ(marked, 2u);
}

TEST(Navigator, RefusesWithTheReasonAndTheNearestFreePose) {
  Navigator nav(config());
  const GoalArea area(kWorkspace);
  nav.setMap(mapOf({planner_maps::box(0.2, 1.6, 0.25, 0.25)}), 0.0);
  const NavigationPlan inside = nav.plan(goalAt({{0.2, 1.6, 0.0}}), {0.0, 1.2, 0.0}, area);
  EXPECT_FALSE(inside.ok);
  EXPECT_EQ(inside.status, PlanResult::Status::GoalInObstacle);
  EXPECT_NE(inside.reason.find("nearest"), std::string::npos) << inside.reason;
  const NavigationPlan second = nav.plan(goalAt({{-0.4, 2.4, 0.0}, {0.2, 1.75, 0.0}}), {0.0, 1.2, 0.0}, area);
  EXPECT_FALSE(second.ok);
  EXPECT_EQ(second.reason.rfind("waypoint 1: ", 0), 0u) << second.reason;
  PathGoal timed = goalAt({{0.4, 2.0, 0.0}});
  timed.timed = true;
  EXPECT_NE(nav.plan(timed, {0.0, 1.2, 0.0}, area).reason.find("timed"), std::string::npos);
  EXPECT_FALSE(nav.plan(PathGoal(), {0.0, 1.2, 0.0}, area).ok);
  NavigatorConfig bad = config();
  bad.map_timeout = 0.0;
  EXPECT_NE(validate(bad).find("map_timeout"), std::string::npos);
  EXPECT_NE(nav.setConfig(bad), "");
}

TEST(Navigator, ARobotAtAFreeCellsEdgeReachesTheGoalAtItsCentre) {
  // The robot settling 9 mm from its goal, at the edge of a free cell whose interpolated
  // clearance falls short of the threshold there (the URDF's footprint radius puts the
  // threshold, 0.2325 m, between the cell centres' 0.22 and 0.24 m along a box): a replan then
  // is the goal itself, not an empty path.
  NavigatorConfig c = config();
  c.inflation.robot_radius = 0.1725;
  Navigator nav(c);
  const GoalArea area(kWorkspace);
  const OccupancyGrid grid = mapOf({planner_maps::box(0.0, 2.0, 0.6, 0.1)});
  nav.setMap(grid, 0.0);
  const InflatedGrid plain(grid, area, c.inflation);
  std::optional<Eigen::Vector2d> edge;
  for (double y = 1.85; y > 1.6 && !edge; y -= 0.0005) {
    const Eigen::Vector2d p(0.0013, y);
    if (plain.cellAt(p) == InflatedGrid::Cell::Free && !plain.pointFree(p, false)) edge = p;
  }
  ASSERT_TRUE(edge);
  const Eigen::Vector2i cell = grid.geometry().cellOf(*edge);
  const Eigen::Vector2d centre = grid.geometry().centre(cell.x(), cell.y());
  const NavigationPlan plan = nav.plan(goalAt({{centre.x(), centre.y(), 0.0}}), {edge->x(), edge->y(), -0.05}, area);
  ASSERT_TRUE(plan.ok) << plan.reason;
  ASSERT_EQ(plan.path.waypoints.size(), 1u);
  EXPECT_DOUBLE_EQ(plan.path.waypoints[0].pose.x, centre.x());
  EXPECT_DOUBLE_EQ(plan.path.waypoints[0].pose.y, centre.y());
  EXPECT_DOUBLE_EQ(plan.path.waypoints[0].pose.yaw, 0.0);
  ASSERT_EQ(plan.goal_waypoint.size(), 1u);
  EXPECT_EQ(plan.goal_waypoint[0], 0u);
}

TEST(Navigator, ABoxAppearingAheadIsReplannedAndOneTooNearIsBrakedFor) {
  Navigator nav(config());
  const GoalArea area(kWorkspace);
  nav.setMap(mapOf({}), 0.0);
  const PathGoal goal = goalAt({{0.0, 2.6, 0.0}});
  const NavigationPlan plan = nav.plan(goal, {0.0, 1.2, 0.0}, area);
  ASSERT_TRUE(plan.ok);
  nav.follow(goal, plan);
  EXPECT_EQ(nav.check({0.0, 1.2, 0.0}, {0.0, 0.0}, 0.0, area).action, Navigator::Action::Continue);
  // A box dropped 0.8 m ahead: replan.
  nav.setMap(mapOf({planner_maps::box(0.0, 2.2, 0.2, 0.2)}), 1.0);
  Navigator::Check c = nav.check({0.0, 1.4, 0.0}, {0.0, 0.38}, 0.14, area);
  EXPECT_EQ(c.action, Navigator::Action::Replan);
  EXPECT_NEAR(c.blockage.distance, (2.1 - 0.215) - 1.4, 0.03);
  ASSERT_EQ(c.remaining.waypoints.size(), 1u);
  // The same box reached 0.1 m from the inflation at cruise: brake (0.38 m/s stops in 0.063 m
  // at 1.14 m/s², plus the 0.05 m margin).
  c = nav.check({0.0, 1.79, 0.0}, {0.0, 0.38}, 0.42, area);
  EXPECT_EQ(c.action, Navigator::Action::Brake);
  EXPECT_GT(c.stopping_distance, c.blockage.distance);
  nav.forget();
  EXPECT_EQ(nav.check({0.0, 1.79, 0.0}, {0.0, 0.38}, 0.42, area).action, Navigator::Action::Continue);
}

TEST(Navigator, ThePassedWaypointsAreNotPlannedAgain) {
  Navigator nav(config());
  const GoalArea area(kWorkspace);
  nav.setMap(mapOf({}), 0.0);
  const PathGoal goal = goalAt({{0.0, 1.8, 0.0}, {0.0, 2.6, 0.0}});
  const NavigationPlan plan = nav.plan(goal, {0.0, 1.2, 0.0}, area);
  ASSERT_TRUE(plan.ok);
  nav.follow(goal, plan);
  // Past the first waypoint (0.6 of 1.4 m): only the last remains.
  nav.setMap(mapOf({planner_maps::box(0.0, 2.3, 0.2, 0.2)}), 1.0);
  const Navigator::Check c = nav.check({0.0, 1.9, 0.0}, {0.0, 0.3}, 0.5, area);
  EXPECT_NE(c.action, Navigator::Action::Continue);
  ASSERT_EQ(c.remaining.waypoints.size(), 1u);
  EXPECT_DOUBLE_EQ(c.remaining.waypoints[0].pose.y, 2.6);
  // Before it, both.
  EXPECT_EQ(nav.check({0.0, 1.3, 0.0}, {0.0, 0.3}, 0.05, area).remaining.waypoints.size(), 2u);
}

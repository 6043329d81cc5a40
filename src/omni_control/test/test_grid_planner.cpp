#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "grid_astar.hpp"
#include "omni_control/grid_planner.hpp"
#include "omni_control/path_trajectory.hpp"
#include "planner_maps.hpp"

using namespace omni_control;
using planner_maps::Polygon;

namespace {

// The default workspace of config/follower.yaml, the grid 0.2 m wider all round.
const Workspace kWorkspace = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0);
InflationOptions inflation() {
  InflationOptions o;
  o.robot_radius = 0.165;
  o.safety_margin = 0.05;
  return o;
}

OccupancyGrid mapOf(const std::vector<Polygon>& obstacles) {
  return planner_maps::rasterise(obstacles, -0.9, 0.8, 0.9, 3.2);
}

// Every point of the path (each mm) is free on the map, and its clearance from the true
// polygons is at least the inflation radius less a rasterisation tolerance.
void expectClear(const InflatedGrid& map, const std::vector<Pose2D>& path, const std::vector<Polygon>& obstacles,
                 double tolerance = 0.012) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d a(path[k - 1].x, path[k - 1].y), b(path[k].x, path[k].y);
    EXPECT_TRUE(map.segmentFree(a, b)) << "segment " << k;
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.001));
    for (int m = 0; m <= steps; ++m) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(m) / steps);
      for (const auto& poly : obstacles)
        ASSERT_GE(-Workspace(poly).signedDistance(p), map.inflationRadius() - tolerance) << "at " << p.transpose();
      ASSERT_GE(kWorkspace.signedDistance(p), -1e-9) << "outside the workspace at " << p.transpose();
    }
  }
}

struct Ratio {
  double planner = 0.0, astar = 0.0;
};

// The planner's and the 8-connected A*'s lengths over the exact shortest path at the same inflation.
Ratio ratios(const std::vector<Polygon>& obstacles, const Pose2D& start, const Pose2D& goal) {
  const OccupancyGrid grid = mapOf(obstacles);
  const InflatedGrid map(grid, GoalArea(kWorkspace), inflation(), Eigen::Vector2d(start.x, start.y));
  GridPlanner planner;
  const PlanResult result = planner.plan(map, start, goal);
  EXPECT_TRUE(result.planned()) << result.message;
  if (!result.planned()) return {};
  expectClear(map, result.path, obstacles);
  std::vector<Polygon> grown;
  for (const auto& p : obstacles) grown.push_back(planner_maps::grow(p, map.inflationRadius()));
  const double best = planner_maps::shortestPath({start.x, start.y}, {goal.x, goal.y}, grown, kWorkspace);
  EXPECT_TRUE(std::isfinite(best));
  const double astar = grid_astar::length(grid_astar::plan(map, {start.x, start.y}, {goal.x, goal.y}));
  return {result.length / best, astar / best};
}

}  // namespace

TEST(GridPlanner, OpenFloorIsOneStraightSegment) {
  GridPlanner planner;
  const PlanResult r = planner.plan(mapOf({}), GoalArea(kWorkspace), inflation(), {-0.5, 1.2, 0.0}, {0.5, 2.8, 1.0});
  ASSERT_TRUE(r.planned()) << r.message;
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_NEAR(r.length, std::hypot(1.0, 1.6), 1e-12);
  EXPECT_DOUBLE_EQ(r.path.back().yaw, 1.0);
  EXPECT_EQ(r.message, "");
}

TEST(GridPlanner, WithinFivePerCentOfTheShortestPathRoundABox) {
  // The demo's box (0.25 m square at (0.2, 1.6)) on the way from the seed line's start.
  const std::vector<Polygon> obstacles{planner_maps::box(0.2, 1.6, 0.25, 0.25)};
  const Ratio r = ratios(obstacles, {0.2, 1.1, 0.0}, {0.25, 2.2, 0.0});
  std::printf("box: planner %.4f, 8-connected A* %.4f of the shortest path\n", r.planner, r.astar);
  EXPECT_LE(r.planner, 1.05);
  EXPECT_GE(r.planner, 0.99);
}

TEST(GridPlanner, WithinFivePerCentOfTheShortestPathRoundADisc) {
  const std::vector<Polygon> obstacles{planner_maps::disc(0.0, 2.0, 0.15)};
  const Ratio r = ratios(obstacles, {0.05, 1.3, 0.0}, {-0.05, 2.7, 0.0});
  std::printf("disc: planner %.4f, 8-connected A* %.4f of the shortest path\n", r.planner, r.astar);
  EXPECT_LE(r.planner, 1.05);
  EXPECT_GE(r.planner, 0.99);
}

TEST(GridPlanner, WithinFivePerCentOfTheShortestPathOnRandomLayouts) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> x(-0.65, 0.65), y(1.05, 2.95);
  double worst = 0.0, best = 10.0, sum = 0.0, astar_sum = 0.0, detour_sum = 0.0, detour_astar = 0.0;
  int count = 0, detours = 0;
  for (int layout = 0; layout < 50; ++layout) {
    const std::vector<Polygon> obstacles = planner_maps::randomLayout(rng);
    std::vector<Polygon> grown;
    for (const auto& p : obstacles) grown.push_back(planner_maps::grow(p, 0.215 + 0.011));  // clear of the inflation
    const OccupancyGrid grid = mapOf(obstacles);
    for (int pair = 0; pair < 4; ++pair) {
      Pose2D s{x(rng), y(rng), 0.0}, t{x(rng), y(rng), 0.0};
      if (planner_maps::insideAny({s.x, s.y}, grown) || planner_maps::insideAny({t.x, t.y}, grown)) continue;
      std::vector<Polygon> exact;
      for (const auto& p : obstacles) exact.push_back(planner_maps::grow(p, 0.215));
      const double shortest = planner_maps::shortestPath({s.x, s.y}, {t.x, t.y}, exact, kWorkspace);
      if (!std::isfinite(shortest)) continue;
      const InflatedGrid map(grid, GoalArea(kWorkspace), inflation(), Eigen::Vector2d(s.x, s.y));
      if (GridPlanner().plan(map, s, t).status == PlanResult::Status::NoPath) continue;  // a gap the grid closes
      const Ratio r = ratios(obstacles, s, t);
      if (r.planner == 0.0) continue;
      EXPECT_LE(r.planner, 1.05) << "layout " << layout << " pair " << pair;
      EXPECT_GE(r.planner, 0.99) << "layout " << layout << " pair " << pair;
      worst = std::max(worst, r.planner);
      best = std::min(best, r.planner);
      sum += r.planner;
      astar_sum += r.astar;
      ++count;
      if (shortest > 1.001 * std::hypot(t.x - s.x, t.y - s.y)) {  // round an obstacle
        detour_sum += r.planner;
        detour_astar += r.astar;
        ++detours;
      }
    }
  }
  ASSERT_GE(count, 60);
  ASSERT_GE(detours, 12);
  std::printf("%d paths on 50 layouts: planner %.4f mean (%.4f .. %.4f), 8-connected A* %.4f mean, of the shortest\n",
              count, sum / count, best, worst, astar_sum / count);
  std::printf("%d of them round obstacles: planner %.4f mean, 8-connected A* %.4f mean\n", detours,
              detour_sum / detours, detour_astar / detours);
}

TEST(GridPlanner, RefusesAGoalInsideAnObstacleWithTheNearestFreePose) {
  const std::vector<Polygon> obstacles{planner_maps::box(0.0, 2.0, 0.3, 0.3)};
  GridPlanner planner;
  const OccupancyGrid grid = mapOf(obstacles);
  const PlanResult r = planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.0, 1.2, 0.0}, {0.0, 2.0, 0.5});
  EXPECT_EQ(r.status, PlanResult::Status::GoalInObstacle);
  EXPECT_NE(r.message.find("the goal (0.000, 2.000) is inside an obstacle"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the nearest free pose is ("), std::string::npos) << r.message;
  ASSERT_TRUE(r.nearest_free);
  EXPECT_DOUBLE_EQ(r.nearest_free->yaw, 0.5);
  // Just outside the inflation, on the box's nearest side: 0.15 + 0.215 + a cell.
  EXPECT_NEAR(std::max(std::abs(r.nearest_free->x), std::abs(r.nearest_free->y - 2.0)), 0.15 + 0.215 + 0.01, 0.021);
  // And the pose it names is accepted.
  EXPECT_TRUE(planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.0, 1.2, 0.0}, *r.nearest_free).planned());
}

TEST(GridPlanner, RefusesAGoalInTheInflation) {
  const std::vector<Polygon> obstacles{planner_maps::box(0.0, 2.0, 0.3, 0.3)};
  GridPlanner planner;
  const PlanResult r = planner.plan(mapOf(obstacles), GoalArea(kWorkspace), inflation(), {0.0, 1.2, 0.0}, {0.3, 2.0, 0.0});
  EXPECT_EQ(r.status, PlanResult::Status::GoalInInflation);
  EXPECT_NE(r.message.find("within an obstacle's inflation"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the robot needs 0.215 m"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the nearest free pose is"), std::string::npos) << r.message;
  ASSERT_TRUE(r.nearest_free);
  EXPECT_GT(r.nearest_free->x, 0.36);
}

TEST(GridPlanner, RefusesAGoalOnUnknownFloorUnlessAllowed) {
  OccupancyGrid grid = mapOf({});
  for (int cy = 80; cy < 100; ++cy)
    for (int cx = 40; cx < 60; ++cx) grid.set(cx, cy, OccupancyGrid::kUnknown);  // (−0.1..0.3, 2.4..2.8)
  GridPlanner planner;
  const PlanResult r = planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.0, 1.2, 0.0}, {0.1, 2.6, 0.0});
  EXPECT_EQ(r.status, PlanResult::Status::GoalOnUnknown);
  EXPECT_NE(r.message.find("is on unknown floor"), std::string::npos) << r.message;
  // Unknown floor is inflated as obstacles are.
  const PlanResult near = planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.0, 1.2, 0.0}, {0.1, 2.25, 0.0});
  EXPECT_EQ(near.status, PlanResult::Status::GoalInInflation) << near.message;
  InflationOptions allow = inflation();
  allow.unknown_traversable = true;
  const PlanResult ok = planner.plan(grid, GoalArea(kWorkspace), allow, {0.0, 1.2, 0.0}, {0.1, 2.6, 0.0});
  EXPECT_TRUE(ok.planned()) << ok.message;
  EXPECT_EQ(ok.path.size(), 2u);
}

TEST(GridPlanner, NoPathWhenTheGoalIsWalledOff) {
  // A wall across the workspace at y = 2: no way round inside it.
  const std::vector<Polygon> obstacles{planner_maps::box(0.0, 2.0, 1.8, 0.06)};
  GridPlanner planner;
  const PlanResult r = planner.plan(mapOf(obstacles), GoalArea(kWorkspace), inflation(), {0.0, 1.3, 0.0}, {0.0, 2.7, 0.0});
  EXPECT_EQ(r.status, PlanResult::Status::NoPath);
  EXPECT_EQ(r.message, "no path from (0.000, 1.300) to the goal (0.000, 2.700)");
  EXPECT_TRUE(r.path.empty());
}

TEST(GridPlanner, RefusesAGoalOutsideTheArea) {
  GridPlanner planner;
  const PlanResult r = planner.plan(mapOf({}), GoalArea(kWorkspace), inflation(), {0.0, 1.3, 0.0}, {0.8, 2.0, 0.0});
  EXPECT_EQ(r.status, PlanResult::Status::GoalOutsideArea);
  EXPECT_NE(r.message.find("outside the allowed goal area"), std::string::npos) << r.message;
  // The workspace's own corner is inside it, as goal validation has it.
  EXPECT_TRUE(planner.plan(mapOf({}), GoalArea(kWorkspace), inflation(), {0.0, 1.3, 0.0}, {0.7, 3.0, 0.0}).planned());
}

TEST(GridPlanner, TheRobotsOwnCellsAreTraversable) {
  // The map sees the robot as an obstacle and the floor round it as unknown.
  OccupancyGrid grid = mapOf({});
  const GridGeometry& geo = grid.geometry();
  for (int cy = 0; cy < geo.height; ++cy)
    for (int cx = 0; cx < geo.width; ++cx) {
      const double d = (geo.centre(cx, cy) - Eigen::Vector2d(0.0, 1.5)).norm();
      if (d < 0.12) grid.set(cx, cy, OccupancyGrid::kOccupied);
      else if (d < 0.17) grid.set(cx, cy, OccupancyGrid::kUnknown);
    }
  GridPlanner planner;
  const PlanResult r = planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.0, 1.5, 0.0}, {0.3, 2.5, 0.0});
  ASSERT_TRUE(r.planned()) << r.message;
  EXPECT_EQ(r.path.size(), 2u);
}

TEST(GridPlanner, AStartInTheInflationMovesOut) {
  // The robot stands 0.1 m from a box (inside its 0.215 m inflation); the goal is behind it.
  const std::vector<Polygon> obstacles{planner_maps::box(0.0, 2.0, 0.6, 0.1)};
  const Pose2D start{0.0, 1.85, 0.0}, goal{0.0, 1.3, 0.0};
  const OccupancyGrid grid = mapOf(obstacles);
  const InflatedGrid map(grid, GoalArea(kWorkspace), inflation(), Eigen::Vector2d(start.x, start.y));
  EXPECT_EQ(map.cellAt({start.x, start.y}), InflatedGrid::Cell::Inflated);
  GridPlanner planner;
  const PlanResult r = planner.plan(map, start, goal);
  ASSERT_TRUE(r.planned()) << r.message;
  EXPECT_NEAR(r.length, 0.55, 1e-9);
  // It may not drive along the box, nor towards it.
  EXPECT_EQ(planner.plan(map, start, {0.35, 1.85, 0.0}).status, PlanResult::Status::GoalInInflation);
  EXPECT_EQ(planner.plan(map, start, {0.2, 1.85, 0.0}).status, PlanResult::Status::GoalInInflation);
  // A turn on the spot, and a goal within half a cell (the robot nudged off it), there: its
  // two ends, the goal's heading at the second.
  for (const Pose2D& spot : {Pose2D{0.0, 1.85, 1.0}, Pose2D{0.002, 1.841, 0.0}}) {
    const PlanResult turn = planner.plan(map, start, spot);
    ASSERT_TRUE(turn.planned()) << turn.message;
    ASSERT_EQ(turn.path.size(), 2u);
    EXPECT_DOUBLE_EQ(turn.path.back().x, spot.x);
    EXPECT_DOUBLE_EQ(turn.path.back().y, spot.y);
    EXPECT_DOUBLE_EQ(turn.path.back().yaw, spot.yaw);
  }
  // Farther within the inflation, still refused.
  EXPECT_EQ(planner.plan(map, start, {0.0, 1.835, 0.0}).status, PlanResult::Status::GoalInInflation);
  const PlanResult along = planner.plan(map, start, {0.65, 1.55, 0.0});
  ASSERT_TRUE(along.planned()) << along.message;
  // On the way out it never comes closer to the box than it started (within the cells' rounding).
  const double at_start = map.clearanceAt({start.x, start.y});
  for (std::size_t k = 1; k < along.path.size(); ++k) {
    const Eigen::Vector2d a(along.path[k - 1].x, along.path[k - 1].y), b(along.path[k].x, along.path[k].y);
    for (int m = 0; m <= 100; ++m) EXPECT_GE(map.clearanceAt(a + (b - a) * (m / 100.0)), at_start - 0.005);
  }
}

TEST(GridPlanner, ARobotAtTheEdgeOfAFreeCellCanLeaveIt) {
  // The clearance is interpolated between cell centres: near a box, a free cell (its centre
  // clear) holds points that are not. A robot standing on one plans out of it, and to a goal
  // at its cell's centre.
  const std::vector<Polygon> obstacles{planner_maps::box(0.0, 2.0, 0.6, 0.1)};
  const OccupancyGrid grid = mapOf(obstacles);
  // The URDF's footprint: the threshold (0.2325 m) lies between two cell centres' clearances
  // along the box (0.22, 0.24 m) nearer the larger, so the cell of 0.24 m is free at its centre
  // and short of the threshold at its edge towards the box.
  InflationOptions options = inflation();
  options.robot_radius = 0.1725;
  const InflatedGrid plain(grid, GoalArea(kWorkspace), options);
  std::optional<Eigen::Vector2d> edge;
  for (double y = 1.85; y > 1.6 && !edge; y -= 0.0005) {
    const Eigen::Vector2d p(0.0013, y);
    if (plain.cellAt(p) == InflatedGrid::Cell::Free && !plain.pointFree(p, false)) edge = p;
  }
  ASSERT_TRUE(edge) << "no point of a free cell short of the threshold";
  const Eigen::Vector2i cell = grid.geometry().cellOf(*edge);
  const Eigen::Vector2d centre = grid.geometry().centre(cell.x(), cell.y());
  ASSERT_TRUE(plain.pointFree(centre, false));
  const Pose2D start{edge->x(), edge->y(), 0.0};
  const InflatedGrid map(grid, GoalArea(kWorkspace), options, *edge);
  GridPlanner planner;
  for (const Pose2D& goal : {Pose2D{centre.x(), centre.y(), 0.5}, Pose2D{0.0, 1.3, 0.0}, Pose2D{0.6, 1.6, 0.0}}) {
    const PlanResult r = planner.plan(map, start, goal);
    ASSERT_TRUE(r.planned()) << r.message << " to " << goal.x << " " << goal.y;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_DOUBLE_EQ(r.path.back().x, goal.x);
    EXPECT_DOUBLE_EQ(r.path.back().y, goal.y);
  }
}

TEST(GridPlanner, TheViewsEdgeDoesNotShrinkTheWorkspace) {
  // The camera sees y <= 2.5 only; the grid reads unknown beyond, and stops at y = 2.7.
  omni_control::GridGeometry geo;
  geo.origin = {-0.9, 0.8};
  geo.width = 90;
  geo.height = 95;
  OccupancyGrid grid(geo, OccupancyGrid::kFree);
  for (int cy = 85; cy < 95; ++cy)
    for (int cx = 0; cx < 90; ++cx) grid.set(cx, cy, OccupancyGrid::kUnknown);
  GoalArea area(kWorkspace);
  ASSERT_EQ(area.setFootprint({{-1.0, 0.5}, {1.0, 0.5}, {1.0, 2.5}, {-1.0, 2.5}}), "");
  GridPlanner planner;
  // Right at the view's edge, along it: free, not inflated.
  const PlanResult r = planner.plan(grid, area, inflation(), {-0.6, 2.48, 0.0}, {0.6, 2.49, 0.0});
  ASSERT_TRUE(r.planned()) << r.message;
  EXPECT_EQ(r.path.size(), 2u);
  // Beyond it is outside the allowed area.
  EXPECT_EQ(planner.plan(grid, area, inflation(), {0.0, 2.0, 0.0}, {0.0, 2.6, 0.0}).status,
            PlanResult::Status::GoalOutsideArea);
  // Without the footprint the same unknown cells are in view: inflated.
  EXPECT_EQ(planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.0, 1.5, 0.0}, {0.0, 2.4, 0.0}).status,
            PlanResult::Status::GoalInInflation);
  // And the area beyond the grid, with no footprint known, is open floor.
  OccupancyGrid small(geo, OccupancyGrid::kFree);
  const PlanResult beyond = planner.plan(small, GoalArea(kWorkspace), inflation(), {0.0, 1.5, 0.0}, {0.0, 2.95, 0.0});
  EXPECT_TRUE(beyond.planned()) << beyond.message;
}

TEST(GridPlanner, PathsStayInsideANonConvexArea) {
  // An L: the lower band and the left column; the goal round the inner corner.
  const Workspace ell({{-0.7, 1.0}, {0.7, 1.0}, {0.7, 1.6}, {-0.1, 1.6}, {-0.1, 3.0}, {-0.7, 3.0}});
  GridPlanner planner;
  const PlanResult r = planner.plan(mapOf({}), GoalArea(ell), inflation(), {0.6, 1.1, 0.0}, {-0.6, 2.9, 0.0});
  ASSERT_TRUE(r.planned()) << r.message;
  EXPECT_GE(r.path.size(), 3u);
  for (std::size_t k = 1; k < r.path.size(); ++k)
    for (int m = 0; m <= 200; ++m) {
      const Eigen::Vector2d p = Eigen::Vector2d(r.path[k - 1].x, r.path[k - 1].y) * (1 - m / 200.0) +
                                Eigen::Vector2d(r.path[k].x, r.path[k].y) * (m / 200.0);
      ASSERT_GE(ell.signedDistance(p), -1e-6) << p.transpose();
    }
  // Taut round the corner (-0.1, 1.6): the shortest path bends there.
  const double best = (Eigen::Vector2d(0.6, 1.1) - Eigen::Vector2d(-0.1, 1.6)).norm() +
                      (Eigen::Vector2d(-0.6, 2.9) - Eigen::Vector2d(-0.1, 1.6)).norm();
  EXPECT_LE(r.length / best, 1.01);
}

TEST(GridPlanner, TheHeadingTurnsTheShortWayAlongTheLength) {
  const std::vector<Polygon> obstacles{planner_maps::box(0.0, 2.0, 0.4, 0.4)};
  GridPlanner planner;
  const Pose2D start{0.05, 1.2, 3.0}, goal{-0.05, 2.8, -3.0};
  const PlanResult r = planner.plan(mapOf(obstacles), GoalArea(kWorkspace), inflation(), start, goal);
  ASSERT_TRUE(r.planned()) << r.message;
  ASSERT_GE(r.path.size(), 3u);
  const double turn = 2.0 * M_PI - 6.0;  // +0.283 through pi
  double travelled = 0.0;
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    if (k > 0) travelled += std::hypot(r.path[k].x - r.path[k - 1].x, r.path[k].y - r.path[k - 1].y);
    const double want = 3.0 + turn * travelled / r.length;
    EXPECT_NEAR(std::remainder(r.path[k].yaw - want, 2.0 * M_PI), 0.0, 1e-9) << k;
  }
  EXPECT_DOUBLE_EQ(r.path.front().yaw, 3.0);
  EXPECT_DOUBLE_EQ(r.path.back().yaw, -3.0);
  // The trajectory layer takes it as it is: the corners as waypoints, stopping at the sharp ones.
  std::vector<PathWaypoint> waypoints;
  for (std::size_t k = 1; k < r.path.size(); ++k) waypoints.push_back({r.path[k], 0.0});
  PathLimits limits;
  const PathTrajectory trajectory(r.path.front(), waypoints, limits);
  // Gentle turns (under corner_angle) are rounded, a little shorter.
  EXPECT_NEAR(trajectory.length(), r.length, 1e-3);
  // Densified: the same corners, with poses between them.
  GridPlanner dense({0.1});
  const PlanResult d = dense.plan(mapOf(obstacles), GoalArea(kWorkspace), inflation(), start, goal);
  ASSERT_TRUE(d.planned());
  EXPECT_NEAR(d.length, r.length, 1e-9);
  EXPECT_GT(d.path.size(), r.path.size() + 10);
}

TEST(GridPlanner, RefusesNonFiniteInput) {
  GridPlanner planner;
  EXPECT_EQ(planner.plan(mapOf({}), GoalArea(kWorkspace), inflation(), {NAN, 1.2, 0.0}, {0.0, 2.0, 0.0}).status,
            PlanResult::Status::InvalidInput);
  const PlanResult r = planner.plan(mapOf({}), GoalArea(kWorkspace), inflation(), {0.0, 1.2, 0.0}, {0.0, 2.0, INFINITY});
  EXPECT_EQ(r.status, PlanResult::Status::InvalidInput);
  EXPECT_EQ(r.message, "the goal has a non-finite value");
}

TEST(GridPlanner, ReusedAcrossPlansGivesTheSameAnswer) {
  const std::vector<Polygon> obstacles{planner_maps::box(0.2, 1.6, 0.25, 0.25), planner_maps::disc(-0.3, 2.3, 0.12)};
  const OccupancyGrid grid = mapOf(obstacles);
  GridPlanner planner;
  const PlanResult first = planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.2, 1.1, 0.0}, {-0.3, 2.9, 0.0});
  ASSERT_TRUE(first.planned());
  for (int k = 0; k < 5; ++k) {
    const PlanResult again = planner.plan(grid, GoalArea(kWorkspace), inflation(), {0.2, 1.1, 0.0}, {-0.3, 2.9, 0.0});
    EXPECT_DOUBLE_EQ(again.length, first.length);
  }
}

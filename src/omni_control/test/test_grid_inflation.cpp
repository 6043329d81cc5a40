#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "omni_control/grid_inflation.hpp"
#include "omni_control/robot_footprint.hpp"
#include "omni_description/urdf_geometry.hpp"

using namespace omni_control;

namespace {

GridGeometry geometry(int width = 50, int height = 50) {
  GridGeometry geo;
  geo.resolution = 0.02;
  geo.origin = {0.0, 0.0};
  geo.width = width;
  geo.height = height;
  return geo;
}

const GoalArea kArea(Workspace::rectangle(0.0, 1.0, 0.0, 1.0));

// The map's index of the grid's cell (the map's domain may be larger).
int at(const InflatedGrid& map, const OccupancyGrid& grid, int cx, int cy) {
  return map.indexOf(grid.geometry().centre(cx, cy));
}

}  // namespace

TEST(RobotFootprint, FromTheUrdf) {
  std::ifstream in(OMNI_URDF_PATH);
  std::stringstream urdf;
  urdf << in.rdbuf();
  ASSERT_FALSE(urdf.str().empty()) << OMNI_URDF_PATH;
  const auto model = omni_description::simModelFromUrdf(urdf.str(), omni_description::defaultWheelJoints());
  // The wheels stand out of the 0.13 m chassis: hubs 0.15 m out, 0.03 m wide, 0.05 m in radius,
  // so their outer corners reach hypot(0.165, 0.05) from the centre.
  EXPECT_NEAR(footprintRadius(model), std::hypot(0.15 + 0.015, 0.05), 1e-6);
  EXPECT_GT(footprintRadius(model), 0.165);
}

TEST(RobotFootprint, ChassisAloneAndAVerticalAxle) {
  omni_description::SimRobotModel model;
  model.body_radius = 0.2;
  EXPECT_DOUBLE_EQ(footprintRadius(model), 0.2);
  omni_description::SimWheel caster;
  caster.hub = {0.1, 0.0, 0.0};
  caster.axle = {0.0, 0.0, 1.0};
  caster.radius = 0.15;
  model.wheels.push_back(caster);
  EXPECT_DOUBLE_EQ(footprintRadius(model), 0.25);
}

TEST(GridInflation, OccupiedAndUnknownCellsAreInflatedAlike) {
  OccupancyGrid grid(geometry(), OccupancyGrid::kFree);
  grid.set(10, 25, OccupancyGrid::kOccupied);
  grid.set(40, 25, OccupancyGrid::kUnknown);
  InflationOptions options;
  options.robot_radius = 0.1;
  options.safety_margin = 0.05;
  const InflatedGrid map(grid, kArea, options);
  EXPECT_DOUBLE_EQ(map.clearanceThreshold(), 0.16);
  EXPECT_EQ(map.cell(at(map, grid, 10, 25)), InflatedGrid::Cell::Occupied);
  EXPECT_EQ(map.cell(at(map, grid, 40, 25)), InflatedGrid::Cell::Unknown);
  for (int centre : {10, 40}) {
    EXPECT_EQ(map.cell(at(map, grid, centre + 7, 25)), InflatedGrid::Cell::Inflated);      // 0.14 m
    EXPECT_EQ(map.cell(at(map, grid, centre - 5, 25 + 5)), InflatedGrid::Cell::Inflated);  // 0.141 m
    EXPECT_EQ(map.cell(at(map, grid, centre, 25 + 9)), InflatedGrid::Cell::Free);          // 0.18 m
    EXPECT_NEAR(map.clearance(at(map, grid, centre + 3, 25 + 4)), 0.1, 1e-12);
  }
  // Allowed unknown floor is plain floor.
  options.unknown_traversable = true;
  const InflatedGrid open(grid, kArea, options);
  EXPECT_EQ(open.cell(at(open, grid, 40, 25)), InflatedGrid::Cell::Free);
  EXPECT_EQ(open.cell(at(open, grid, 40 + 7, 25)), InflatedGrid::Cell::Free);
  EXPECT_EQ(open.cell(at(open, grid, 10 + 7, 25)), InflatedGrid::Cell::Inflated);
}

TEST(GridInflation, AnEdgeMarginBelowTheThresholdIsNotInflated) {
  // omni_vision's obstacle map publishes an obstacle's edge margin at 50: not free, but below the
  // occupied threshold (65, map_server's), so the inflation is measured from the obstacle itself.
  OccupancyGrid grid(geometry(), OccupancyGrid::kFree);
  grid.set(10, 25, OccupancyGrid::kOccupied);
  grid.set(11, 25, 50);
  grid.set(40, 25, 65);
  InflationOptions options;
  options.robot_radius = 0.1;
  options.safety_margin = 0.05;
  const InflatedGrid map(grid, kArea, options);
  EXPECT_EQ(map.cell(at(map, grid, 40, 25)), InflatedGrid::Cell::Occupied);
  EXPECT_NE(map.cell(at(map, grid, 11, 25)), InflatedGrid::Cell::Occupied);
  EXPECT_NEAR(map.clearance(at(map, grid, 11 + 3, 25 + 4)), std::hypot(0.08, 0.08), 1e-12);
  EXPECT_EQ(map.cell(at(map, grid, 10 + 8, 25)), InflatedGrid::Cell::Inflated);  // 0.16 m from the obstacle
  EXPECT_EQ(map.cell(at(map, grid, 10 + 9, 25)), InflatedGrid::Cell::Free);      // 0.18 m
  // A map whose every not-free cell is an obstacle: the threshold down to 50 blocks the margin.
  options.occupied_threshold = 50;
  const InflatedGrid strict(grid, kArea, options);
  EXPECT_EQ(strict.cell(at(strict, grid, 11, 25)), InflatedGrid::Cell::Occupied);
  EXPECT_EQ(strict.cell(at(strict, grid, 10 + 9, 25)), InflatedGrid::Cell::Inflated);
}

TEST(GridInflation, ClearanceIsTheExactDistance) {
  OccupancyGrid grid(geometry(), OccupancyGrid::kFree);
  grid.set(3, 4, OccupancyGrid::kOccupied);
  grid.set(30, 41, OccupancyGrid::kOccupied);
  const InflatedGrid map(grid, kArea, InflationOptions{});
  const GridGeometry& geo = map.geometry();
  for (int i = 0; i < geo.cellCount(); ++i) {
    const Eigen::Vector2d c = geo.centre(i);
    const double want =
        std::min((c - grid.geometry().centre(3, 4)).norm(), (c - grid.geometry().centre(30, 41)).norm());
    ASSERT_NEAR(map.clearance(i), want, 1e-9) << i;
  }
  EXPECT_TRUE(std::isinf(InflatedGrid(OccupancyGrid(geometry(), OccupancyGrid::kFree), kArea, {}).clearance(0)));
}

TEST(GridInflation, OutOfViewCellsBlockNothing) {
  // Unknown everywhere; the camera sees x <= 0.5 of it, and the grid covers y <= 0.8 only.
  OccupancyGrid grid(geometry(50, 40), OccupancyGrid::kUnknown);
  for (int cy = 0; cy < 40; ++cy)
    for (int cx = 0; cx < 25; ++cx) grid.set(cx, cy, OccupancyGrid::kFree);
  GoalArea area(Workspace::rectangle(0.0, 1.0, 0.0, 1.0));
  ASSERT_EQ(area.setFootprint({{-0.5, -0.5}, {0.5, -0.5}, {0.5, 1.5}, {-0.5, 1.5}}), "");
  const InflatedGrid map(grid, area, InflationOptions{});
  // The domain covers the area.
  EXPECT_GE(map.geometry().height, 50);
  EXPECT_TRUE(map.pointFree({0.49, 0.3}));
  EXPECT_TRUE(map.pointFree({0.5, 0.95}));   // on the footprint's edge, beyond the grid
  EXPECT_FALSE(map.pointFree({0.52, 0.3}));  // outside the footprint
  EXPECT_EQ(map.cellAt({0.55, 0.3}), InflatedGrid::Cell::OutsideArea);
  // Without the footprint, the grid's unknown half is in view: inflated.
  const InflatedGrid seen(grid, GoalArea(Workspace::rectangle(0.0, 1.0, 0.0, 1.0)), InflationOptions{});
  EXPECT_EQ(seen.cellAt({0.49, 0.3}), InflatedGrid::Cell::Inflated);
  EXPECT_EQ(seen.cellAt({0.6, 0.3}), InflatedGrid::Cell::Unknown);
  EXPECT_EQ(seen.cellAt({0.6, 0.95}), InflatedGrid::Cell::Inflated);  // beyond the grid: out of view, not blocking
}

TEST(GridInflation, TheRobotsFootprintIsCleared) {
  OccupancyGrid grid(geometry(), OccupancyGrid::kFree);
  const Eigen::Vector2d robot(0.5, 0.5);
  for (int cy = 0; cy < 50; ++cy)
    for (int cx = 0; cx < 50; ++cx)
      if ((grid.geometry().centre(cx, cy) - robot).norm() < 0.15) grid.set(cx, cy, OccupancyGrid::kUnknown);
  InflationOptions options;
  options.robot_radius = 0.15;
  const InflatedGrid map(grid, kArea, options, robot);
  EXPECT_TRUE(std::isinf(map.clearance(map.indexOf(robot))));
  EXPECT_EQ(map.cellAt(robot), InflatedGrid::Cell::Free);
  // Without the robot the same cells block.
  const InflatedGrid blind(grid, kArea, options);
  EXPECT_EQ(blind.cellAt(robot), InflatedGrid::Cell::Unknown);
}

TEST(GridInflation, EscapeRegionLeadsOutOfTheInflation) {
  OccupancyGrid grid(geometry(), OccupancyGrid::kFree);
  for (int cx = 0; cx < 50; ++cx) grid.set(cx, 30, OccupancyGrid::kOccupied);  // a wall at y = 0.61
  InflationOptions options;
  options.robot_radius = 0.05;
  options.safety_margin = 0.1;
  const Eigen::Vector2d robot(0.51, 0.53);  // 0.08 m from the wall's centres, 0.16 needed
  const InflatedGrid map(grid, kArea, options, robot);
  EXPECT_EQ(map.cellAt(robot), InflatedGrid::Cell::Inflated);
  EXPECT_TRUE(map.pointFree(robot));
  EXPECT_FALSE(map.pointFree(robot, false));
  EXPECT_TRUE(map.segmentFree(robot, {0.51, 0.3}));   // away from the wall
  EXPECT_TRUE(map.segmentFree(robot, {0.2, 0.53}));   // along it, no closer
  EXPECT_FALSE(map.segmentFree(robot, {0.51, 0.56}));  // towards it
  EXPECT_FALSE(map.segmentFree({0.2, 0.3}, {0.2, 0.57}));  // into the inflation elsewhere: no
}

TEST(GridInflation, CostmapAndValidation) {
  OccupancyGrid grid(geometry(), OccupancyGrid::kFree);
  grid.set(25, 25, OccupancyGrid::kOccupied);
  const InflatedGrid map(grid, GoalArea(Workspace::rectangle(0.1, 0.9, 0.1, 0.9)), InflationOptions{});
  const auto cost = map.costmap();
  const GridGeometry& geo = map.geometry();
  ASSERT_EQ(cost.size(), static_cast<std::size_t>(geo.cellCount()));
  EXPECT_EQ(cost[map.indexOf({0.51, 0.51})], 100);
  EXPECT_EQ(cost[map.indexOf({0.6, 0.51})], 99);
  EXPECT_EQ(cost[map.indexOf({0.85, 0.85})], 0);
  EXPECT_EQ(cost[map.indexOf({0.05, 0.5})], -1);
  InflationOptions bad;
  bad.safety_margin = -0.1;
  EXPECT_THROW(InflatedGrid(grid, kArea, bad), std::invalid_argument);
  EXPECT_NE(validate(bad).find("safety_margin"), std::string::npos);
  EXPECT_THROW(OccupancyGrid(geometry(), std::vector<std::int8_t>(3, 0)), std::invalid_argument);
}

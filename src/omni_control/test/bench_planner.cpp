// Planning time of the global planner (Lazy Theta*) beside the named baseline, plain
// 8-connected A* over the same inflated grid, on the default workspace at 0.02 m (the grid
// 0.2 m wider all round: 90 x 120 cells) and on a camera-sized grid of 3 x 3 m. The
// requirement is <= 20 ms per plan, inflation included.
#include <benchmark/benchmark.h>

#include <random>

#include "grid_astar.hpp"
#include "omni_control/grid_planner.hpp"
#include "planner_maps.hpp"

namespace {

using namespace omni_control;
using planner_maps::Polygon;

const Workspace kWorkspace = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0);

InflationOptions inflation() {
  InflationOptions o;
  o.robot_radius = 0.165;
  o.safety_margin = 0.05;
  return o;
}

struct Case {
  std::vector<Polygon> obstacles;
  Pose2D start, goal;
};

// 0: the demo's box between the seed line's ends; 1: a slalom of three boxes across the
// workspace, corner to corner; 2: a cluttered seeded layout.
Case scene(int which) {
  switch (which) {
    case 0:
      return {{planner_maps::box(0.2, 1.6, 0.25, 0.25)}, {0.2, 1.1, 0.0}, {0.25, 2.2, 0.0}};
    case 1:
      return {{planner_maps::box(-0.3, 1.35, 0.8, 0.1), planner_maps::box(0.3, 2.0, 0.8, 0.1),
               planner_maps::box(-0.3, 2.65, 0.8, 0.1)},
              {-0.6, 1.05, 0.0}, {0.6, 2.95, 1.0}};
    default: {
      Case c{{planner_maps::box(0.05, 1.5, 0.3, 0.2), planner_maps::disc(-0.45, 2.0, 0.1),
              planner_maps::box(0.45, 2.2, 0.2, 0.3, 0.5), planner_maps::disc(0.15, 2.65, 0.08),
              planner_maps::box(-0.55, 1.25, 0.1, 0.1)},
             {0.6, 1.05, 0.0}, {-0.6, 2.95, 0.0}};
      return c;
    }
  }
}

OccupancyGrid gridFor(const Case& c, bool camera_sized) {
  return camera_sized ? planner_maps::rasterise(c.obstacles, -1.5, 0.5, 1.5, 3.5)
                      : planner_maps::rasterise(c.obstacles, -0.9, 0.8, 0.9, 3.2);
}

void BM_Baseline_AStar8(benchmark::State& state) {
  const Case c = scene(static_cast<int>(state.range(0)));
  const OccupancyGrid grid = gridFor(c, state.range(1) != 0);
  double length = 0.0;
  std::size_t expansions = 0;
  for (auto _ : state) {
    const InflatedGrid map(grid, GoalArea(kWorkspace), inflation(), Eigen::Vector2d(c.start.x, c.start.y));
    const auto path = grid_astar::plan(map, {c.start.x, c.start.y}, {c.goal.x, c.goal.y}, &expansions);
    length = grid_astar::length(path);
    benchmark::DoNotOptimize(path.data());
  }
  if (length == 0.0) state.SkipWithError("no path");
  state.counters["length_m"] = length;
  state.counters["expansions"] = static_cast<double>(expansions);
}

void BM_LazyThetaStar(benchmark::State& state) {
  const Case c = scene(static_cast<int>(state.range(0)));
  const OccupancyGrid grid = gridFor(c, state.range(1) != 0);
  GridPlanner planner;
  PlanResult result;
  for (auto _ : state) {
    result = planner.plan(grid, GoalArea(kWorkspace), inflation(), c.start, c.goal);
    benchmark::DoNotOptimize(result.path.data());
  }
  if (!result.planned()) state.SkipWithError(result.message.c_str());
  state.counters["length_m"] = result.length;
  state.counters["expansions"] = static_cast<double>(result.expansions);
  state.counters["corners"] = static_cast<double>(result.path.size());
}

// The inflation alone (the distance transform and the area), part of both above.
void BM_Inflation(benchmark::State& state) {
  const Case c = scene(static_cast<int>(state.range(0)));
  const OccupancyGrid grid = gridFor(c, state.range(1) != 0);
  for (auto _ : state) {
    const InflatedGrid map(grid, GoalArea(kWorkspace), inflation(), Eigen::Vector2d(c.start.x, c.start.y));
    benchmark::DoNotOptimize(map.clearance(0));
  }
}

}  // namespace

// Arguments: {scene, camera-sized grid}.
#define PLANNER_ARGS ->Args({0, 0})->Args({1, 0})->Args({2, 0})->Args({2, 1})->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Baseline_AStar8) PLANNER_ARGS;
BENCHMARK(BM_LazyThetaStar) PLANNER_ARGS;
BENCHMARK(BM_Inflation) PLANNER_ARGS;

BENCHMARK_MAIN();

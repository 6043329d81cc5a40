// Planning time of a path trajectory through 50 waypoints, beside the named baseline: one
// straight LineTrajectory (today's goal). The requirement is <= 1 ms for 50 waypoints.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "omni_control/path_trajectory.hpp"
#include "omni_control/trajectory.hpp"

namespace {
using omni_control::PathWaypoint;

// A winding path of 50 waypoints over about 10 m: sharp and gentle turns, heading changes.
std::vector<PathWaypoint> windingPath() {
  std::vector<PathWaypoint> out;
  for (int i = 1; i <= 50; ++i) {
    const double u = 0.2 * i;
    out.push_back({{u, 0.6 * std::sin(1.3 * u) + ((i % 7) == 0 ? 0.15 : 0.0), 0.4 * std::sin(0.5 * u)}, 0.0});
  }
  return out;
}

void BM_Baseline_LineTrajectory(benchmark::State& state) {
  const omni_control::TrajectoryLimits limits;
  for (auto _ : state) {
    omni_control::LineTrajectory line({0.0, 0.0, 0.0}, {10.0, 0.5, 0.4}, limits);
    benchmark::DoNotOptimize(line.duration());
  }
}

void planPath(benchmark::State& state, const omni_control::PathLimits& limits, const omni_control::PathOptions& options) {
  const auto path = windingPath();
  double duration = 0.0, length = 0.0;
  for (auto _ : state) {
    omni_control::PathTrajectory trajectory({0.0, 0.0, 0.0}, path, limits, options);
    benchmark::DoNotOptimize(trajectory.duration());
    duration = trajectory.duration();
    length = trajectory.length();
  }
  state.counters["path_m"] = length;
  state.counters["duration_s"] = duration;
}

void BM_PathTrajectory50(benchmark::State& state) { planPath(state, {}, {}); }

void BM_PathTrajectory50Blended(benchmark::State& state) {
  omni_control::PathOptions options;
  options.corner_tolerance = 0.05;
  planPath(state, {}, options);
}

void BM_PathTrajectory50Jerk(benchmark::State& state) {
  omni_control::PathLimits limits;
  limits.max_jerk = 3.0;
  planPath(state, limits, {});
}

void BM_PathTrajectory50JerkBlended(benchmark::State& state) {
  omni_control::PathLimits limits;
  limits.max_jerk = 3.0;
  omni_control::PathOptions options;
  options.corner_tolerance = 0.05;
  planPath(state, limits, options);
}

// Sampling the planned trajectory, as a follower would every control cycle.
void BM_PathTrajectoryAt(benchmark::State& state) {
  const omni_control::PathTrajectory trajectory({0.0, 0.0, 0.0}, windingPath(), {});
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(trajectory.at(t));
    t += 0.002;
    if (t > trajectory.duration()) t = 0.0;
  }
}
}  // namespace

BENCHMARK(BM_Baseline_LineTrajectory)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PathTrajectory50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PathTrajectory50Blended)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PathTrajectory50Jerk)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PathTrajectory50JerkBlended)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PathTrajectoryAt)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();

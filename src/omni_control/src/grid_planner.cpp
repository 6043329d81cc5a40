#include "omni_control/grid_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace omni_control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


std::string format(const char* fmt, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

std::string describe(const Pose2D& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, yaw %.3f)", p.x, p.y, p.yaw);
  return buf;
}

}  // namespace

const char* toString(PlanResult::Status status) {
  switch (status) {
    case PlanResult::Status::Planned: return "planned";
    case PlanResult::Status::InvalidInput: return "invalid input";
    case PlanResult::Status::GoalOutsideArea: return "goal outside the area";
    case PlanResult::Status::GoalInObstacle: return "goal in an obstacle";
    case PlanResult::Status::GoalOnUnknown: return "goal on unknown floor";
    case PlanResult::Status::GoalInInflation: return "goal in an obstacle's inflation";
    case PlanResult::Status::NoPath: return "no path";
  }
  return "?";
}

PlanResult GridPlanner::plan(const OccupancyGrid& grid, const GoalArea& area, const InflationOptions& inflation,
                             const Pose2D& start, const Pose2D& goal) {
  if (!std::isfinite(start.x) || !std::isfinite(start.y)) {
    PlanResult result;
    result.message = "the start has a non-finite value";
    return result;
  }
  return plan(InflatedGrid(grid, area, inflation, Eigen::Vector2d(start.x, start.y)), start, goal);
}

PlanResult GridPlanner::plan(const InflatedGrid& map, const Pose2D& start, const Pose2D& goal) {
  PlanResult result;
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw)) {
    result.message = "the start has a non-finite value";
    return result;
  }
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.yaw)) {
    result.message = "the goal has a non-finite value";
    return result;
  }
  if (map.geometry().cellCount() == 0) {
    result.message = "the map is empty";
    return result;
  }
  const Eigen::Vector2d s(start.x, start.y), t(goal.x, goal.y);
  const std::string at = format("the goal (%.3f, %.3f)", goal.x, goal.y);

  // A goal in the inflation is refused even where the robot could drive on its way out; only a
  // turn on the spot there is allowed.
  const bool on_the_spot = (t - s).norm() <= 0.5 * map.geometry().resolution;
  if (!map.pointFree(t, on_the_spot)) {
    const int gi = map.indexOf(t);
    const InflatedGrid::Cell cell = gi < 0 ? InflatedGrid::Cell::OutsideArea : map.cell(gi);
    if (cell == InflatedGrid::Cell::Occupied) {
      result.status = PlanResult::Status::GoalInObstacle;
      result.message = at + " is inside an obstacle";
    } else if (cell == InflatedGrid::Cell::Unknown) {
      result.status = PlanResult::Status::GoalOnUnknown;
      result.message = at + " is on unknown floor: the camera has not seen it free";
    } else if (gi < 0 || map.clearanceAt(t) >= map.clearanceThreshold()) {
      result.status = PlanResult::Status::GoalOutsideArea;
      result.message = at + " is outside the allowed goal area";
    } else {
      result.status = PlanResult::Status::GoalInInflation;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    " is within an obstacle's inflation: %.3f m from it, the robot needs %.3f m (footprint %.3f m "
                    "+ safety margin %.3f m)",
                    std::max(0.0, map.clearanceAt(t) - 0.5 * map.geometry().resolution), map.inflationRadius(),
                    map.options().robot_radius, map.options().safety_margin);
      result.message = at + buf;
    }
    if (result.status != PlanResult::Status::GoalOutsideArea) {
      result.nearest_free = nearestFree(map, start, goal);
      result.message += result.nearest_free ? "; the nearest free pose is " + describe(*result.nearest_free)
                                            : "; no free pose can be reached";
    }
    return result;
  }

  // On the spot the robot stays within half a cell, in its own footprint: no search (the point
  // where it stands may be in the inflation, where no segment is free).
  std::vector<Eigen::Vector2d> corners =
      on_the_spot ? std::vector<Eigen::Vector2d>{s, t} : search(map, s, t, result.expansions);
  if (corners.empty()) {
    result.status = PlanResult::Status::NoPath;
    result.message = "no path from " + format("(%.3f, %.3f)", start.x, start.y) + " to " + at;
    return result;
  }
  corners = shortenPath(map, corners);
  result.status = PlanResult::Status::Planned;
  result.path = withHeading(corners, start.yaw, goal.yaw, options_.densify_spacing);
  result.length = pathLength(result.path);
  return result;
}

std::vector<Eigen::Vector2d> GridPlanner::search(const InflatedGrid& map, const Eigen::Vector2d& s,
                                                 const Eigen::Vector2d& t, std::size_t& expansions) {
  expansions = 0;
  if (map.segmentFree(s, t)) return {s, t};
  const GridGeometry& geo = map.geometry();
  const int n = geo.cellCount(), w = geo.width, h = geo.height;
  const int si = map.indexOf(s), ti = map.indexOf(t);
  if (si < 0 || ti < 0) return {};
  if (si == ti) return {s, t};  // one cell, the goal in it free: the path's two ends
  if (static_cast<int>(g_.size()) != n) {
    g_.assign(n, kInf);
    parent_.assign(n, -1);
    visited_.assign(n, 0);
    closed_.assign(n, 0);
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: forget every stamp
    std::fill(visited_.begin(), visited_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    generation_ = 1;
  }
  auto pos = [&](int i) -> Eigen::Vector2d { return i == si ? s : i == ti ? t : geo.centre(i); };
  auto gOf = [&](int i) { return visited_[i] == generation_ ? g_[i] : kInf; };
  auto isClosed = [&](int i) { return closed_[i] == generation_; };
  auto heuristic = [&](int i) { return (t - pos(i)).norm(); };

  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  visited_[si] = generation_;
  g_[si] = 0.0;
  parent_[si] = si;
  open.push({heuristic(si), si});

  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool reached = false;
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (isClosed(i) || f > g_[i] + heuristic(i) + 1e-9) continue;  // stale
    ++expansions;
    const int cx = i % w, cy = i / w;
    // Lazy Theta*: the parent was assumed visible; if it is not, fall back on the best
    // closed neighbour (the one this cell was reached from is one).
    const int p = parent_[i];
    if (p != i && !map.segmentFree(pos(p), pos(i))) {
      double best = kInf;
      int best_parent = -1;
      for (int k = 0; k < 8; ++k) {
        const int nx = cx + kDx[k], ny = cy + kDy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int j = ny * w + nx;
        if (!isClosed(j)) continue;
        const double c = g_[j] + (pos(j) - pos(i)).norm();
        if (c < best && map.segmentFree(pos(j), pos(i))) {
          best = c;
          best_parent = j;
        }
      }
      if (best_parent < 0) continue;  // cannot happen with a consistent map; drop the cell
      g_[i] = best;
      parent_[i] = best_parent;
    }
    if (i == ti) {
      reached = true;
      break;
    }
    closed_[i] = generation_;
    const int pi = parent_[i];
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int j = ny * w + nx;
      if (isClosed(j) || !(map.traversable(j) || j == ti)) continue;
      const double c = g_[pi] + (pos(pi) - pos(j)).norm();
      if (c >= gOf(j)) continue;
      if (!map.segmentFree(pos(i), pos(j))) continue;  // the grid step itself must be free
      visited_[j] = generation_;
      g_[j] = c;
      parent_[j] = pi;
      open.push({c + heuristic(j), j});
    }
  }
  if (!reached) return {};
  std::vector<Eigen::Vector2d> out;
  for (int i = ti;; i = parent_[i]) {
    out.push_back(pos(i));
    if (i == si) break;
    if (out.size() > static_cast<std::size_t>(n)) return {};  // a cycle would be a bug; refuse safely
  }
  std::reverse(out.begin(), out.end());
  return out;
}

std::optional<Pose2D> GridPlanner::nearestFree(const InflatedGrid& map, const Pose2D& start, const Pose2D& goal) {
  const GridGeometry& geo = map.geometry();
  const int n = geo.cellCount(), w = geo.width, h = geo.height;
  const Eigen::Vector2d t(goal.x, goal.y);
  // The cells the robot can reach (8-connected through traversable cells), then the free one nearest the goal.
  std::vector<std::uint8_t> reached(n, 0);
  const int si = map.indexOf({start.x, start.y});
  std::vector<int> stack;
  if (si >= 0) {
    reached[si] = 1;
    stack.push_back(si);
  }
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int cx = i % w, cy = i / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, ny = cy + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int j = ny * w + nx;
        if (reached[j] || !map.traversable(j)) continue;
        reached[j] = 1;
        stack.push_back(j);
      }
  }
  double best = kInf;
  int best_i = -1;
  for (int i = 0; i < n; ++i) {
    if (!reached[i] || map.cell(i) != InflatedGrid::Cell::Free) continue;
    const double d = (geo.centre(i) - t).squaredNorm();
    if (d < best) {
      best = d;
      best_i = i;
    }
  }
  if (best_i < 0) return std::nullopt;
  const Eigen::Vector2d c = geo.centre(best_i);
  return Pose2D{c.x(), c.y(), goal.yaw};
}

std::vector<Eigen::Vector2d> shortenPath(const InflatedGrid& map, const std::vector<Eigen::Vector2d>& points) {
  if (points.size() <= 2) return points;
  std::vector<Eigen::Vector2d> out{points.front()};
  std::size_t i = 0;
  while (i + 1 < points.size()) {
    // The farthest vertex still in sight of vertex i (the next one always is).
    std::size_t j = points.size() - 1;
    while (j > i + 1 && !map.segmentFree(points[i], points[j])) --j;
    out.push_back(points[j]);
    i = j;
  }
  return out;
}

std::vector<Pose2D> withHeading(const std::vector<Eigen::Vector2d>& points, double start_yaw, double goal_yaw,
                                double spacing) {
  std::vector<Eigen::Vector2d> dense;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k > 0 && spacing > 0.0) {
      const Eigen::Vector2d a = points[k - 1], b = points[k];
      const int pieces = static_cast<int>(std::ceil((b - a).norm() / spacing));
      for (int m = 1; m < pieces; ++m) dense.push_back(a + (b - a) * (static_cast<double>(m) / pieces));
    }
    dense.push_back(points[k]);
  }
  double total = 0.0;
  for (std::size_t k = 1; k < dense.size(); ++k) total += (dense[k] - dense[k - 1]).norm();
  const double turn = wrapAngle(goal_yaw - start_yaw);
  std::vector<Pose2D> out;
  double travelled = 0.0;
  for (std::size_t k = 0; k < dense.size(); ++k) {
    if (k > 0) travelled += (dense[k] - dense[k - 1]).norm();
    const double share = total > 0.0 ? travelled / total : 1.0;
    out.push_back({dense[k].x(), dense[k].y(), wrapAngle(start_yaw + turn * share)});
  }
  if (!out.empty()) {
    out.front().yaw = wrapAngle(start_yaw);
    out.back().yaw = wrapAngle(goal_yaw);
  }
  return out;
}

double pathLength(const std::vector<Pose2D>& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
  return length;
}

}  // namespace omni_control

// Plain 8-connected A* over the same inflated grid, as the planner's baseline: paths through
// the cell centres, no corner cutting past a blocked orthogonal neighbour.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

#include <Eigen/Core>

#include "omni_control/grid_inflation.hpp"

namespace grid_astar {

// Start, the cell centres between, goal; empty when there is no path.
inline std::vector<Eigen::Vector2d> plan(const omni_control::InflatedGrid& map, const Eigen::Vector2d& s,
                                         const Eigen::Vector2d& t, std::size_t* expansions = nullptr) {
  const auto& geo = map.geometry();
  const int w = geo.width, h = geo.height, n = geo.cellCount();
  const int si = map.indexOf(s), ti = map.indexOf(t);
  if (si < 0 || ti < 0) return {};
  auto octile = [&](int i) {
    const double dx = std::abs(i % w - ti % w), dy = std::abs(i / w - ti / w);
    return geo.resolution * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  auto open_cell = [&](int cx, int cy) {
    if (cx < 0 || cy < 0 || cx >= w || cy >= h) return false;
    const int j = cy * w + cx;
    return j == ti || map.traversable(j);
  };
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g[si] = 0.0;
  open.push({octile(si), si});
  std::size_t count = 0;
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    ++count;
    if (i == ti) break;
    const int cx = i % w, cy = i / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !open_cell(cx + dx, cy + dy)) continue;
        if (dx != 0 && dy != 0 && !(open_cell(cx + dx, cy) && open_cell(cx, cy + dy))) continue;
        const int j = (cy + dy) * w + cx + dx;
        const double c = g[i] + geo.resolution * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (closed[j] || c >= g[j]) continue;
        g[j] = c;
        parent[j] = i;
        open.push({c + octile(j), j});
      }
  }
  if (expansions) *expansions = count;
  if (!closed[ti]) return {};
  std::vector<Eigen::Vector2d> out{t};
  for (int i = parent[ti]; i >= 0 && i != si; i = parent[i]) out.push_back(geo.centre(i));
  out.push_back(s);
  return {out.rbegin(), out.rend()};
}

inline double length(const std::vector<Eigen::Vector2d>& path) {
  double l = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) l += (path[k] - path[k - 1]).norm();
  return l;
}

}  // namespace grid_astar

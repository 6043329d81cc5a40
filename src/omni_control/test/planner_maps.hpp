// Polygonal test maps for the planner: convex obstacles rasterised into an occupancy grid, and
// the exact shortest path among the same obstacles grown by the inflation radius (a
// visibility graph), to judge the planner's paths against.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "omni_control/goal_validation.hpp"
#include "omni_control/occupancy_grid.hpp"

namespace planner_maps {

using Polygon = std::vector<Eigen::Vector2d>;  // convex, counter-clockwise

inline Polygon box(double cx, double cy, double sx, double sy, double yaw = 0.0) {
  Polygon out;
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (auto [u, v] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}})
    out.push_back({cx + c * u * sx - s * v * sy, cy + s * u * sx + c * v * sy});
  return out;
}

inline Polygon disc(double cx, double cy, double r, int sides = 32) {
  Polygon out;
  for (int k = 0; k < sides; ++k)
    out.push_back({cx + r * std::cos(2.0 * M_PI * k / sides), cy + r * std::sin(2.0 * M_PI * k / sides)});
  return out;
}

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Andrew's monotone chain, counter-clockwise.
inline Polygon convexHull(Polygon pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  Polygon hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i - 1] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The polygon grown by r (Minkowski sum with a disc), its arcs replaced by the tangents of a
// circumscribed `sides`-gon: never smaller than the true sum, and paths round it at most
// 1/cos(pi/sides) - 1 longer (0.2 % for 48 sides).
inline Polygon grow(const Polygon& p, double r, int sides = 48) {
  Polygon pts;
  const double rr = r / std::cos(M_PI / sides);
  for (const auto& v : p)
    for (int k = 0; k < sides; ++k)
      pts.push_back(v + rr * Eigen::Vector2d(std::cos(2.0 * M_PI * (k + 0.5) / sides), std::sin(2.0 * M_PI * (k + 0.5) / sides)));
  return convexHull(pts);
}

// The grid over [x0, x1] x [y0, y1], free, with every cell whose centre lies inside a polygon occupied.
inline omni_control::OccupancyGrid rasterise(const std::vector<Polygon>& obstacles, double x0, double y0, double x1,
                                             double y1, double res = 0.02) {
  omni_control::GridGeometry geo;
  geo.resolution = res;
  geo.origin = {x0, y0};
  geo.width = static_cast<int>(std::lround((x1 - x0) / res));
  geo.height = static_cast<int>(std::lround((y1 - y0) / res));
  omni_control::OccupancyGrid grid(geo, omni_control::OccupancyGrid::kFree);
  for (const auto& poly : obstacles) {
    const omni_control::Workspace shape(poly);
    for (int cy = 0; cy < geo.height; ++cy)
      for (int cx = 0; cx < geo.width; ++cx)
        if (shape.signedDistance(geo.centre(cx, cy)) >= 0.0) grid.set(cx, cy, omni_control::OccupancyGrid::kOccupied);
  }
  return grid;
}

// Whether the segment a-b passes through the interior of convex `poly` (deeper than eps).
inline bool crossesInterior(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon& poly, double eps = 1e-7) {
  double t0 = 0.0, t1 = 1.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d v = poly[i], e = poly[(i + 1) % poly.size()] - v;
    const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward
    const double num = n.dot(a - v) + eps, den = n.dot(b - a);
    if (std::abs(den) < 1e-15) {
      if (num > 0.0) return false;
      continue;
    }
    const double t = -num / den;
    if (den > 0.0) t1 = std::min(t1, t);
    else t0 = std::max(t0, t);
    if (t0 > t1) return false;
  }
  return true;
}

inline bool insideAny(const Eigen::Vector2d& p, const std::vector<Polygon>& polys, double eps = 1e-7) {
  for (const auto& poly : polys)
    if (crossesInterior(p, p, poly, eps)) return true;
  return false;
}

// The exact shortest path from s to t among convex obstacles `grown`, inside the convex
// `workspace`: Dijkstra over the visibility graph of s, t and the obstacles' vertices.
// Infinite when there is none.
inline double shortestPath(const Eigen::Vector2d& s, const Eigen::Vector2d& t, const std::vector<Polygon>& grown,
                           const omni_control::Workspace& workspace) {
  std::vector<Eigen::Vector2d> nodes{s, t};
  for (const auto& poly : grown)
    for (const auto& v : poly)
      if (workspace.signedDistance(v) >= 0.0 && !insideAny(v, grown)) nodes.push_back(v);
  const std::size_t n = nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  dist[0] = 0.0;
  open.push({0.0, 0});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (done[i]) continue;
    done[i] = 1;
    if (i == 1) return d;
    for (std::size_t j = 0; j < n; ++j) {
      if (done[j]) continue;
      const double c = d + (nodes[j] - nodes[i]).norm();
      if (c >= dist[j]) continue;
      bool visible = true;
      for (const auto& poly : grown)
        if (crossesInterior(nodes[i], nodes[j], poly)) {
          visible = false;
          break;
        }
      if (!visible) continue;
      dist[j] = c;
      open.push({c, j});
    }
  }
  return std::numeric_limits<double>::infinity();
}

// A seeded layout of 2-6 boxes and cylinders (sides 0.08-0.35 m) in the default workspace.
inline std::vector<Polygon> randomLayout(std::mt19937& rng) {
  std::uniform_int_distribution<int> count(2, 6);
  std::uniform_real_distribution<double> x(-0.6, 0.6), y(1.2, 2.8), side(0.08, 0.35), yaw(-M_PI, M_PI), coin(0.0, 1.0);
  std::vector<Polygon> out;
  const int n = count(rng);
  for (int k = 0; k < n; ++k) {
    const double cx = x(rng), cy = y(rng);
    if (coin(rng) < 0.5) {
      const double sx = side(rng), sy = side(rng);
      out.push_back(box(cx, cy, sx, sy, yaw(rng)));
    } else {
      out.push_back(disc(cx, cy, 0.5 * side(rng)));
    }
  }
  return out;
}

}  // namespace planner_maps

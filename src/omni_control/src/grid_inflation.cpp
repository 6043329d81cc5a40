#include "omni_control/grid_inflation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace omni_control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Exact squared Euclidean distance transform of one line (Felzenszwalb & Huttenlocher): f holds
// 0 at sources and a large value elsewhere; on return, the squared distance to the nearest
// source, in cells.
void distanceTransform1D(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                         std::vector<double>& z, int n) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // only when k == 0 and the new parabola is below everywhere
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
  std::copy(d.begin(), d.begin() + n, f.begin());
}

}  // namespace

std::string validate(const InflationOptions& options) {
  if (!std::isfinite(options.robot_radius) || options.robot_radius < 0.0) return "inflation: robot_radius must be >= 0";
  if (!std::isfinite(options.safety_margin) || options.safety_margin < 0.0)
    return "inflation: safety_margin must be >= 0";
  if (options.occupied_threshold < 1 || options.occupied_threshold > 100)
    return "inflation: occupied_threshold must be in 1..100";
  return "";
}

const char* toString(InflatedGrid::Cell cell) {
  switch (cell) {
    case InflatedGrid::Cell::Free: return "free";
    case InflatedGrid::Cell::Occupied: return "occupied";
    case InflatedGrid::Cell::Unknown: return "unknown";
    case InflatedGrid::Cell::Inflated: return "inflated";
    case InflatedGrid::Cell::OutsideArea: return "outside the area";
  }
  return "?";
}

InflatedGrid::InflatedGrid(const OccupancyGrid& grid, const GoalArea& area, const InflationOptions& options,
                           const std::optional<Eigen::Vector2d>& robot)
    : options_(options) {
  const std::string reason = validate(options);
  if (!reason.empty()) throw std::invalid_argument(reason);
  const GridGeometry& in = grid.geometry();
  const double res = in.resolution;
  threshold_ = inflationRadius() + 0.5 * res;

  // The domain: the grid, grown (on its own lattice) to cover the allowed area with a cell to spare.
  int x0 = 0, y0 = 0, x1 = in.width, y1 = in.height;  // [x0, x1) in the grid's cells
  const std::vector<Eigen::Vector2d>& allowed = area.allowed();
  for (const Eigen::Vector2d& p : allowed) {
    const Eigen::Vector2i c = in.cellOf(p);
    x0 = std::min(x0, c.x() - 1);
    y0 = std::min(y0, c.y() - 1);
    x1 = std::max(x1, c.x() + 2);
    y1 = std::max(y1, c.y() + 2);
  }
  geometry_.resolution = res;
  geometry_.origin = in.origin + res * Eigen::Vector2d(x0, y0);
  geometry_.width = x1 - x0;
  geometry_.height = y1 - y0;
  const int n = geometry_.cellCount();

  // The area and the view, per cell centre.
  workspace_ = area.workspace();
  const double margin = workspace_.margin();
  if (area.hasFootprint()) footprint_.emplace(area.footprint(), margin);
  no_area_ = workspace_.empty() || (area.hasFootprint() && allowed.empty());
  area_distance_.assign(n, -std::numeric_limits<float>::max());
  std::vector<std::uint8_t> blocking(n, 0);
  cells_.assign(n, Cell::Free);
  const double clear_radius = options_.robot_radius + 0.5 * res;
  for (int cy = 0; cy < geometry_.height; ++cy) {
    for (int cx = 0; cx < geometry_.width; ++cx) {
      const int i = geometry_.index(cx, cy);
      const Eigen::Vector2d c = geometry_.centre(cx, cy);
      double fp_distance = kInf;  // no footprint: all of the grid is in view
      if (footprint_) fp_distance = footprint_->signedDistance(c);
      if (!no_area_) area_distance_[i] = static_cast<float>(std::min(workspace_.signedDistance(c), fp_distance) - margin);
      const int gx = cx + x0, gy = cy + y0;
      const bool in_view = in.contains(gx, gy) && fp_distance >= 0.0;
      if (!in_view) continue;
      const int value = grid.at(gx, gy);
      const bool occupied = value >= options_.occupied_threshold;
      const bool unknown = value < 0 && !options_.unknown_traversable;
      if (!occupied && !unknown) continue;
      if (robot && (c - *robot).norm() <= clear_radius) continue;  // the robot's own cells
      blocking[i] = 1;
      cells_[i] = occupied ? Cell::Occupied : Cell::Unknown;
    }
  }
  computeClearance(blocking);
  for (int i = 0; i < n; ++i) {
    if (blocking[i]) continue;
    if (area_distance_[i] < 0.0f) cells_[i] = Cell::OutsideArea;
    else if (clearance_[i] < threshold_) cells_[i] = Cell::Inflated;
  }
  escape_.assign(n, 0);
  if (robot) computeEscape(*robot);
}

void InflatedGrid::computeClearance(const std::vector<std::uint8_t>& blocking) {
  const int w = geometry_.width, h = geometry_.height, n = w * h;
  clearance_.assign(n, kInf);
  if (n == 0 || std::none_of(blocking.begin(), blocking.end(), [](std::uint8_t b) { return b != 0; })) return;
  const double big = 1e20;
  const int m = std::max(w, h);
  std::vector<double> f(m), d(m), z(m + 1);
  std::vector<int> v(m);
  std::vector<double> squared(n);
  for (int i = 0; i < n; ++i) squared[i] = blocking[i] ? 0.0 : big;
  for (int cx = 0; cx < w; ++cx) {  // columns
    for (int cy = 0; cy < h; ++cy) f[cy] = squared[cy * w + cx];
    distanceTransform1D(f, d, v, z, h);
    for (int cy = 0; cy < h; ++cy) squared[cy * w + cx] = f[cy];
  }
  for (int cy = 0; cy < h; ++cy) {  // rows
    std::copy(squared.begin() + cy * w, squared.begin() + (cy + 1) * w, f.begin());
    distanceTransform1D(f, d, v, z, w);
    for (int cx = 0; cx < w; ++cx) clearance_[cy * w + cx] = std::sqrt(f[cx]) * geometry_.resolution;
  }
}

double InflatedGrid::escapeCost(int i) const {
  if (cells_[i] == Cell::Free) return 0.0;
  const double inflation = std::isfinite(clearance_[i]) ? std::max(0.0, threshold_ - clearance_[i]) : 0.0;
  const double outside = area_distance_[i] < 0.0f ? 1e3 - std::max<double>(area_distance_[i], -1e3) : 0.0;
  return inflation + outside;
}

void InflatedGrid::computeEscape(const Eigen::Vector2d& robot) {
  const int start = indexOf(robot);
  if (start < 0) return;
  if (cells_[start] == Cell::Free) {
    // The clearance between cell centres is interpolated: a free cell's edge can fall short of
    // the threshold. The robot standing there may still move within its cell, and out.
    if (!pointFree(robot, false)) escape_[start] = 1;
    return;
  }
  // Flood from the robot's cell into neighbours no worse than the cell left (a little slack for
  // the distance field's rounding), stopping at free cells.
  const int w = geometry_.width, h = geometry_.height;
  std::vector<int> stack{start};
  escape_[start] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const double cost = escapeCost(i);
    const int cx = i % w, cy = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, ny = cy + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int j = ny * w + nx;
        if (escape_[j] || cells_[j] == Cell::Free || cells_[j] == Cell::Occupied || cells_[j] == Cell::Unknown) continue;
        if (escapeCost(j) > cost + 1e-9) continue;
        escape_[j] = 1;
        stack.push_back(j);
      }
    }
  }
}

int InflatedGrid::indexOf(const Eigen::Vector2d& p) const {
  if (!p.allFinite()) return -1;
  const Eigen::Vector2i c = geometry_.cellOf(p);
  return geometry_.contains(c.x(), c.y()) ? geometry_.index(c.x(), c.y()) : -1;
}

InflatedGrid::Cell InflatedGrid::cellAt(const Eigen::Vector2d& p) const {
  const int i = indexOf(p);
  return i < 0 ? Cell::OutsideArea : cells_[i];
}

double InflatedGrid::clearanceAt(const Eigen::Vector2d& p) const {
  if (indexOf(p) < 0) return 0.0;
  // Bilinear between the centres around p; cells beyond the domain's edge take the edge's.
  const Eigen::Vector2d u = (p - geometry_.origin) / geometry_.resolution - Eigen::Vector2d(0.5, 0.5);
  const int ix = static_cast<int>(std::floor(u.x())), iy = static_cast<int>(std::floor(u.y()));
  const double fx = u.x() - ix, fy = u.y() - iy;
  auto at = [&](int cx, int cy) {
    cx = std::clamp(cx, 0, geometry_.width - 1);
    cy = std::clamp(cy, 0, geometry_.height - 1);
    return std::min(clearance_[geometry_.index(cx, cy)], 1e6);  // no obstacle: far
  };
  return (1 - fy) * ((1 - fx) * at(ix, iy) + fx * at(ix + 1, iy)) + fy * ((1 - fx) * at(ix, iy + 1) + fx * at(ix + 1, iy + 1));
}

double InflatedGrid::areaDistance(const Eigen::Vector2d& p) const {
  if (no_area_) return -kInf;
  double d = workspace_.signedDistance(p);
  if (footprint_) d = std::min(d, footprint_->signedDistance(p));
  return d - workspace_.margin();
}

bool InflatedGrid::pointFree(const Eigen::Vector2d& p, bool escape) const {
  const int i = indexOf(p);
  if (i < 0) return false;
  if (escape && escape_[i]) return true;
  if (cells_[i] == Cell::Occupied || cells_[i] == Cell::Unknown || clearanceAt(p) < threshold_) return false;
  // The polygons only near their edges: a cell's centre is within 0.71 cells of its points.
  const double res = geometry_.resolution;
  if (area_distance_[i] >= res) return true;
  if (area_distance_[i] < -res) return false;
  return areaDistance(p) >= -1e-9;
}

bool InflatedGrid::segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double length = (b - a).norm();
  if (!std::isfinite(length)) return false;
  // Half a cell apart: the clearance field is 1-Lipschitz and nearly linear at this scale, so
  // it dips between samples by far less than a millimetre.
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * geometry_.resolution))));
  bool near_edge = false;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
    if (!pointFree(p)) return false;
    const int i = indexOf(p);
    near_edge = near_edge || (!escape_[i] && area_distance_[i] < geometry_.resolution);
  }
  // Samples can straddle a reflex corner of the area: there, the segment must not cross an edge.
  return !near_edge || !crossesAreaEdge(a, b);
}

bool InflatedGrid::crossesAreaEdge(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  auto crosses = [&](const std::vector<Eigen::Vector2d>& polygon) {
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Eigen::Vector2d& p = polygon[k];
      const Eigen::Vector2d& q = polygon[(k + 1) % polygon.size()];
      // Properly: each segment's ends strictly on either side of the other's line.
      const double d1 = cross(q - p, a - p), d2 = cross(q - p, b - p);
      const double d3 = cross(b - a, p - a), d4 = cross(b - a, q - a);
      const double eps = 1e-12;
      if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps)))
        return true;
    }
    return false;
  };
  return crosses(workspace_.vertices()) || (footprint_ && crosses(footprint_->vertices()));
}

std::vector<std::int8_t> InflatedGrid::costmap() const {
  std::vector<std::int8_t> out(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    switch (cells_[i]) {
      case Cell::Free: out[i] = 0; break;
      case Cell::Occupied:
      case Cell::Unknown: out[i] = 100; break;
      case Cell::Inflated: out[i] = escape_[i] ? 0 : 99; break;
      case Cell::OutsideArea: out[i] = escape_[i] ? 0 : -1; break;
    }
  }
  return out;
}

}  // namespace omni_control

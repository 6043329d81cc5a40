#include "omni_vision/marker_pair_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace omni_vision {

double hueOfRgb(const Eigen::Vector3d& rgb) {
  const auto byte = [](double c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); };
  double h, s, v;
  bgrToHsv(byte(rgb.z()), byte(rgb.y()), byte(rgb.x()), h, s, v);
  return h;
}

namespace {

std::string at(const ColourBlob& b) {
  std::ostringstream s;
  s.precision(0);
  s << std::fixed << "(" << b.centroid.x << ", " << b.centroid.y << ") hue " << b.hue;
  return s.str();
}

}  // namespace

PairSearch findMarkerPair(const std::vector<ColourBlob>& blobs, const MarkerLayout& layout, const MarkerHues& nominal,
                          const PairSearchOptions& options) {
  PairSearch out;
  const double spacing = markerSpacing(layout);
  std::vector<int> balls;
  for (std::size_t i = 0; i < blobs.size(); ++i)
    if (blobs[i].ballLike()) balls.push_back(static_cast<int>(i));
  out.ball_like = static_cast<int>(balls.size());
  if (balls.size() < 2) {
    out.reason = balls.empty() ? "no saturated round blob of a ball's size in view"
                               : "only one saturated round blob of a ball's size in view, at " + at(blobs[balls[0]]);
    return out;
  }
  double closest = std::numeric_limits<double>::infinity();
  int same_hue = 0;
  for (std::size_t a = 0; a < balls.size(); ++a)
    for (std::size_t b = a + 1; b < balls.size(); ++b) {
      const ColourBlob& p = blobs[balls[a]];
      const ColourBlob& q = blobs[balls[b]];
      // p as the centre, then q as the centre: the nearer assignment to the nominal hues.
      const double pq = std::abs(hueDifference(p.hue, nominal.centre)) + std::abs(hueDifference(q.hue, nominal.heading));
      const double qp = std::abs(hueDifference(q.hue, nominal.centre)) + std::abs(hueDifference(p.hue, nominal.heading));
      const int c = pq <= qp ? balls[a] : balls[b], h = pq <= qp ? balls[b] : balls[a];
      const double d = (blobs[h].on_heading_plane - blobs[c].on_centre_plane).head<2>().norm();
      if (std::abs(d - spacing) < std::abs(closest - spacing)) closest = d;
      if (std::abs(d - spacing) > options.pair_tolerance) continue;
      if (std::abs(hueDifference(p.hue, q.hue)) < options.min_hue_difference) {
        ++same_hue;
        continue;
      }
      out.pairs.emplace_back(c, h);
      out.centre = c;
      out.heading = h;
      out.spacing = d;
    }
  std::ostringstream s;
  s.precision(3);
  s << std::fixed;
  if (out.pairs.empty()) {
    s << "no pair at the right spacing: " << balls.size() << " round blobs of a ball's size, the pair closest to the balls' "
      << spacing << " m (+-" << options.pair_tolerance << ") is " << closest << " m apart";
    if (same_hue) s << "; " << same_hue << " pair(s) at the spacing have hues closer than " << options.min_hue_difference << " deg";
    out.reason = s.str();
    out.centre = out.heading = -1;
    return out;
  }
  if (out.pairs.size() > 1) {
    s << (out.pairs.size() == 2 ? std::string("two") : std::to_string(out.pairs.size())) << " candidate pairs at the balls' spacing:";
    for (const auto& [c, h] : out.pairs) s << " [" << at(blobs[c]) << " + " << at(blobs[h]) << "]";
    out.reason = s.str();
    out.centre = out.heading = -1;
    return out;
  }
  out.found = true;
  return out;
}

}  // namespace omni_vision

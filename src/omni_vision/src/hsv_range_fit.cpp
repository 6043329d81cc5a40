#include "omni_vision/hsv_range_fit.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omni_vision {
namespace {

double quantile(std::vector<double> v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double sigma(const std::vector<double>& v) {
  double m = 0.0, m2 = 0.0;
  for (double x : v) m += x;
  m /= v.size();
  for (double x : v) m2 += (x - m) * (x - m);
  return std::sqrt(m2 / v.size());
}

double wrap360(double h) {
  h = std::fmod(h, 360.0);
  return h < 0.0 ? h + 360.0 : h;
}

}  // namespace

BallColourStats ballColourStats(const std::vector<HsvPixel>& samples) {
  if (samples.empty()) throw std::invalid_argument("no pixels of the ball to fit its colour to");
  BallColourStats s;
  s.samples = samples.size();
  double hx = 0.0, hy = 0.0;
  for (const HsvPixel& p : samples) {
    hx += std::cos(p.hue * M_PI / 180.0);
    hy += std::sin(p.hue * M_PI / 180.0);
  }
  s.hue_mean = wrap360(std::atan2(hy, hx) * 180.0 / M_PI);
  std::vector<double> dev, abs_dev, sat, val;
  for (const HsvPixel& p : samples) {
    dev.push_back(hueDifference(s.hue_mean, p.hue));
    abs_dev.push_back(std::abs(dev.back()));
    sat.push_back(p.sat);
    val.push_back(p.val);
  }
  s.hue_sigma = sigma(dev);
  s.hue_extent = quantile(abs_dev, 0.995);
  s.sat_low = quantile(sat, 0.005);
  s.sat_median = quantile(sat, 0.5);
  s.sat_sigma = sigma(sat);
  s.val_low = quantile(val, 0.005);
  s.val_median = quantile(val, 0.5);
  s.val_sigma = sigma(val);
  return s;
}

FloorColours::FloorColours() : counts_(static_cast<std::size_t>(kHueBins) * kSatBins * kValBins, 0) {}

void FloorColours::add(const HsvPixel& p) {
  const int h = std::clamp(static_cast<int>(p.hue / 2.0f), 0, kHueBins - 1);
  const int s = std::clamp(static_cast<int>(p.sat / 4.0f), 0, kSatBins - 1);
  const int v = std::clamp(static_cast<int>(p.val / 4.0f), 0, kValBins - 1);
  ++counts_[(static_cast<std::size_t>(h) * kSatBins + s) * kValBins + v];
}

int FloorColours::saturationAbove(double hue_lo, double hue_hi, int val_min, double per_frame) const {
  const HsvRange hue_only{hue_lo, hue_hi, 0, 255, 0, 255};
  std::vector<double> by_sat(kSatBins, 0.0);
  for (int h = 0; h < kHueBins; ++h) {
    if (!hue_only.contains(2.0 * h + 1.0, 255, 255)) continue;
    for (int s = 0; s < kSatBins; ++s)
      for (int v = std::max(0, val_min / 4); v < kValBins; ++v)
        by_sat[s] += counts_[(static_cast<std::size_t>(h) * kSatBins + s) * kValBins + v];
  }
  const double allowed = per_frame * std::max<std::size_t>(frames_, 1);
  double above = 0.0;
  for (int s = kSatBins - 1; s >= 0; --s) {
    above += by_sat[s];
    if (above >= allowed) return 4 * (s + 1);
  }
  return 0;
}

RangeFit fitHsvRange(const BallColourStats& ball, const std::vector<double>& other_hues, const FloorColours& floor,
                     const FitMargins& m) {
  RangeFit fit;
  std::ostringstream why;
  why.precision(0);
  why << std::fixed;
  // Hue.
  double half = ball.hue_extent + std::max(m.hue_sigmas * ball.hue_sigma, m.hue_margin);
  half = std::min(half, m.max_hue_half_width);
  double nearest = 360.0;
  for (double other : other_hues) {
    const double d = std::abs(hueDifference(ball.hue_mean, other));
    // A ball of a hue this near cannot be kept out by the thresholds (the tracker tells them
    // apart by their places); any other is kept beyond half the way.
    if (0.5 * d < ball.hue_extent + 1.0) {
      ++fit.same_hue_balls;
      continue;
    }
    half = std::min(half, 0.5 * d);
    nearest = std::min(nearest, d);
  }
  fit.range.hue_min = wrap360(ball.hue_mean - half);
  fit.range.hue_max = wrap360(ball.hue_mean + half);
  fit.hue_gap = nearest < 360.0 ? nearest - half : 360.0;
  // Value: the ball may be lit val_fraction as brightly as now.
  fit.range.val_min = std::max(m.min_val, static_cast<int>(std::floor(m.val_fraction * ball.val_low)));
  fit.range.val_max = 255;
  // Saturation: below the ball's, above the floor's.
  const double sat_margin = std::max(m.sat_sigmas * ball.sat_sigma, m.sat_fraction * ball.sat_low);
  fit.sat_from_ball = std::max(m.min_sat, static_cast<int>(std::floor(ball.sat_low - sat_margin)));
  fit.floor_sat =
      floor.saturationAbove(fit.range.hue_min, fit.range.hue_max, fit.range.val_min, m.floor_pixels_allowed);
  fit.range.sat_min = std::max(fit.sat_from_ball, fit.floor_sat + m.sat_floor_gap);
  fit.range.sat_max = 255;
  if (fit.range.sat_min > ball.sat_low - 3.0) {
    why << "the floor has this ball's colour: saturation up to " << fit.floor_sat << " in hue " << fit.range.hue_min
        << " ... " << fit.range.hue_max << " deg, the ball's is " << ball.sat_low << " and above";
    fit.reason = why.str();
    return fit;
  }
  fit.ok = true;
  return fit;
}

}  // namespace omni_vision

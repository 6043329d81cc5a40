// A ball's HSV threshold range from its pixels (ROS-free), with margins from their statistics,
// kept clear of the other balls' hues and of the floor.
//
//   hue: the circular mean +- (the 99.5 % deviation + max(3 sigma, hue_margin)), at most
//        max_hue_half_width, and at most half-way to the hue of any other ball seen, unless
//        half-way is within the ball's own hue (such a ball only the tracker's geometry tells);
//   value: from val_fraction of the 0.5 % quantile (the light may drop that much) up to 255;
//   saturation: the 0.5 % quantile less max(3 sigma, sat_fraction of it), up to 255, raised
//        above the floor's saturation in that hue and value range (fewer than
//        floor_pixels_allowed floor pixels a frame may pass it).
// It refuses (with the reason) a ball whose colour the floor has too.
// `other_hues` are the mean hues of the other balls seen (the other marker included).
#pragma once

#include <string>
#include <vector>

#include "omni_vision/colour_blobs.hpp"
#include "omni_vision/marker_tracker.hpp"

namespace omni_vision {

struct BallColourStats {
  std::size_t samples = 0;
  double hue_mean = 0.0, hue_sigma = 0.0, hue_extent = 0.0;  // deg; extent: the 99.5 % |deviation|
  double sat_low = 0.0, sat_sigma = 0.0, sat_median = 0.0;  // low: the 0.5 % quantile
  double val_low = 0.0, val_sigma = 0.0, val_median = 0.0;
};
// Throws std::invalid_argument for no samples.
BallColourStats ballColourStats(const std::vector<HsvPixel>& samples);

// Counts of the floor's pixels over hue (2 deg), saturation and value (4 levels) bins.
class FloorColours {
 public:
  FloorColours();
  void add(const HsvPixel& p);
  void addFrame() { ++frames_; }
  std::size_t frames() const { return frames_; }
  // The lowest saturation from which fewer than `per_frame` floor pixels a frame of hue in
  // [hue_lo, hue_hi] (wrapping) and value >= val_min are at or above it (0-256, a bin edge).
  int saturationAbove(double hue_lo, double hue_hi, int val_min, double per_frame) const;

 private:
  static constexpr int kHueBins = 180, kSatBins = 64, kValBins = 64;
  std::vector<std::uint32_t> counts_;
  std::size_t frames_ = 0;
};

struct FitMargins {
  double hue_sigmas = 3.0;
  double hue_margin = 10.0;           // deg, at least this beyond the 99.5 % deviation
  double max_hue_half_width = 30.0;   // deg
  double sat_sigmas = 3.0;
  double sat_fraction = 0.3;          // of the 0.5 % quantile
  int sat_floor_gap = 8;              // above the floor's saturation
  int min_sat = 40;                   // below it hue means little
  double val_fraction = 0.5;
  int min_val = 20;
  double floor_pixels_allowed = 0.5;  // a frame
};

struct RangeFit {
  bool ok = false;
  std::string reason;      // why refused
  HsvRange range;
  double hue_gap = 0.0;    // deg from the range's edge to the nearest other ball's hue kept out (360: none)
  int same_hue_balls = 0;  // other balls too near in hue to keep out
  int floor_sat = 0;       // the floor's saturation in this hue and value range
  int sat_from_ball = 0;   // sat_min the ball's statistics alone would give
};

RangeFit fitHsvRange(const BallColourStats& ball, const std::vector<double>& other_hues, const FloorColours& floor,
                     const FitMargins& margins = {});

}  // namespace omni_vision

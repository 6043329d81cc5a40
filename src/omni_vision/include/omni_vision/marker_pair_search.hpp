// The robot's two marker balls among the blobs of one frame (ROS-free), knowing only their
// geometry: two round, ball-sized blobs of different hues whose rays meet the balls' planes at
// the balls' spacing. Which one is the centre ball is decided by the nominal colours (the
// URDF's): the assignment whose hues are nearer them. Refuses, with the reason, a scene with
// no such pair or more than one.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "omni_vision/colour_blobs.hpp"
#include "omni_vision/marker_tracker.hpp"

namespace omni_vision {

struct MarkerHues {
  double centre = 228.0;   // deg: the URDF's blue
  double heading = 127.5;  // deg: the URDF's green
};
// The hue (deg) of an RGB colour in [0, 1], as bgrToHsv gives it.
double hueOfRgb(const Eigen::Vector3d& rgb);

struct PairSearchOptions {
  double pair_tolerance = 0.025;  // m: the balls' distance may differ this much from the spacing
  double min_hue_difference = 20.0;  // deg: closer hues cannot be told apart by thresholds
};

struct PairSearch {
  bool found = false;
  std::string reason;      // why not found
  int centre = -1, heading = -1;  // indices into the blobs
  double spacing = 0.0;    // m, of the pair found
  int ball_like = 0;       // blobs that could be a ball
  std::vector<std::pair<int, int>> pairs;  // every candidate (centre, heading)
};

PairSearch findMarkerPair(const std::vector<ColourBlob>& blobs, const MarkerLayout& layout, const MarkerHues& nominal,
                          const PairSearchOptions& options = {});

}  // namespace omni_vision

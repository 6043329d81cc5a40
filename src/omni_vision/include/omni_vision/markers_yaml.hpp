// The tracker's colour YAML (config/markers.yaml and the files calibrate_colours writes),
// ROS-free: reading the tracker's settings from it, and writing new colour ranges into it
// with every other line kept as it was.
#pragma once

#include <string>

#include "omni_vision/marker_tracker.hpp"
#include "omni_vision/yaml_file.hpp"

namespace omni_vision {

// The settings a markers YAML holds (the twelve colour keys, min_area, size_tolerance,
// min_fill, pair_tolerance, centroid_sigma, use_roi); keys it lacks keep `defaults`. Throws
// std::runtime_error for text that is not YAML or a key of the wrong type, naming `where`.
TrackerConfig trackerConfigFromYaml(const std::string& text, const std::string& where,
                                    const TrackerConfig& defaults = {});

// `base` with the twelve colour keys set to `config`'s ranges (each on its line, its comment
// kept; keys missing are added at the end) and `comment` at the top, each line marked
// '# calibrate_colours: ' (an earlier calibration's marked lines are dropped).
std::string withColourRanges(const std::string& base, const TrackerConfig& config, const std::string& comment);

}  // namespace omni_vision

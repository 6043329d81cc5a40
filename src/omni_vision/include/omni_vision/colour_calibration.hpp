// Colour calibration of the marker tracker (ROS-free), with the robot standing still anywhere
// in view, under thresholds that may not see it at all:
//   1. frames: in each, the saturated blobs (colour_blobs) and the one pair of them that the
//      balls' geometry allows (marker_pair_search); the floor's colours away from every blob;
//   2. fit: the pair must be the same in most frames; the hue, saturation and value ranges of
//      each ball from its pixels, clear of the other balls and the floor (hsv_range_fit);
//   3. check: fresh frames through the tracker itself, on the fitted ranges and on the ranges
//      it started with, each frame searched whole; a detection counts only at the balls found.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/colour_blobs.hpp"
#include "omni_vision/hsv_range_fit.hpp"
#include "omni_vision/marker_pair_search.hpp"
#include "omni_vision/marker_tracker.hpp"

namespace omni_vision {

struct CalibrationOptions {
  BlobOptions blobs;
  PairSearchOptions pairs;
  FitMargins margins;
  double core_radius = 0.7;         // of a ball's image radius: the pixels of its own colour
  double same_place_px = 2.0;       // a pair this near the usual one is the same two balls
  double min_found_fraction = 0.9;  // of the frames must show that pair
  double required_detection = 0.99; // of the check's frames
};

struct ColourFit {
  bool ok = false;
  std::string reason;                // why refused
  TrackerConfig config;              // the base config with the fitted ranges
  RangeFit centre, heading;          // blue (centre) and green (heading) keys
  BallColourStats centre_stats, heading_stats;
  cv::Point2d centre_px, heading_px; // where the balls are (median over the frames)
  double spacing = 0.0;              // m, median
  std::size_t frames = 0, frames_with_pair = 0;
  int blobs = 0, ball_like = 0;      // a frame (median)
  int other_balls = 0;               // ball-like blobs besides the markers in most frames, each once
};

struct ColourCheck {
  std::size_t frames = 0;
  std::size_t detected = 0;      // the fitted ranges: the pose from the balls found
  std::size_t wrong = 0;         // the fitted ranges: a pose from anything else
  std::size_t base_detected = 0; // the ranges it started with
  std::string last_miss;         // the tracker's reason, on the fitted ranges
  double rate() const { return frames ? static_cast<double>(detected) / frames : 0.0; }
  double baseRate() const { return frames ? static_cast<double>(base_detected) / frames : 0.0; }
  // The Wilson score interval's lower end at 95 %.
  double rateLowerBound() const;
};

class ColourCalibration {
 public:
  // Throws std::invalid_argument for a base config or options that do not validate.
  ColourCalibration(const CameraModel& camera, const MarkerLayout& layout, const MarkerHues& nominal,
                    const TrackerConfig& base, const CalibrationOptions& options = {});
  ~ColourCalibration();
  ColourCalibration(ColourCalibration&&) noexcept;
  ColourCalibration& operator=(ColourCalibration&&) noexcept;

  // One frame to fit to (BGR8 at the camera's size; throws std::invalid_argument otherwise).
  PairSearch addFrame(const cv::Mat& bgr);
  std::size_t frames() const { return frames_.size(); }
  // The fit over the frames so far.
  const ColourFit& fit();
  // A fresh frame through the tracker. Throws std::logic_error before a successful fit.
  void check(const cv::Mat& bgr);
  const ColourCheck& checked() const { return check_; }
  bool passed() const { return fit_.ok && check_.frames > 0 && check_.wrong == 0 && check_.rate() >= options_.required_detection; }

  // What was found and fitted, what the check gave, and how sure it is: text for people.
  std::string describeFit() const;
  std::string describeCheck() const;
  std::string confidence() const;

 private:
  struct Frame {
    PairSearch search;
    cv::Point2d centre_px, heading_px;
    double spacing = 0.0;
    std::vector<HsvPixel> centre_core, heading_core;
    std::vector<std::pair<cv::Point2d, double>> others;  // the other ball-like blobs: where, hue
    int blobs = 0;
  };
  bool atBalls(const Detection& d) const;

  CameraModel camera_;
  MarkerLayout layout_;
  MarkerHues nominal_;
  TrackerConfig base_;
  CalibrationOptions options_;
  std::vector<Frame> frames_;
  FloorColours floor_;
  ColourFit fit_;
  ColourCheck check_;
  std::unique_ptr<MarkerTracker> fitted_tracker_, base_tracker_;
};

}  // namespace omni_vision

// Saturated blobs of one hue (ROS-free): what could be a marker ball when nothing is known of
// its colour yet. Pixels of high enough saturation and value are joined to their neighbours
// when their hues are close, so that a ball next to the floor or a ball of another colour
// stays a blob of its own; each blob is then judged against a marker ball's image there
// (its size through the camera model, at the markers' height; its roundness).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/marker_tracker.hpp"

namespace omni_vision {

struct HsvPixel {
  float hue = 0.0f;  // deg
  float sat = 0.0f;  // 0-255
  float val = 0.0f;  // 0-255
};

struct BlobOptions {
  int sat_min = 80;             // a pixel is saturated from here (0-255)
  int val_min = 25;             // ... and bright enough for its hue to mean something
  double hue_step = 20.0;       // deg: neighbours of closer hues join one blob
  int min_area = 3;             // px: smaller blobs are noise
  double size_tolerance = 2.5;  // a ball's area within [1/t, t] x its expected area
  double min_fill = 0.45;       // area / bounding box
  double max_aspect = 2.0;      // bounding box's long / short side
};
std::string validate(const BlobOptions& options);

struct ColourBlob {
  cv::Point2d centroid;    // px, mean of the pixels
  int area = 0;            // px
  cv::Rect box;
  double hue = 0.0;        // deg, circular mean weighted by saturation
  double hue_spread = 0.0; // deg, circular standard deviation
  double sat = 0.0, val = 0.0;  // means
  double expected_area = 0.0;   // px, a marker ball's image at the centroid (0: its ray misses the plane)
  Eigen::Vector3d on_centre_plane{0.0, 0.0, 0.0};   // the centroid's ray on the centre ball's plane
  Eigen::Vector3d on_heading_plane{0.0, 0.0, 0.0};  // ... on the heading ball's plane
  bool round = false;      // fill and aspect of a ball
  bool ball_sized = false; // area within the tolerance of expected_area
  bool ballLike() const { return round && ball_sized; }
};

// Every saturated blob of at least options.min_area px in `bgr` (BGR8 at the camera's size),
// largest first. Throws std::invalid_argument for another image type or size.
std::vector<ColourBlob> findColourBlobs(const cv::Mat& bgr, const CameraModel& camera, const MarkerLayout& layout,
                                        const BlobOptions& options = {});

// The pixels of `blob` within `radius` px of its centroid that pass its saturation, value and
// hue (options.hue_step of its mean): a ball's own colour, without its edge's mix with what
// is behind it.
std::vector<HsvPixel> blobCore(const cv::Mat& bgr, const ColourBlob& blob, double radius,
                               const BlobOptions& options = {});

// Signed difference b - a of two hues, in (-180, 180].
double hueDifference(double a, double b);

}  // namespace omni_vision

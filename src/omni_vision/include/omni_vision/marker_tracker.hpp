// Colour-marker tracker (ROS-free): finds the blue centre ball and the green heading ball
// in a BGR image and turns them into the pose of base_link in world.
//
// Pipeline: a coarse scan over a grid finer than the smallest ball the camera can see,
// through a colour lookup table; around each hit an exact HSV threshold, labelling, noise
// removal (area against the ball's expected image size, fill of the bounding box) and the
// centre of the ball's silhouette (ball_silhouette: each pixel weighed by the share of it the
// ball covers); then the sphere's centre under perspective on its known plane, through the
// exact camera model; then the blue/green pair whose distance on its planes fits the robot.
// When the pair is missing, ambiguous, or a ball is partly hidden (too small for where it is,
// or cut by the image's border), it reports nothing rather than a wrong pose. One exception:
// when the heading ball is lost (merged into an object of its colour behind it, say) but the
// centre ball is found where it last was, the centre ball alone gives base_link's position, not
// its heading (Detection::position_only).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"

namespace omni_vision {

// Hue in degrees 0-360 (a min above the max wraps through 0); saturation and value 0-255.
struct HsvRange {
  double hue_min = 0.0, hue_max = 360.0;
  int sat_min = 0, sat_max = 255;
  int val_min = 0, val_max = 255;
  bool contains(double hue, double sat, double val) const;
};
std::string validate(const HsvRange& range, const std::string& name);

// Hue (deg), saturation and value (0-255) of an 8-bit BGR pixel, as OpenCV defines them.
void bgrToHsv(std::uint8_t b, std::uint8_t g, std::uint8_t r, double& hue, double& sat, double& val);

// How a ball's image becomes its centre.
enum class CentroidMethod {
  // The silhouette's centre, then the sphere's centre under perspective (the default). On a
  // blurred image, where the silhouette's model does not hold, the weighted centroid below.
  Silhouette,
  // The earlier way, kept to compare against: a centroid weighted by saturation against the
  // ball's core, taken as the projection of the sphere's centre. It leans toward the ball's
  // brighter edge (ball_silhouette.hpp).
  SaturationWeighted,
};

struct TrackerConfig {
  HsvRange blue{205.0, 250.0, 100, 255, 40, 255};
  HsvRange green{100.0, 150.0, 100, 255, 40, 255};
  int min_area = 3;               // px: smaller blobs are noise
  double size_tolerance = 2.5;    // blob area within [1/t, t] × the ball's expected area
  double min_fill = 0.45;         // blob area / bounding-box area
  double pair_tolerance = 0.025;  // m: the balls' distance may differ this much from the URDF's
  double centroid_sigma = 0.15;   // px: centroid noise, for the covariance
  // deg: a ball is not measured with something of its colour, or (above 0) of a hue this near
  // its range (at half its saturation and value minimums), within a few pixels of its edge in
  // the image. 0: its colour only (on noisy, blurred frames a margin costs detections).
  double neighbour_hue_margin = 0.0;
  bool use_roi = true;            // search near the last detection first
  CentroidMethod centroid = CentroidMethod::Silhouette;
};
std::string validate(const TrackerConfig& config);

// The two balls in base_link (from the URDF).
struct MarkerLayout {
  Eigen::Vector3d centre{0.0, 0.0, 0.20};   // blue
  Eigen::Vector3d heading{0.12, 0.0, 0.20}; // green
  double radius = 0.02;
};
// The balls' distance on the floor plane (m).
double markerSpacing(const MarkerLayout& layout);
// validate(config), and pair_tolerance below the balls' spacing: a tolerance as large as the
// spacing would pair blue and green blobs of one ball, or at any distance up to twice it.
std::string validate(const TrackerConfig& config, const MarkerLayout& layout);

struct Blob {
  cv::Point2d centroid;  // sub-pixel, image coordinates: the silhouette's centre, or the weighted centroid
  double area = 0.0;     // px (weighted by cover)
  cv::Rect box;
  bool silhouette = false;  // the centroid is the fitted silhouette's centre
};

struct Detection {
  bool valid = false;
  std::string reason;  // why there is no pose
  double x = 0.0, y = 0.0, yaw = 0.0;  // base_link in world
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, yaw)
  Blob centre, heading;
  bool used_roi = false;
  // Not valid, but the centre ball was found alone near its last place: x, y and the
  // covariance's top-left 2×2 hold base_link's position; yaw is the last pose's, not measured.
  // Only while the centre ball sits on base_link's axis, for at most kMaxPositionOnlyFrames
  // frames in a row.
  bool position_only = false;
};

// Empty when the detection's pose and covariance are all finite; otherwise why not. A pose
// that fails it is never published.
std::string checkFinite(const Detection& d);

class MarkerTracker {
 public:
  // Frames in a row a position-only detection may follow the last pose (3 s at 30 fps): the
  // region of interest follows the centre ball no longer than that.
  static constexpr int kMaxPositionOnlyFrames = 90;

  MarkerTracker(const CameraModel& camera, const MarkerLayout& layout, const TrackerConfig& config);

  // Throws std::invalid_argument for a config that fails validate(config, layout).
  void setConfig(const TrackerConfig& config);
  const TrackerConfig& config() const { return config_; }
  // One frame (BGR8, the camera's size). Keeps the last pose for region-of-interest search.
  Detection process(const cv::Mat& bgr);
  void reset() {
    have_last_ = false;
    position_only_frames_ = 0;
  }
  // Threshold masks of the last frame's searched regions (blue 255, green 128), for tuning.
  cv::Mat masks(const cv::Mat& bgr) const;
  // The coarse scan's grid step in the image's middle row (px); it varies with the row.
  int coarseStep() const { return row_step_.empty() ? 1 : row_step_[row_step_.size() / 2]; }

 private:
  struct Candidate {
    Blob blob;
    Eigen::Vector3d world;  // on the ball's plane
  };
  void buildLookupTable();
  void scan(const cv::Mat& bgr, const cv::Rect& area, std::vector<cv::Point>& blue,
            std::vector<cv::Point>& green) const;
  void collect(const cv::Mat& bgr, const std::vector<cv::Point>& seeds, const HsvRange& range,
               int colour, double plane_z, std::vector<Candidate>& out) const;
  // The ball in `window` at or next to `seed`: exact threshold, labelling, the component
  // near the seed, its shape, then its centre. False when there is no whole ball.
  bool measure(const cv::Mat& bgr, const cv::Rect& window, const cv::Point& seed,
               const HsvRange& range, int colour, double plane_z, Blob& blob) const;
  // Mask (255 where `range` holds) of `window`, with `colour` the lookup table's bit.
  cv::Mat threshold(const cv::Mat& bgr, const cv::Rect& window, const HsvRange& range, int colour) const;
  // Area, fill of the bounding box and aspect of a component fit a ball.
  bool ballShaped(int area, const cv::Rect& box) const;
  // Measures the ball near `pixel` and checks its size; false when it is not a ball.
  bool candidateAt(const cv::Mat& bgr, const cv::Point& pixel, const HsvRange& range, int colour,
                   double plane_z, Candidate& out) const;
  double expectedRadius(const cv::Point2d& pixel, double plane_z) const;
  // The covariance (m²) on its plane of a ball's centre, from the centroid noise through the
  // exact camera model.
  Eigen::Matrix2d planeCovariance(const Blob& blob, double plane_z) const;
  Detection search(const cv::Mat& bgr, const std::vector<cv::Rect>& areas);
  Detection choosePair(const std::vector<Candidate>& blue, const std::vector<Candidate>& green) const;

  CameraModel camera_;
  MarkerLayout layout_;
  TrackerConfig config_;
  std::vector<std::uint8_t> lut_;  // 32×32×32 BGR bins: bit 1 blue, bit 2 green candidate
  std::vector<int> row_step_;     // per image row: grid step, 0 where no ball can appear
  std::vector<float> row_radius_; // per image row: the ball's largest image radius (px)
  bool have_last_ = false;
  Detection last_;
  int position_only_frames_ = 0;
};

}  // namespace omni_vision

// The empty floor as the camera sees it, learned per pixel (ROS-free).
//
// Each pixel keeps the mean colour of N frames of the empty floor and the spread of its
// camera noise over them. Pixels the robot covered in every frame are not learned. The model
// never adapts afterwards: whatever stands on the floor later stays different from it for as
// long as it stands there, unlike a background model (MOG2) that absorbs still objects.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace omni_vision {

struct FloorModel {
  cv::Mat mean;   // CV_8UC3, BGR: mean of the learned frames
  cv::Mat sigma;  // CV_32FC1: temporal standard deviation, root of the three channels' variances summed
  cv::Mat valid;  // CV_8UC1: 255 where learned
  int frames = 0;      // frames it was learned from
  double stamp = 0.0;  // when it was learned (s, the caller's clock)

  bool empty() const { return mean.empty(); }
  cv::Size size() const { return mean.size(); }

  // cv::FileStorage (YAML, or gzip-compressed YAML for a name ending in .gz). Both throw
  // std::runtime_error naming the file and what is wrong with it.
  void save(const std::string& path) const;
  static FloorModel load(const std::string& path);
};

// Accumulates frames of the empty floor into a FloorModel.
class FloorLearner {
 public:
  // Throws std::invalid_argument for fewer than 2 frames or a coverage outside (0, 1].
  // A pixel is learned if it was seen (not ignored) in at least `min_coverage` of the frames.
  explicit FloorLearner(int frames = 30, double min_coverage = 0.3);

  // Adds a BGR8 frame; pixels where `ignore` (CV_8UC1, may be empty) is non-zero, such as the
  // robot's own image, are not learned from it. A frame of another size than the first
  // throws std::invalid_argument. Returns true once enough frames are in.
  bool add(const cv::Mat& bgr, const cv::Mat& ignore = cv::Mat());
  bool done() const { return added_ >= frames_; }
  int added() const { return added_; }
  int needed() const { return frames_; }
  // The model so far (at least 2 frames, else std::logic_error).
  FloorModel model(double stamp = 0.0) const;

 private:
  int frames_;
  double min_coverage_;
  int added_ = 0;
  cv::Mat sum_, sum_sq_, count_;  // CV_64FC3, CV_64FC3, CV_32FC1
};

}  // namespace omni_vision

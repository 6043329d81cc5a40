// Segmentation of a camera frame against the learned floor (ROS-free): which pixels show
// something that is not the empty floor.
//
// Per frame:
// 1. A global gain g (light change, auto exposure) is estimated from the frame itself: the
//    median ratio of frame to model brightness over a sparse grid of pixels, then refined as
//    the ratio of the sums over the pixels within `gain_inlier` of that median (the pixels
//    that match the floor). Obstacles covering under half the view do not move the median.
// 2. Each pixel p is compared with the model mean m after normalising by g (a lookup table):
//    d = sum over B, G, R of |p/g - m|, the L1 colour distance, which holds both intensity and
//    chromaticity (a grey obstacle on a grey carpet differs in intensity, a coloured one of
//    the same brightness in chromaticity). It is an obstacle where d exceeds
//    max(min_diff, k_sigma * sigma), sigma being the pixel's learned camera noise. A darker
//    frame (g < 1) magnifies the noise by 1/g once normalised; the opening below removes the
//    scattered pixels that adds, rather than a higher threshold that would miss faint faces.
// 3. Morphology on the obstacle mask: an opening removes isolated noise pixels, a closing
//    fills holes where an obstacle's texture happens to match the floor's.
// Pixels to ignore (the robot's own image) and pixels the model never learned take no part,
// not even in the gain.
#pragma once

#include <opencv2/core.hpp>

#include "omni_vision/floor_model.hpp"

namespace omni_vision {

// kIgnoredPixel: the caller's ignore mask (the robot); kUnlearnedPixel: the floor model has none.
enum PixelLabel : uchar { kFloorPixel = 0, kObstaclePixel = 1, kIgnoredPixel = 2, kUnlearnedPixel = 3 };

struct SegmenterConfig {
  double k_sigma = 4.0;       // threshold in units of the pixel's learned noise
  double min_diff = 20.0;     // lowest threshold, grey levels of L1 colour distance (B + G + R)
  int open_px = 3;            // opening kernel (px, odd; 1 = none)
  int close_px = 5;           // closing kernel (px, odd; 1 = none)
  double min_gain = 0.4;      // the gain is clamped to [min_gain, max_gain]
  double max_gain = 2.5;
  double gain_inlier = 0.08;  // relative band round the median ratio that counts as floor
  int gain_step_px = 4;       // the sparse grid of the gain estimate
};

// Empty when the configuration is usable, else what is wrong with it.
std::string validate(const SegmenterConfig& config);

class FloorSegmenter {
 public:
  // Throws std::invalid_argument for an empty model or a configuration validate() refuses.
  FloorSegmenter(FloorModel model, const SegmenterConfig& config);

  const FloorModel& model() const { return model_; }
  const SegmenterConfig& config() const { return config_; }
  void setConfig(const SegmenterConfig& config);  // throws std::invalid_argument, as above

  // Labels (CV_8UC1 PixelLabel) of a BGR8 frame of the model's size; `ignore` (CV_8UC1, may be
  // empty) marks pixels that are not to be segmented. Throws std::invalid_argument for a
  // frame of another size or type.
  void segment(const cv::Mat& bgr, const cv::Mat& ignore, cv::Mat& labels);
  // The gain of the last segmented frame.
  double gain() const { return gain_; }

  // The gain of a frame against the model (step 1 above), ignoring pixels marked in `ignore`.
  // Returns 1 when too few pixels are usable.
  double estimateGain(const cv::Mat& bgr, const cv::Mat& ignore) const;

 private:
  void precompute();

  FloorModel model_;
  SegmenterConfig config_;
  cv::Mat threshold_;  // CV_16UC1: the per-pixel threshold at g = 1; 0xFFFF where not learned
  cv::Mat noise_threshold_;  // CV_16UC1: its noise part, k_sigma x sigma (scaled by 1 / g when g < 1)
  cv::Mat brightness_;  // CV_16UC1: B + G + R of the model mean
  cv::Mat open_kernel_, close_kernel_;
  cv::Mat obstacle_;  // CV_8UC1 scratch
  double gain_ = 1.0;
};

}  // namespace omni_vision

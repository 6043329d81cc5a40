// The simulated camera's pixel noise (ROS-free): independent Gaussian noise on every value,
// different in every frame, the same for the same seed and frame.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace omni_sim {

class ImageNoise {
 public:
  // For images of `values` bytes (width × height × 3); `sigma` in grey levels (> 0).
  ImageNoise(std::size_t values, double sigma, std::uint64_t seed);

  // Adds frame `frame_index`'s noise to `image` (CV_8UC3, `values` bytes), saturated.
  void add(cv::Mat& image, std::uint64_t frame_index) const;

 private:
  std::size_t values_;
  std::uint64_t seed_;
  std::vector<std::int16_t> a_, b_;  // Gaussian noise tables, 1/256 grey level
};

}  // namespace omni_sim

#include "omni_vision/floor_segmenter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace omni_vision {
namespace {

constexpr std::uint16_t kNotLearned = 0xFFFF;

}  // namespace

std::string validate(const SegmenterConfig& c) {
  if (!(c.k_sigma >= 0.0) || !std::isfinite(c.k_sigma)) return "k_sigma must be a number >= 0";
  if (!(c.min_diff >= 1.0 && c.min_diff <= 765.0)) return "min_diff must be in [1, 765]";
  if (c.open_px < 1 || c.open_px % 2 == 0 || c.open_px > 31) return "open_px must be odd, in [1, 31]";
  if (c.close_px < 1 || c.close_px % 2 == 0 || c.close_px > 31) return "close_px must be odd, in [1, 31]";
  if (!(c.min_gain > 0.0 && c.min_gain <= 1.0 && c.max_gain >= 1.0 && std::isfinite(c.max_gain)))
    return "the gain range must hold 1, with min_gain > 0";
  if (!(c.gain_inlier > 0.0 && c.gain_inlier < 1.0)) return "gain_inlier must be in (0, 1)";
  if (c.gain_step_px < 1 || c.gain_step_px > 64) return "gain_step_px must be in [1, 64]";
  return {};
}

FloorSegmenter::FloorSegmenter(FloorModel model, const SegmenterConfig& config) : model_(std::move(model)) {
  if (model_.empty()) throw std::invalid_argument("floor segmentation needs a learned floor model");
  setConfig(config);
}

void FloorSegmenter::setConfig(const SegmenterConfig& config) {
  if (const std::string e = validate(config); !e.empty()) throw std::invalid_argument("segmentation: " + e);
  config_ = config;
  precompute();
}

void FloorSegmenter::precompute() {
  const cv::Size size = model_.size();
  threshold_.create(size, CV_16UC1);
  noise_threshold_.create(size, CV_16UC1);
  brightness_.create(size, CV_16UC1);
  for (int y = 0; y < size.height; ++y) {
    const float* sigma = model_.sigma.ptr<float>(y);
    const uchar* valid = model_.valid.ptr<uchar>(y);
    const cv::Vec3b* mean = model_.mean.ptr<cv::Vec3b>(y);
    std::uint16_t* thr = threshold_.ptr<std::uint16_t>(y);
    std::uint16_t* noise = noise_threshold_.ptr<std::uint16_t>(y);
    std::uint16_t* bright = brightness_.ptr<std::uint16_t>(y);
    for (int x = 0; x < size.width; ++x) {
      const double t = std::max(config_.min_diff, config_.k_sigma * sigma[x]);
      thr[x] = valid[x] ? static_cast<std::uint16_t>(std::min(765.0, std::round(t))) : kNotLearned;
      noise[x] = static_cast<std::uint16_t>(std::min(765.0, std::round(config_.k_sigma * sigma[x])));
      bright[x] = static_cast<std::uint16_t>(mean[x][0] + mean[x][1] + mean[x][2]);
    }
  }
  open_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, {config_.open_px, config_.open_px});
  close_kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, {config_.close_px, config_.close_px});
}

double FloorSegmenter::estimateGain(const cv::Mat& bgr, const cv::Mat& ignore) const {
  // Log-ratio histogram over [min_gain, max_gain]: a median without sorting.
  constexpr int kBins = 256;
  const double lo = std::log(config_.min_gain), hi = std::log(config_.max_gain);
  const double scale = (kBins - 1) / (hi - lo);
  std::array<int, kBins> histogram{};
  struct Sample { int frame, model; };
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(bgr.total() / (config_.gain_step_px * config_.gain_step_px) + 1));
  const int step = config_.gain_step_px;
  for (int y = step / 2; y < bgr.rows; y += step) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const std::uint16_t* m = brightness_.ptr<std::uint16_t>(y);
    const std::uint16_t* thr = threshold_.ptr<std::uint16_t>(y);
    const uchar* ign = ignore.empty() ? nullptr : ignore.ptr<uchar>(y);
    for (int x = step / 2; x < bgr.cols; x += step) {
      if (thr[x] == kNotLearned || (ign && ign[x]) || m[x] < 30) continue;
      const int f = p[x][0] + p[x][1] + p[x][2];
      if (f < 15 || f > 740) continue;  // black or saturated: no ratio
      const double r = std::log(static_cast<double>(f) / m[x]);
      const int bin = static_cast<int>(std::lround((std::clamp(r, lo, hi) - lo) * scale));
      ++histogram[static_cast<std::size_t>(bin)];
      samples.push_back({f, m[x]});
    }
  }
  if (samples.size() < 20) return 1.0;
  std::size_t seen = 0;
  int median_bin = 0;
  for (; median_bin < kBins; ++median_bin) {
    seen += static_cast<std::size_t>(histogram[static_cast<std::size_t>(median_bin)]);
    if (2 * seen >= samples.size()) break;
  }
  const double median = std::exp(lo + median_bin / scale);
  double sum_frame = 0.0, sum_model = 0.0;
  for (const Sample& s : samples) {
    const double r = static_cast<double>(s.frame) / s.model;
    if (std::abs(r - median) <= config_.gain_inlier * median) {
      sum_frame += s.frame;
      sum_model += s.model;
    }
  }
  const double gain = sum_model > 0.0 ? sum_frame / sum_model : median;
  return std::clamp(gain, config_.min_gain, config_.max_gain);
}

void FloorSegmenter::segment(const cv::Mat& bgr, const cv::Mat& ignore, cv::Mat& labels) {
  if (bgr.type() != CV_8UC3 || bgr.size() != model_.size())
    throw std::invalid_argument("segmentation: the frame must be BGR8 of the floor model's size");
  if (!ignore.empty() && (ignore.type() != CV_8UC1 || ignore.size() != bgr.size()))
    throw std::invalid_argument("segmentation: the ignore mask must be CV_8UC1 of the frame's size");
  gain_ = estimateGain(bgr, ignore);
  // p / g, rounded and saturated, as a table.
  std::array<uchar, 256> normalise;
  for (int v = 0; v < 256; ++v) normalise[static_cast<std::size_t>(v)] = cv::saturate_cast<uchar>(v / gain_);

  // The camera's noise does not dim with the light: divided by a gain below 1 it grows, and
  // so does its share of the threshold.
  const int noise_scale = gain_ < 1.0 ? static_cast<int>(std::ceil(256.0 / gain_)) : 256;  // 8.8 fixed point
  const int min_diff = static_cast<int>(std::round(config_.min_diff));

  obstacle_.create(bgr.size(), CV_8UC1);
  labels.create(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* m = model_.mean.ptr<cv::Vec3b>(y);
    const std::uint16_t* thr = threshold_.ptr<std::uint16_t>(y);
    const std::uint16_t* noise = noise_threshold_.ptr<std::uint16_t>(y);
    const uchar* ign = ignore.empty() ? nullptr : ignore.ptr<uchar>(y);
    uchar* obstacle = obstacle_.ptr<uchar>(y);
    uchar* label = labels.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const bool unlearned = thr[x] == kNotLearned, skip = unlearned || (ign && ign[x]);
      const int d = std::abs(normalise[p[x][0]] - m[x][0]) + std::abs(normalise[p[x][1]] - m[x][1]) +
                    std::abs(normalise[p[x][2]] - m[x][2]);
      const int t = noise_scale == 256 ? thr[x] : std::max(min_diff, (noise[x] * noise_scale) >> 8);
      obstacle[x] = !skip && d > t ? 255 : 0;
      label[x] = unlearned ? kUnlearnedPixel : skip ? kIgnoredPixel : kFloorPixel;
    }
  }
  if (config_.open_px > 1) cv::morphologyEx(obstacle_, obstacle_, cv::MORPH_OPEN, open_kernel_);
  if (config_.close_px > 1) cv::morphologyEx(obstacle_, obstacle_, cv::MORPH_CLOSE, close_kernel_);
  // Ignored pixels stay ignored even where the closing reached into them.
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* obstacle = obstacle_.ptr<uchar>(y);
    uchar* label = labels.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x)
      if (obstacle[x] && label[x] == kFloorPixel) label[x] = kObstaclePixel;
  }
}

}  // namespace omni_vision

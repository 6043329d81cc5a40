#include "omni_vision/obstacle_map.hpp"

#include <cmath>
#include <stdexcept>

#include "omni_vision/floor_segmenter.hpp"

namespace omni_vision {

std::string validate(const MapConfig& c, double camera_height) {
  if (!(c.max_obstacle_height > 0.0 && c.max_obstacle_height < 0.9 * camera_height))
    return "max_obstacle_height must be in (0, 0.9 x the camera height " + std::to_string(camera_height) + " m)";
  if (!(c.max_obstacle_depth > 0.0 && c.max_obstacle_depth <= 10.0)) return "max_obstacle_depth must be in (0, 10] m";
  if (c.edge_cells < 0 || c.edge_cells > 5) return "edge_cells must be in 0 ... 5";
  return {};
}

ObstacleMap::ObstacleMap(const FloorProjection& projection, const MapConfig& config) : projection_(projection) {
  setConfig(config);
  clear();
}

void ObstacleMap::setConfig(const MapConfig& config) {
  const double h = projection_.cameraHeight();
  if (const std::string e = validate(config, h); !e.empty()) throw std::invalid_argument("obstacle map: " + e);
  config_ = config;
  cover_factor_ = h / (h - config.max_obstacle_height);
}

void ObstacleMap::clear() {
  values_.assign(static_cast<std::size_t>(projection_.grid().cells()), kUnknown);
  published_ = values_;
  run_start_.assign(values_.size(), -1.0f);
  seen_.assign(values_.size(), 0);
  occupied_ = 0;
}

void ObstacleMap::update(const cv::Mat& labels, const std::vector<std::uint8_t>& keep) {
  if (labels.type() != CV_8UC1 || labels.size() != projection_.imageSize() || !labels.isContinuous())
    throw std::invalid_argument("obstacle map: labels must be a continuous CV_8UC1 image of the camera's size");
  if (!keep.empty() && keep.size() != values_.size())
    throw std::invalid_argument("obstacle map: one keep flag per cell");
  const uchar* label = labels.ptr<uchar>();
  const std::vector<int>& pixel = projection_.floorPixel();
  const std::vector<int>& nearer = projection_.nearer();
  const std::vector<float>& radial = projection_.radial();
  const float depth = static_cast<float>(config_.max_obstacle_depth);
  const float factor = static_cast<float>(cover_factor_);
  occupied_ = 0;
  for (const int c : projection_.order()) {
    const std::size_t i = static_cast<std::size_t>(c);
    std::int8_t& value = values_[i];
    float& start = run_start_[i];
    start = -1.0f;
    if (!keep.empty() && keep[i]) {
      if (value == kUnknown) value = kFree;
    } else {
      switch (label[pixel[i]]) {
        case kFloorPixel:
          value = kFree;
          seen_[i] = 1;
          break;
        case kObstaclePixel: {
          const int n = nearer[i];
          const float r = radial[i];
          float s = n >= 0 ? run_start_[static_cast<std::size_t>(n)] : -1.0f;
          if (s < 0.0f || r > (s + depth) * factor) s = r;  // a new run: an object's near edge
          start = s;
          value = r - s <= depth ? kOccupied : kUnknown;
          seen_[i] = 1;
          break;
        }
        case kUnlearnedPixel:
          // No floor to compare with. Floor only the robot ever hid (it stood there while the
          // floor was learned) keeps its free until it is learned; anything else is unknown.
          if (!(value == kFree && !seen_[i])) value = kUnknown;
          break;
        default:  // hidden only by the robot: its last value, free if it never had one
          if (!seen_[i]) value = kFree;
          break;
      }
    }
  }
  addEdgeMargin(keep);
}

void ObstacleMap::addEdgeMargin(const std::vector<std::uint8_t>& keep) {
  published_ = values_;
  const GridSpec& g = projection_.grid();
  const int w = g.width, h = g.height;
  for (int pass = 0; pass < config_.edge_cells; ++pass) {
    const std::vector<std::int8_t> before = published_;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (before[i] != kFree || (!keep.empty() && keep[i])) continue;
        bool near = false;
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dx = -1; dx <= 1 && !near; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const std::int8_t v = before[static_cast<std::size_t>(ny) * w + nx];
            near = v == kOccupied || v == kEdgeMargin;
          }
        if (near) published_[i] = kEdgeMargin;
      }
    }
  }
  occupied_ = 0;
  for (const std::int8_t v : published_) occupied_ += v == kOccupied || v == kEdgeMargin;
}

}  // namespace omni_vision

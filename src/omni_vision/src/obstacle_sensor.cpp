#include "omni_vision/obstacle_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni_vision {

ObstacleSensor::ObstacleSensor(CameraModel camera, const omni_description::RobotHull& hull,
                               const ObstacleSensorConfig& config)
    : camera_(std::move(camera)), config_(config), self_mask_(camera_, hull) {
  if (const std::string e = validate(config.segmenter); !e.empty()) throw std::invalid_argument("segmentation: " + e);
  if (!(config.robot_margin >= 0.0 && config.robot_margin <= 1.0))
    throw std::invalid_argument("robot_margin must be in [0, 1] m");
  projection_ = std::make_unique<FloorProjection>(camera_, gridOverView(camera_, config.resolution, config.max_range));
  map_ = std::make_unique<ObstacleMap>(*projection_, config.map);
}

void ObstacleSensor::setConfig(const SegmenterConfig& segmenter, const MapConfig& map) {
  if (const std::string e = validate(segmenter); !e.empty()) throw std::invalid_argument("segmentation: " + e);
  map_->setConfig(map);
  if (segmenter_) segmenter_->setConfig(segmenter);
  config_.segmenter = segmenter;
  config_.map = map;
}

void ObstacleSensor::setFloorModel(FloorModel model) {
  const cv::Size size(camera_.intrinsics().width, camera_.intrinsics().height);
  if (model.size() != size)
    throw std::invalid_argument("floor model of " + std::to_string(model.size().width) + "x" +
                                std::to_string(model.size().height) + " px for a camera of " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  segmenter_ = std::make_unique<FloorSegmenter>(std::move(model), config_.segmenter);
  map_->clear();
  late_sum_ = cv::Mat::zeros(size, CV_32FC3);
  late_sq_ = cv::Mat::zeros(size, CV_32FC3);
  late_count_ = cv::Mat::zeros(size, CV_16UC1);
  late_learned_ = 0;
}

void ObstacleSensor::startLearning(int frames) {
  learner_ = std::make_unique<FloorLearner>(frames);
  late_frames_ = frames;
}

void ObstacleSensor::learnLate(const cv::Mat& bgr) {
  const FloorModel& model = segmenter_->model();
  const float inv_gain = static_cast<float>(1.0 / segmenter_->gain());
  const float min_diff = static_cast<float>(config_.segmenter.min_diff);
  std::vector<int> pixels;
  std::vector<cv::Vec3b> means;
  std::vector<float> sigmas;
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* valid = model.valid.ptr<uchar>(y);
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const uchar* robot = robot_mask_.empty() ? nullptr : robot_mask_.ptr<uchar>(y);
    cv::Vec3f* sum = late_sum_.ptr<cv::Vec3f>(y);
    cv::Vec3f* sq = late_sq_.ptr<cv::Vec3f>(y);
    std::uint16_t* count = late_count_.ptr<std::uint16_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (valid[x]) continue;
      if (robot && robot[x]) {
        count[x] = 0;
        continue;
      }
      const cv::Vec3f v(p[x][0] * inv_gain, p[x][1] * inv_gain, p[x][2] * inv_gain);
      // Something moving over it (a person, the robot's edge) restarts the run.
      if (count[x] > 0) {
        const cv::Vec3f mean = sum[x] / static_cast<float>(count[x]);
        if (std::abs(v[0] - mean[0]) + std::abs(v[1] - mean[1]) + std::abs(v[2] - mean[2]) > min_diff) count[x] = 0;
      }
      if (count[x] == 0) {
        sum[x] = cv::Vec3f();
        sq[x] = cv::Vec3f();
      }
      sum[x] += v;
      sq[x] += v.mul(v);
      if (++count[x] < late_frames_) continue;
      const float n = static_cast<float>(count[x]);
      const cv::Vec3f mean = sum[x] / n;
      float variance = 0.0f;
      for (int c = 0; c < 3; ++c) variance += std::max(0.0f, sq[x][c] / n - mean[c] * mean[c]);
      pixels.push_back(y * bgr.cols + x);
      means.emplace_back(cv::saturate_cast<uchar>(mean[0]), cv::saturate_cast<uchar>(mean[1]),
                         cv::saturate_cast<uchar>(mean[2]));
      sigmas.push_back(std::sqrt(variance));
      count[x] = 0;
    }
  }
  if (pixels.empty()) return;
  segmenter_->addPixels(pixels, means, sigmas);
  late_learned_ += pixels.size();
}

bool ObstacleSensor::process(const cv::Mat& bgr, const std::optional<RobotPlacement>& robot, double stamp,
                             bool* learned) {
  if (learned) *learned = false;
  if (bgr.type() != CV_8UC3 || bgr.cols != camera_.intrinsics().width || bgr.rows != camera_.intrinsics().height)
    throw std::invalid_argument("obstacle sensing: the frame must be BGR8 of the camera's size");
  if (robot) {
    robot_mask_.create(bgr.size(), CV_8UC1);
    robot_mask_.setTo(0);
    const double margin = config_.robot_margin + robot->extra_margin;
    self_mask_.drawImage(robot->position, robot->yaw, margin, robot->turn, robot_mask_);
    self_mask_.markCells(projection_->grid(), robot->position, margin, keep_);
  } else {
    robot_mask_.release();
    keep_.clear();
  }
  if (learner_) {
    if (learner_->add(bgr, robot_mask_)) {
      setFloorModel(learner_->model(stamp));
      learner_.reset();
      if (learned) *learned = true;
    }
    return false;
  }
  if (!segmenter_) return false;
  segmenter_->segment(bgr, robot_mask_, labels_);
  map_->update(labels_, keep_);
  learnLate(bgr);
  return true;
}

}  // namespace omni_vision

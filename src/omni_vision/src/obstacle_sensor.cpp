#include "omni_vision/obstacle_sensor.hpp"

#include <stdexcept>

namespace omni_vision {

ObstacleSensor::ObstacleSensor(CameraModel camera, double hull_radius, double hull_height,
                               const ObstacleSensorConfig& config)
    : camera_(std::move(camera)), config_(config), self_mask_(camera_, hull_radius, hull_height) {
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
}

void ObstacleSensor::startLearning(int frames) { learner_ = std::make_unique<FloorLearner>(frames); }

bool ObstacleSensor::process(const cv::Mat& bgr, const std::optional<RobotPlacement>& robot, double stamp,
                             bool* learned) {
  if (learned) *learned = false;
  if (bgr.type() != CV_8UC3 || bgr.cols != camera_.intrinsics().width || bgr.rows != camera_.intrinsics().height)
    throw std::invalid_argument("obstacle sensing: the frame must be BGR8 of the camera's size");
  if (robot) {
    robot_mask_.create(bgr.size(), CV_8UC1);
    robot_mask_.setTo(0);
    const double margin = config_.robot_margin + robot->extra_margin;
    self_mask_.drawImage(robot->position, margin, robot_mask_);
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
  return true;
}

}  // namespace omni_vision

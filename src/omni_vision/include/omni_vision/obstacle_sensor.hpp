// The obstacle sensing pipeline of one camera (ROS-free): floor learning, segmentation
// against the floor model with the robot's image masked out, and the obstacle map.
#pragma once

#include <limits>
#include <memory>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/floor_grid.hpp"
#include "omni_vision/floor_model.hpp"
#include "omni_vision/floor_segmenter.hpp"
#include "omni_vision/obstacle_map.hpp"
#include "omni_vision/robot_self_mask.hpp"

namespace omni_vision {

struct ObstacleSensorConfig {
  SegmenterConfig segmenter;
  MapConfig map;
  double resolution = 0.02;  // m per cell
  double max_range = 6.0;    // m from the camera's foot: the map's extent
  double robot_margin = 0.03;  // m added round the robot's hull (pose error, motion)
};

// Where the robot is for this frame: its position in world and the margin for how far it may
// be from there (grown when the pose is old); its heading (NaN: unknown, the whole hull is
// masked) and how far it may have turned since (rad).
struct RobotPlacement {
  Eigen::Vector2d position{0.0, 0.0};
  double extra_margin = 0.0;
  double yaw = std::numeric_limits<double>::quiet_NaN();
  double turn = 0.0;
};

class ObstacleSensor {
 public:
  // Throws std::invalid_argument for a bad configuration or hull.
  ObstacleSensor(CameraModel camera, const omni_description::RobotHull& hull, const ObstacleSensorConfig& config);
  ObstacleSensor(CameraModel camera, double hull_radius, double hull_height, const ObstacleSensorConfig& config)
      : ObstacleSensor(std::move(camera), omni_description::RobotHull{hull_radius, hull_height, {}}, config) {}

  // Thresholds (segmentation and map); the grid stays. Throws std::invalid_argument.
  void setConfig(const SegmenterConfig& segmenter, const MapConfig& map);

  // The floor model in use: throws std::invalid_argument when its size is not the camera's.
  void setFloorModel(FloorModel model);
  bool hasFloorModel() const { return segmenter_ != nullptr; }
  const FloorModel* floorModel() const { return segmenter_ ? &segmenter_->model() : nullptr; }
  // Learns the floor from the next `frames` frames; the map is not updated meanwhile.
  void startLearning(int frames);
  bool learning() const { return learner_ != nullptr; }

  // One BGR8 frame of the camera's size (else std::invalid_argument). Returns true when the
  // map was updated; while learning, returns false, and `learned` is set on the frame that
  // completes the model (stamped `stamp`).
  bool process(const cv::Mat& bgr, const std::optional<RobotPlacement>& robot, double stamp,
               bool* learned = nullptr);

  const CameraModel& camera() const { return camera_; }
  const FloorProjection& projection() const { return *projection_; }
  const ObstacleMap& map() const { return *map_; }
  const cv::Mat& labels() const { return labels_; }
  const cv::Mat& robotMask() const { return robot_mask_; }
  double gain() const { return segmenter_ ? segmenter_->gain() : 1.0; }

 private:
  CameraModel camera_;
  ObstacleSensorConfig config_;
  std::unique_ptr<FloorProjection> projection_;
  std::unique_ptr<ObstacleMap> map_;
  RobotSelfMask self_mask_;
  std::unique_ptr<FloorSegmenter> segmenter_;
  std::unique_ptr<FloorLearner> learner_;
  // Floor the model lacks (the robot stood on it, or hid it, while it was learned) is learned
  // once seen: after late_frames_ frames in a row of the same colour (at the frame's gain) and
  // not under the robot. An object standing there before the floor was seen is taken for floor.
  void learnLate(const cv::Mat& bgr);

  cv::Mat labels_, robot_mask_;
  std::vector<std::uint8_t> keep_;
  int late_frames_ = 30;
  cv::Mat late_sum_, late_sq_;  // CV_32FC3: the run of samples of each unlearned pixel
  cv::Mat late_count_;          // CV_16UC1: its length
  std::uint64_t late_learned_ = 0;

 public:
  // Pixels learned after the model, since it was set.
  std::uint64_t lateLearned() const { return late_learned_; }
};

}  // namespace omni_vision

// Nodelet shell of the obstacle sensing: camera image + camera_info and the tracked robot pose
// in, the obstacle map (nav_msgs/OccupancyGrid in world) out. Reads parameters, converts
// messages, keeps the floor model's file, calls ObstacleSensor.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/image_encodings.h>
#include <std_srvs/Trigger.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include "omni_description/inline_callback_queue.hpp"
#include "omni_description/msg_conversions.hpp"
#include "omni_description/ros_params.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_vision/ObstacleParamsConfig.h"
#include "omni_vision/camera_info_ros.hpp"
#include "omni_vision/obstacle_sensor.hpp"

namespace omni_vision {

namespace enc = sensor_msgs::image_encodings;

class ObstacleSensorNodelet : public nodelet::Nodelet {
 public:
  // Frames are handled on the thread that delivers them, not the nodelet's queue: stop them first.
  ~ObstacleSensorNodelet() override {
    camera_sub_.shutdown();
    learned_.notify_all();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    using omni_description::readParam;
    using omni_description::readRange;
    try {
      world_frame_ = readParam<std::string>(pnh, "world_frame", "world");
      floor_model_path_ = readParam<std::string>(pnh, "floor_model", "");
      std::string urdf;
      if (!nh.getParam("robot_description", urdf))
        throw omni_description::ParameterError("parameter '" + nh.resolveName("robot_description") + "' is not set");
      hull_ = omni_description::hullFromUrdf(urdf);
      config_.resolution = readRange(pnh, "resolution", config_.resolution, 0.002, 1.0);
      config_.max_range = readRange(pnh, "max_range", config_.max_range, 0.1, 50.0);
      config_.robot_margin = readRange(pnh, "robot_margin", config_.robot_margin, 0.0, 1.0, false);
      pose_timeout_ = readRange(pnh, "pose_timeout", pose_timeout_, 0.0, 60.0);
      lost_margin_ = readRange(pnh, "lost_margin", lost_margin_, 0.0, 2.0, false);
      learn_frames_ = static_cast<int>(readRange(pnh, "learn_frames", learn_frames_, 2.0, 10000.0, false));
      publish_every_ = static_cast<int>(readRange(pnh, "publish_every", publish_every_, 1.0, 1000.0, false));
      SegmenterConfig& s = config_.segmenter;
      s.k_sigma = readRange(pnh, "k_sigma", s.k_sigma, 0.0, 50.0, false);
      s.min_diff = readRange(pnh, "min_diff", s.min_diff, 1.0, 765.0, false);
      s.open_px = readParam(pnh, "open_px", s.open_px);
      s.close_px = readParam(pnh, "close_px", s.close_px);
      s.gain_inlier = readRange(pnh, "gain_inlier", s.gain_inlier, 0.0, 0.5);
      config_.map.max_obstacle_height = readRange(pnh, "max_obstacle_height", config_.map.max_obstacle_height, 0.0, 1.5);
      config_.map.max_obstacle_depth = readRange(pnh, "max_obstacle_depth", config_.map.max_obstacle_depth, 0.0, 3.0);
      config_.map.edge_cells = static_cast<int>(readRange(pnh, "edge_cells", config_.map.edge_cells, 0.0, 5.0, false));
      if (const std::string e = validate(s); !e.empty())
        throw omni_description::ParameterError("'" + pnh.resolveName("") + "': " + e);
    } catch (const std::exception& e) {
      NODELET_FATAL("obstacle sensing not started: %s", e.what());
      throw;
    }
    if (!floor_model_path_.empty() && std::ifstream(floor_model_path_).good()) {
      try {
        loaded_model_ = FloorModel::load(floor_model_path_);
        floor_status_ = "loaded from " + floor_model_path_;
        NODELET_INFO("floor model %s (%d frames)", floor_status_.c_str(), loaded_model_->frames);
      } catch (const std::exception& e) {
        NODELET_ERROR("floor model not loaded, learning the floor at start instead: %s", e.what());
      }
    }

    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<ObstacleParamsConfig>>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](ObstacleParamsConfig& c, uint32_t) { onReconfigure(c); });

    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("omni_vision/obstacles", 2);
    image_transport::ImageTransport it(nh);
    debug_pub_ = it.advertise("omni_vision/obstacles_debug", 1);
    learn_srv_ = nh.advertiseService("omni_vision/learn_floor", &ObstacleSensorNodelet::onLearn, this);
    pose_sub_ = nh.subscribe("omni_vision/pose", 10, &ObstacleSensorNodelet::onPose, this);
    // Frames are handled on the thread that delivers them (the camera's, in its manager), as
    // the tracker does: the map of a frame is out before the camera takes the next one.
    inline_queue_ = std::make_unique<omni_description::InlineCallbackQueue>(nh.getCallbackQueue());
    ros::NodeHandle frames_nh(nh);
    frames_nh.setCallbackQueue(inline_queue_.get());
    image_transport::ImageTransport frames_it(frames_nh);
    camera_sub_ = frames_it.subscribeCamera("camera/image_raw", 2, &ObstacleSensorNodelet::onImage, this);

    diagnostics_.setHardwareID("obstacle_sensor");
    diagnostics_.add("obstacle_sensor", this, &ObstacleSensorNodelet::diagnose);
    diag_timer_ = nh.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { diagnostics_.update(); });
  }

  void onReconfigure(const ObstacleParamsConfig& c) {
    SegmenterConfig s = config_.segmenter;
    s.k_sigma = c.k_sigma;
    s.min_diff = c.min_diff;
    s.open_px = c.open_px;
    s.close_px = c.close_px;
    s.gain_inlier = c.gain_inlier;
    MapConfig m{c.max_obstacle_height, c.max_obstacle_depth, c.edge_cells};
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      if (const std::string e = validate(s); !e.empty()) throw std::invalid_argument(e);
      if (sensor_) sensor_->setConfig(s, m);
      config_.segmenter = s;
      config_.map = m;
    } catch (const std::exception& e) {
      NODELET_WARN("obstacle sensing configuration refused: %s", e.what());
    }
  }

  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    const auto& p = msg->pose.pose.position;
    const double yaw = omni_description::yawOf(msg->pose.pose.orientation);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(yaw) || !std::isfinite(msg->header.stamp.toSec())) {
      NODELET_WARN_THROTTLE(2.0, "robot pose refused: not finite");
      ++refused_;
      return;
    }
    if (msg->header.stamp > ros::Time::now() + ros::Duration(0.5)) {
      NODELET_WARN_THROTTLE(2.0, "robot pose refused: stamped %.3f s in the future",
                            (msg->header.stamp - ros::Time::now()).toSec());
      ++refused_;
      return;
    }
    std::lock_guard<std::mutex> lock(pose_mutex_);
    poses_.push_back({msg->header.stamp, Eigen::Vector2d(p.x, p.y), yaw});
    while (poses_.size() > 8) poses_.pop_front();
  }

  // Where the robot is for a frame stamped `stamp`: the pose of that stamp or the nearest one
  // before it, its margin grown by the speed over the time between them and its parts by the
  // turn at the latest turn rate (masked whole, heading unknown, when that is over 90 deg). A stale pose (older
  // than pose_timeout) still masks where the robot was last seen, grown by lost_margin: a robot
  // that the tracker lost is most likely hidden or out of view, and it must not be mapped.
  std::optional<RobotPlacement> placement(const ros::Time& stamp) {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    if (poses_.empty()) return std::nullopt;
    std::size_t best = poses_.size() - 1;
    for (std::size_t i = 0; i < poses_.size(); ++i)
      if (poses_[i].stamp <= stamp) best = i;
    const StampedPosition& p = poses_[best];
    const double age = std::abs((stamp - p.stamp).toSec());
    if (age > pose_timeout_) {
      pose_stale_ = true;
      return RobotPlacement{poses_.back().position, lost_margin_};
    }
    pose_stale_ = false;
    double speed = 0.0, turn_rate = 0.0;
    if (poses_.size() >= 2) {
      const StampedPosition& a = poses_[poses_.size() - 2];
      const StampedPosition& b = poses_.back();
      const double dt = (b.stamp - a.stamp).toSec();
      if (dt > 1e-3) {
        speed = std::min(2.0, (b.position - a.position).norm() / dt);
        turn_rate = std::min(10.0, std::abs(std::remainder(b.yaw - a.yaw, 2.0 * M_PI)) / dt);
      }
    }
    const double turn = turn_rate * age;
    const double yaw = turn < 0.5 * M_PI ? p.yaw : std::numeric_limits<double>::quiet_NaN();
    return RobotPlacement{p.position, speed * age, yaw, turn};
  }

  // (Re)builds the sensor when the intrinsics or the frame change.
  bool ensureSensor(const sensor_msgs::CameraInfo& info) {
    if (sensor_ && sameCamera(info, model_info_)) return true;
    std::string why;
    const std::optional<CameraModel> camera = cameraModelOf(info, tf_buffer_, world_frame_, why);
    if (!camera) {
      NODELET_WARN_THROTTLE(2.0, "%s", why.c_str());
      return false;
    }
    try {
      sensor_ = std::make_unique<ObstacleSensor>(*camera, hull_, config_);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "obstacle sensing refused the camera: %s", e.what());
      return false;
    }
    model_info_ = info;
    model_frame_ = info.header.frame_id;
    const GridSpec& g = sensor_->map().grid();
    NODELET_INFO("obstacle map of %dx%d cells of %.3f m from (%.2f, %.2f) m on %ux%u images", g.width, g.height,
                 g.resolution, g.origin_x, g.origin_y, info.width, info.height);
    bool have_model = false;
    if (loaded_model_) {
      try {
        sensor_->setFloorModel(*loaded_model_);
        have_model = true;
      } catch (const std::exception& e) {
        NODELET_ERROR("floor model %s does not fit the camera (%s): learning the floor at start",
                      floor_model_path_.c_str(), e.what());
      }
    }
    if (!have_model) {
      sensor_->startLearning(learn_frames_);
      learned_at_start_ = true;
      floor_status_ = "learning at start";
    }
    return true;
  }

  void onImage(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info) {
    const auto start = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_;
    if (image->header.stamp > ros::Time::now() + ros::Duration(0.5)) {
      reject("image stamped " + std::to_string((image->header.stamp - ros::Time::now()).toSec()) + " s in the future");
      return;
    }
    if (image->width != info->width || image->height != info->height) {
      reject("image of " + std::to_string(image->width) + "x" + std::to_string(image->height) +
             " px for camera_info of " + std::to_string(info->width) + "x" + std::to_string(info->height));
      return;
    }
    if (image->encoding != enc::BGR8 && image->encoding != enc::RGB8) {
      reject("image encoding '" + image->encoding + "': bgr8 or rgb8 needed (colour)");
      return;
    }
    if (!ensureSensor(*info)) return;
    cv_bridge::CvImageConstPtr cv;
    try {
      cv = cv_bridge::toCvShare(image, enc::BGR8);  // no copy for bgr8
    } catch (const cv_bridge::Exception& e) {
      reject(std::string("image refused: ") + e.what());
      return;
    }
    bool learned = false;
    bool mapped = false;
    try {
      mapped = sensor_->process(cv->image, placement(image->header.stamp), image->header.stamp.toSec(), &learned);
    } catch (const std::exception& e) {
      reject(e.what());
      return;
    }
    if (learned) onLearned();
    if (!mapped) return;
    ++mapped_;
    if (mapped_ % static_cast<std::uint64_t>(publish_every_) == 0) publishMap(image->header.stamp);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms_ += ms;
    max_ms_ = std::max(max_ms_, ms);
    ++timed_;
    // The debug image costs time: built only while someone watches.
    if (debug_pub_.getNumSubscribers() > 0) publishDebug(*cv);
  }

  void reject(const std::string& why) {
    ++refused_;
    last_refusal_ = why;
    NODELET_WARN_THROTTLE(2.0, "frame refused: %s", why.c_str());
  }

  // The frame that completed learning: save the model if the service asked for it.
  void onLearned() {
    const FloorModel& model = *sensor_->floorModel();
    learn_result_ = "learned from " + std::to_string(model.frames) + " frames";
    learn_ok_ = true;
    if (learn_requested_ && !floor_model_path_.empty()) {
      try {
        model.save(floor_model_path_);
        learn_result_ += ", saved to " + floor_model_path_;
      } catch (const std::exception& e) {
        learn_ok_ = false;
        learn_result_ += ", in use, but not saved: " + std::string(e.what());
      }
    }
    if (learn_requested_) learned_at_start_ = false;
    floor_status_ = learned_at_start_ ? "learned at start" : learn_result_;
    loaded_model_ = model;  // a camera change starts from this model
    learn_requested_ = false;
    ++learn_generation_;
    NODELET_INFO("floor model %s", learn_result_.c_str());
    learned_.notify_all();
  }

  // Learns the floor from the next frames, and answers when done (or after 30 s of wall time
  // without enough frames).
  bool onLearn(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!sensor_) {
      res.success = false;
      res.message = "no camera yet (camera_info and the camera transform)";
      return true;
    }
    sensor_->startLearning(learn_frames_);
    learn_requested_ = true;
    floor_status_ = "learning on request";
    const std::uint64_t generation = learn_generation_;
    const bool done = learned_.wait_for(lock, std::chrono::seconds(30), [&] {
      return learn_generation_ != generation || !ros::ok();
    });
    res.success = done && learn_ok_ && learn_generation_ != generation;
    res.message = done ? learn_result_ : "not enough frames within 30 s; still learning";
    return true;
  }

  void publishMap(const ros::Time& stamp) {
    const ObstacleMap& map = sensor_->map();
    const GridSpec& g = map.grid();
    nav_msgs::OccupancyGrid msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = world_frame_;
    msg.info.map_load_time = stamp;
    msg.info.resolution = static_cast<float>(g.resolution);
    msg.info.width = static_cast<std::uint32_t>(g.width);
    msg.info.height = static_cast<std::uint32_t>(g.height);
    msg.info.origin.position.x = g.origin_x;
    msg.info.origin.position.y = g.origin_y;
    msg.info.origin.orientation.w = 1.0;
    msg.data.assign(map.values().begin(), map.values().end());
    map_pub_.publish(msg);
  }

  // The frame with obstacle pixels red, the robot's mask blue, floor not learned darkened.
  void publishDebug(const cv_bridge::CvImage& in) {
    cv_bridge::CvImage out(in.header, enc::BGR8, in.image.clone());
    const cv::Mat& labels = sensor_->labels();
    for (int y = 0; y < out.image.rows; ++y) {
      const uchar* l = labels.ptr<uchar>(y);
      cv::Vec3b* p = out.image.ptr<cv::Vec3b>(y);
      for (int x = 0; x < out.image.cols; ++x) {
        if (l[x] == kObstaclePixel) p[x] = cv::Vec3b(p[x][0] / 3, p[x][1] / 3, 255);
        else if (l[x] == kIgnoredPixel) p[x] = cv::Vec3b(255, p[x][1] / 2, p[x][2] / 2);
        else if (l[x] == kUnlearnedPixel) p[x] /= 3;
      }
    }
    cv::putText(out.image, "gain " + std::to_string(sensor_->gain()).substr(0, 4), cv::Point(4, 14),
                cv::FONT_HERSHEY_PLAIN, 0.9, cv::Scalar(0, 255, 255));
    debug_pub_.publish(out.toImageMsg());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const FloorModel* model = sensor_ ? sensor_->floorModel() : nullptr;
    if (!sensor_)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for camera_info and the camera transform");
    else if (!model)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "learning the floor: " + floor_status_);
    else if (learned_at_start_)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "floor learned at start without a saved model: whatever stood on the floor then is taken for "
                   "floor (call " + getNodeHandle().resolveName("omni_vision/learn_floor") + " on the empty floor)");
    else if (frames_ > 0 && timed_ == 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no frame mapped: " + last_refusal_);
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
    stat.add("floor model", floor_status_);
    stat.add("floor model age (s)", model ? (ros::Time::now().toSec() - model->stamp) : -1.0);
    if (sensor_) {
      // Obstacles: the connected groups of occupied cells.
      const ObstacleMap& map = sensor_->map();
      cv::Mat occupied(map.grid().height, map.grid().width, CV_8UC1);
      for (int c = 0; c < map.grid().cells(); ++c)
        occupied.data[c] = map.values()[static_cast<std::size_t>(c)] == ObstacleMap::kOccupied ? 255 : 0;
      cv::Mat labels;
      stat.add("obstacles", cv::connectedComponents(occupied, labels, 8) - 1);
      stat.add("occupied cells", map.occupiedCount());
      stat.add("light gain", sensor_->gain());
    }
    bool any_pose = false;
    {
      std::lock_guard<std::mutex> pose_lock(pose_mutex_);
      any_pose = !poses_.empty();
    }
    stat.add("robot pose", !any_pose ? "none yet: nothing masked" : pose_stale_ ? "stale: masked where last seen" : "current");
    stat.add("frames", frames_);
    stat.add("mean time per frame (ms)", timed_ ? total_ms_ / timed_ : 0.0);
    stat.add("max time per frame (ms)", max_ms_);
    stat.add("frames refused", refused_);
    stat.add("last refusal", last_refusal_);
    frames_ = timed_ = 0;
    total_ms_ = max_ms_ = 0.0;
  }

  struct StampedPosition {
    ros::Time stamp;
    Eigen::Vector2d position;
    double yaw;
  };

  std::string world_frame_, floor_model_path_;
  omni_description::RobotHull hull_;
  ObstacleSensorConfig config_;
  double pose_timeout_ = 0.5, lost_margin_ = 0.1;
  int learn_frames_ = 30, publish_every_ = 1;
  std::unique_ptr<ObstacleSensor> sensor_;
  std::optional<FloorModel> loaded_model_;
  sensor_msgs::CameraInfo model_info_;
  std::string model_frame_;
  std::mutex mutex_, pose_mutex_;
  std::condition_variable learned_;
  bool learn_requested_ = false, learn_ok_ = false, learned_at_start_ = false, pose_stale_ = false;
  std::uint64_t learn_generation_ = 0;
  std::string learn_result_, floor_status_ = "none yet", last_refusal_;
  std::deque<StampedPosition> poses_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ObstacleParamsConfig>> reconfigure_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher map_pub_;
  ros::Subscriber pose_sub_;
  ros::ServiceServer learn_srv_;
  image_transport::Publisher debug_pub_;
  std::unique_ptr<omni_description::InlineCallbackQueue> inline_queue_;  // outlives camera_sub_
  image_transport::CameraSubscriber camera_sub_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diag_timer_;
  std::uint64_t frames_ = 0, timed_ = 0, mapped_ = 0, refused_ = 0;
  double total_ms_ = 0.0, max_ms_ = 0.0;
};

}  // namespace omni_vision

PLUGINLIB_EXPORT_CLASS(omni_vision::ObstacleSensorNodelet, nodelet::Nodelet)

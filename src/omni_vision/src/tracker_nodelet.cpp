// Nodelet shell of the marker tracker: camera image + camera_info in, the pose of
// base_link in world out. Reads parameters, converts messages, calls MarkerTracker.
#include <chrono>
#include <memory>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include "omni_description/inline_callback_queue.hpp"
#include "omni_description/msg_conversions.hpp"
#include "omni_description/ros_params.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_vision/TrackerParamsConfig.h"
#include "omni_vision/camera_info_ros.hpp"
#include "omni_vision/marker_tracker.hpp"

namespace omni_vision {

class MarkerTrackerNodelet : public nodelet::Nodelet {
 public:
  // Frames are handled on the thread that delivers them, not the nodelet's queue: stop them first.
  ~MarkerTrackerNodelet() override { camera_sub_.shutdown(); }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      world_frame_ = omni_description::readParam<std::string>(pnh, "world_frame", "world");
      std::string urdf;
      if (!nh.getParam("robot_description", urdf))
        throw omni_description::ParameterError("parameter '" + nh.resolveName("robot_description") + "' is not set");
      const auto markers = omni_description::markersFromUrdf(urdf);
      layout_.centre = markers[0].position;
      layout_.heading = markers[1].position;
      layout_.radius = markers[0].radius;
      config_.centroid_sigma = omni_description::readRange(pnh, "centroid_sigma", config_.centroid_sigma, 0.0, 10.0);
      // The earlier centroid stays selectable, to compare against on the same frames.
      const std::string method = omni_description::readParam<std::string>(pnh, "centroid_method", "silhouette");
      if (method == "silhouette")
        config_.centroid = CentroidMethod::Silhouette;
      else if (method == "saturation_weighted")
        config_.centroid = CentroidMethod::SaturationWeighted;
      else
        throw omni_description::ParameterError("parameter '" + pnh.resolveName("centroid_method") + "' is '" + method +
                                               "'; allowed: silhouette or saturation_weighted");
      // The floor footprint: where the centre ball can be seen, at least this far inside the
      // image border (room for the ball itself and, in most headings, the heading ball).
      footprint_inset_px_ = omni_description::readRange(pnh, "footprint_inset_px", footprint_inset_px_, 0.0, 1000.0, false);
      footprint_max_range_ = omni_description::readRange(pnh, "footprint_max_range", footprint_max_range_, 0.0, 1000.0);
      // Checked here against the URDF's spacing: dynamic_reconfigure below only clamps to its
      // static range and would start on a tolerance that pairs anything.
      config_.pair_tolerance = omni_description::readParam(pnh, "pair_tolerance", config_.pair_tolerance);
      if (const std::string e = validate(config_, layout_); !e.empty())
        throw omni_description::ParameterError("'" + pnh.resolveName("") + "': " + e);
    } catch (const std::exception& e) {
      NODELET_FATAL("marker tracker not started: %s", e.what());
      throw;
    }
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh);
    // dynamic_reconfigure reads the YAML defaults from the private namespace.
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<TrackerParamsConfig>>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](TrackerParamsConfig& c, uint32_t) { onReconfigure(c); });

    pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("omni_vision/pose", 10);
    // base_link's position alone while the heading ball is hidden (its yaw is not measured).
    position_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("omni_vision/position", 10);
    footprint_pub_ = nh.advertise<geometry_msgs::PolygonStamped>("omni_vision/footprint", 1, true);
    image_transport::ImageTransport it(nh);
    debug_pub_ = it.advertise("omni_vision/debug_image", 1);
    mask_pub_ = it.advertise("omni_vision/mask", 1);
    // Each frame is tracked on the thread that delivers it: in the camera's nodelet manager the
    // camera's own, inside its publish(), with no hand-off to a worker thread. The pose is then
    // out before the camera takes its next frame, and in simulation before the simulated camera
    // lets the simulator run on: otherwise, at many times real time, a fix could reach the
    // fusion tens of simulated milliseconds late and look stale.
    inline_queue_ = std::make_unique<omni_description::InlineCallbackQueue>(nh.getCallbackQueue());
    ros::NodeHandle frames_nh(nh);
    frames_nh.setCallbackQueue(inline_queue_.get());
    image_transport::ImageTransport frames_it(frames_nh);
    camera_sub_ = frames_it.subscribeCamera("camera/image_raw", 2, &MarkerTrackerNodelet::onImage, this);

    diagnostics_.setHardwareID("marker_tracker");
    diagnostics_.add("marker_tracker", this, &MarkerTrackerNodelet::diagnose);
    diag_timer_ = nh.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { diagnostics_.update(); });
  }

  // Thresholds and tolerances, live; a refused set keeps the previous one.
  void onReconfigure(const TrackerParamsConfig& c) {
    omni_vision::HsvRange blue{c.blue_hue_min, c.blue_hue_max, c.blue_sat_min, c.blue_sat_max,
                               c.blue_val_min, c.blue_val_max};
    omni_vision::HsvRange green{c.green_hue_min, c.green_hue_max, c.green_sat_min, c.green_sat_max,
                                c.green_val_min, c.green_val_max};
    std::lock_guard<std::mutex> lock(mutex_);
    omni_vision::TrackerConfig next = config_;
    next.blue = blue;
    next.green = green;
    next.min_area = c.min_area;
    next.size_tolerance = c.size_tolerance;
    next.min_fill = c.min_fill;
    next.pair_tolerance = c.pair_tolerance;
    next.neighbour_hue_margin = c.neighbour_hue_margin;
    next.use_roi = c.use_roi;
    const std::string error = validate(next, layout_);
    if (!error.empty()) {
      NODELET_WARN("tracker configuration refused: %s", error.c_str());
      return;
    }
    config_ = next;
    if (tracker_) tracker_->setConfig(config_);
  }

  // (Re)builds the camera model when the intrinsics or the frame change.
  bool ensureModel(const sensor_msgs::CameraInfo& info) {
    if (tracker_ && sameCamera(info, model_info_)) return true;
    std::string why;
    const std::optional<CameraModel> camera = cameraModelOf(info, tf_buffer_, world_frame_, why);
    if (!camera) {
      NODELET_WARN_THROTTLE(2.0, "%s", why.c_str());
      return false;
    }
    try {
      tracker_ = std::make_unique<MarkerTracker>(*camera, layout_, config_);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "camera model refused: %s", e.what());
      return false;
    }
    model_info_ = info;
    model_frame_ = info.header.frame_id;
    publishFootprint(*camera, info.header.stamp);
    NODELET_INFO("tracking on %ux%u images from '%s' (coarse step %d px)", info.width, info.height,
                 model_frame_.c_str(), tracker_->coarseStep());
    return true;
  }

  void onImage(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info) {
    const auto start = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_;
    if (!ensureModel(*info)) return;
    cv_bridge::CvImageConstPtr cv;
    try {
      cv = cv_bridge::toCvShare(image, sensor_msgs::image_encodings::BGR8);  // no copy for bgr8
    } catch (const cv_bridge::Exception& e) {
      NODELET_WARN_THROTTLE(2.0, "image refused: %s", e.what());
      return;
    }
    const Detection d = tracker_->process(cv->image);
    const std::string not_finite = d.valid || d.position_only ? checkFinite(d) : std::string();
    if (!not_finite.empty()) {
      // The core refuses these already; nothing non-finite may reach the fusion whatever it does.
      ++refused_;
      last_reason_ = not_finite;
      NODELET_WARN_THROTTLE(1.0, "pose not published: %s", not_finite.c_str());
    } else if (d.valid || d.position_only) {
      if (d.valid) ++detections_;
      else {
        ++position_only_;
        last_reason_ = d.reason + " (the centre ball alone: position only)";
      }
      geometry_msgs::PoseWithCovarianceStamped pose;
      pose.header.stamp = image->header.stamp;  // the capture time, not now
      pose.header.frame_id = world_frame_;
      pose.pose.pose.position.x = d.x;
      pose.pose.pose.position.y = d.y;
      pose.pose.pose.orientation = omni_description::quaternionOf(d.yaw);
      auto& cov = pose.pose.covariance;
      const int idx[3] = {0, 1, 5};  // x, y, yaw in the 6×6 (x y z roll pitch yaw)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) cov[static_cast<std::size_t>(idx[r] * 6 + idx[c])] = d.covariance(r, c);
      // Unobserved: the robot is on the floor; and, position only, the heading.
      cov[14] = cov[21] = cov[28] = 1e6;
      if (d.position_only) cov[35] = 1e6;
      (d.valid ? pose_pub_ : position_pub_).publish(pose);
    } else {
      last_reason_ = d.reason;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms_ += ms;
    max_ms_ = std::max(max_ms_, ms);
    // Debug outputs cost time: built only while someone watches.
    if (debug_pub_.getNumSubscribers() > 0) publishDebug(*cv, d);
    if (mask_pub_.getNumSubscribers() > 0) {
      cv_bridge::CvImage mask(image->header, sensor_msgs::image_encodings::MONO8, tracker_->masks(cv->image));
      mask_pub_.publish(mask.toImageMsg());
    }
  }

  // Where base_link can be and the camera see its centre ball (which is at the robot centre,
  // INTERFACES): the image border, inset, on the plane of the ball's centre, in world.
  // Latched; sent again when the camera model changes.
  void publishFootprint(const CameraModel& camera, const ros::Time& stamp) {
    geometry_msgs::PolygonStamped msg;
    msg.header.frame_id = world_frame_;
    msg.header.stamp = stamp;
    try {
      for (const Eigen::Vector2d& v : floorFootprint(camera, layout_.centre.z(), footprint_inset_px_,
                                                     footprint_max_range_)) {
        geometry_msgs::Point32 p;
        p.x = static_cast<float>(v.x());
        p.y = static_cast<float>(v.y());
        msg.polygon.points.push_back(p);
      }
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR("no floor footprint published: %s", e.what());
      return;
    }
    footprint_pub_.publish(msg);
    NODELET_INFO("floor footprint: %zu vertices at z = %.3f m, %.0f px inside the image border",
                 msg.polygon.points.size(), layout_.centre.z(), footprint_inset_px_);
  }

  void publishDebug(const cv_bridge::CvImage& in, const Detection& d) {
    cv_bridge::CvImage out(in.header, sensor_msgs::image_encodings::BGR8, in.image.clone());
    if (d.valid) {
      cv::circle(out.image, d.centre.centroid, 6, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
      cv::circle(out.image, d.heading.centroid, 6, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
      cv::line(out.image, d.centre.centroid, d.heading.centroid, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    } else {
      cv::putText(out.image, d.reason, cv::Point(4, 14), cv::FONT_HERSHEY_PLAIN, 0.9, cv::Scalar(0, 0, 255));
    }
    debug_pub_.publish(out.toImageMsg());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double rate = frames_ ? static_cast<double>(detections_) / frames_ : 0.0;
    if (!tracker_)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for camera_info and the camera transform");
    else if (frames_ && detections_ == 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no robot in view: " + last_reason_);
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
    stat.add("frames", frames_);
    stat.add("detection rate", rate);
    stat.add("position-only frames (heading ball hidden)", position_only_);
    stat.add("mean processing (ms)", frames_ ? total_ms_ / frames_ : 0.0);
    stat.add("max processing (ms)", max_ms_);
    stat.add("last reason for no pose", last_reason_);
    stat.add("non-finite poses refused", refused_);
    frames_ = detections_ = position_only_ = 0;
    total_ms_ = max_ms_ = 0.0;
  }

  std::string world_frame_;
  MarkerLayout layout_;
  omni_vision::TrackerConfig config_;
  std::unique_ptr<MarkerTracker> tracker_;
  sensor_msgs::CameraInfo model_info_;
  std::string model_frame_;
  std::mutex mutex_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<TrackerParamsConfig>> reconfigure_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher pose_pub_, position_pub_, footprint_pub_;
  double footprint_inset_px_ = 16.0;
  double footprint_max_range_ = 10.0;
  image_transport::Publisher debug_pub_, mask_pub_;
  std::unique_ptr<omni_description::InlineCallbackQueue> inline_queue_;  // outlives camera_sub_
  image_transport::CameraSubscriber camera_sub_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diag_timer_;
  std::uint64_t frames_ = 0, detections_ = 0, refused_ = 0, position_only_ = 0;
  double total_ms_ = 0.0, max_ms_ = 0.0;
  std::string last_reason_;
};

}  // namespace omni_vision

PLUGINLIB_EXPORT_CLASS(omni_vision::MarkerTrackerNodelet, nodelet::Nodelet)

// calibrate_colours: the tracker's colour ranges from the camera's view of the robot standing
// still anywhere in view. Reads frames of camera/image_raw + camera_info, the camera pose from
// tf and the balls from robot_description, and leaves the work to ColourCalibration.
//
//   rosrun omni_vision calibrate_colours [--frames N] [--out FILE] [--base FILE]
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <tf2_ros/transform_listener.h>

#include "omni_description/ros_params.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_vision/camera_info_ros.hpp"
#include "omni_vision/colour_calibration.hpp"
#include "omni_vision/markers_yaml.hpp"

namespace {

const char* kUsage =
    "usage: rosrun omni_vision calibrate_colours [--frames N] [--out FILE] [--base FILE]\n"
    "\n"
    "Fits the marker tracker's colour ranges (the blue_* and green_* keys) to the camera's view\n"
    "of the robot, which must stand still anywhere in view; the ranges in use need not see it.\n"
    "It finds the two balls among the saturated round blobs by their size and spacing (camera\n"
    "model and URDF), fits each ball's ranges to N frames, checks them with the tracker on N\n"
    "fresh frames, and writes the markers YAML only when the tracker then finds the robot in\n"
    "99 % of them and nothing else. Exit status: 0 written, 1 refused or failed, 2 usage.\n"
    "  --frames N  frames to fit to, and again to check on (default 100, at least 10)\n"
    "  --out FILE  the markers YAML to write (default markers_calibrated.yaml)\n"
    "  --base FILE the markers YAML whose other keys are kept (default omni_vision's config/markers.yaml)\n";

struct Options {
  int frames = 100;
  std::string out = "markers_calibrated.yaml";
  std::string base;
};

bool parseArgs(const std::vector<std::string>& args, Options& o, bool& help, std::string& error) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      help = true;
      return true;
    }
    if (a != "--frames" && a != "--out" && a != "--base") {
      error = "unknown argument '" + a + "'";
      return false;
    }
    if (i + 1 >= args.size()) {
      error = a + " needs a value";
      return false;
    }
    const std::string& v = args[++i];
    if (a == "--frames") {
      try {
        std::size_t used = 0;
        o.frames = std::stoi(v, &used);
        if (used != v.size()) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        o.frames = -1;
      }
      if (o.frames < 10) {
        error = "--frames is '" + v + "'; allowed: an integer >= 10";
        return false;
      }
    } else if (a == "--out") {
      o.out = v;
    } else {
      o.base = v;
    }
  }
  return true;
}

// The newest frames with their camera_info, handed from the subscriber to the main thread.
class Frames {
 public:
  void push(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.emplace_back(image, info);
      while (queue_.size() > 2) queue_.pop_front();
    }
    cv_.notify_one();
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  bool pop(double timeout_s, sensor_msgs::ImageConstPtr& image, sensor_msgs::CameraInfoConstPtr& info) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return !queue_.empty() || !ros::ok(); }) ||
        queue_.empty())
      return false;
    std::tie(image, info) = queue_.front();
    queue_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<sensor_msgs::ImageConstPtr, sensor_msgs::CameraInfoConstPtr>> queue_;
};

constexpr double kFrameTimeout = 10.0;  // s of wall time without a frame

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "calibrate_colours", ros::init_options::AnonymousName);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  Options opt;
  bool help = false;
  std::string error;
  if (!parseArgs(args, opt, help, error)) {
    std::cerr << "calibrate_colours: " << error << "\n\n" << kUsage;
    return 2;
  }
  if (help) {
    std::cout << kUsage;
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  try {
    if (opt.base.empty()) opt.base = ros::package::getPath("omni_vision") + "/config/markers.yaml";
    const std::string base_text = omni_vision::readTextFile(opt.base);
    const omni_vision::TrackerConfig base = omni_vision::trackerConfigFromYaml(base_text, opt.base);
    if (!ros::master::check()) throw std::runtime_error("no ROS master at " + ros::master::getURI());
    ros::NodeHandle nh, pnh("~");
    const std::string world_frame = omni_description::readParam<std::string>(pnh, "world_frame", "world");
    std::string urdf;
    if (!nh.getParam("robot_description", urdf))
      throw std::runtime_error("parameter '" + nh.resolveName("robot_description") + "' is not set");
    const auto markers = omni_description::markersFromUrdf(urdf);
    omni_vision::MarkerLayout layout;
    layout.centre = markers[0].position;
    layout.heading = markers[1].position;
    layout.radius = markers[0].radius;
    omni_vision::MarkerHues nominal;
    nominal.centre = omni_vision::hueOfRgb(markers[0].rgba.head<3>());
    nominal.heading = omni_vision::hueOfRgb(markers[1].rgba.head<3>());

    tf2_ros::Buffer tf;
    tf2_ros::TransformListener listener(tf, nh);
    Frames frames;
    image_transport::ImageTransport it(nh);
    const image_transport::CameraSubscriber sub = it.subscribeCamera(
        "camera/image_raw", 5,
        [&frames](const sensor_msgs::ImageConstPtr& i, const sensor_msgs::CameraInfoConstPtr& c) { frames.push(i, c); });
    ros::AsyncSpinner spinner(1);
    spinner.start();

    const auto next = [&](sensor_msgs::CameraInfoConstPtr& info) {
      sensor_msgs::ImageConstPtr image;
      if (!frames.pop(kFrameTimeout, image, info))
        throw std::runtime_error(ros::ok() ? "no frame on " + sub.getTopic() + " for 10 s" : "interrupted");
      return cv_bridge::toCvShare(image, sensor_msgs::image_encodings::BGR8)->image;
    };

    // The camera model of the first frame whose camera pose tf knows.
    std::optional<omni_vision::CameraModel> camera;
    sensor_msgs::CameraInfoConstPtr info;
    std::string why;
    while (!camera) {
      next(info);
      camera = omni_vision::cameraModelOf(*info, tf, world_frame, why);
      if (!camera && elapsed() > kFrameTimeout) throw std::runtime_error(why);
    }
    std::printf("calibrate_colours: %ux%u frames from '%s'; balls of %.0f mm at %.3f m spacing (robot_description); "
                "ranges before from '%s'\n",
                info->width, info->height, info->header.frame_id.c_str(), 2000.0 * layout.radius,
                omni_vision::markerSpacing(layout), opt.base.c_str());

    omni_vision::CalibrationOptions options;
    options.pairs.pair_tolerance = base.pair_tolerance;
    options.blobs.size_tolerance = base.size_tolerance;
    omni_vision::ColourCalibration calibration(*camera, layout, nominal, base, options);
    const sensor_msgs::CameraInfo first = *info;
    const auto frame = [&] {
      const cv::Mat image = next(info);
      if (!omni_vision::sameCamera(*info, first)) throw std::runtime_error("the camera_info changed while calibrating");
      return image;
    };
    for (int i = 0; i < opt.frames; ++i) calibration.addFrame(frame());
    const omni_vision::ColourFit& fit = calibration.fit();
    std::printf("%s", calibration.describeFit().c_str());
    if (!fit.ok) {
      std::printf("refused: %s\n", fit.reason.c_str());
      std::printf("nothing written (%.1f s)\n", elapsed());
      return 1;
    }
    frames.clear();
    for (int i = 0; i < opt.frames; ++i) calibration.check(frame());
    std::printf("%s", calibration.describeCheck().c_str());
    std::printf("confidence: %s\n", calibration.confidence().c_str());
    if (!calibration.passed()) {
      std::printf("nothing written (%.1f s)\n", elapsed());
      return 1;
    }
    const omni_vision::ColourCheck& check = calibration.checked();
    char note[512];
    const std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    std::snprintf(note, sizeof note,
                  "colour ranges fitted on %zu frames (%s, %ux%u), checked on %zu more: detected %.1f %%, "
                  "with the ranges before %.1f %%.\nThe other keys are those of %s.",
                  fit.frames, when, info->width, info->height, check.frames, 100.0 * check.rate(),
                  100.0 * check.baseRate(), opt.base.c_str());
    omni_vision::writeTextFile(opt.out, omni_vision::withColourRanges(base_text, fit.config, note));
    std::printf("wrote %s (%.1f s)\n", opt.out.c_str(), elapsed());
    std::string set;
    for (const auto& [name, r] : {std::pair<const char*, const omni_vision::HsvRange*>{"blue", &fit.config.blue},
                                  {"green", &fit.config.green}}) {
      char keys[256];
      std::snprintf(keys, sizeof keys,
                    "%s%s_hue_min: %.1f, %s_hue_max: %.1f, %s_sat_min: %d, %s_sat_max: %d, %s_val_min: %d, %s_val_max: %d",
                    set.empty() ? "" : ", ", name, r->hue_min, name, r->hue_max, name, r->sat_min, name, r->sat_max, name,
                    r->val_min, name, r->val_max);
      set += keys;
    }
    std::printf("use it: roslaunch omni_system robot.launch markers:=%s (sim.launch and vision.launch alike), or on the "
                "running tracker:\n  rosrun dynamic_reconfigure dynparam set /marker_tracker \"{%s}\"\n",
                opt.out.c_str(), set.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_colours: %s\n", e.what());
    return 1;
  }
  return 0;
}

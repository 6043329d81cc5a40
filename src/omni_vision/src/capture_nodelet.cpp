// Camera capture nodelet: frames from a V4L2 device, a device index or a video file
// (cv::VideoCapture) to camera/image_raw + camera/camera_info (bgr8), with camera_info from
// camera_info_manager, reconnection when the device vanishes, and diagnostics.
//
// Private parameters (checked at start; a bad value stops the nodelet with a message naming the
// parameter, its value and what is allowed):
//   video_device      /dev/videoN, a device index (0, "0") or a video file path (default /dev/video0)
//   frame_id          frame of the images (default camera_optical_frame)
//   camera_name       camera_info_manager's name (default camera)
//   camera_info_url   calibration URL (file://, package://); empty: camera_info_manager's default
//                     ${ROS_HOME}/camera_info/${camera_name}.yaml, uncalibrated if missing
//   fps               0: the source's own rate (a file's FPS, else 30); > 0: playback rate for a
//                     file, the rate requested from a device (default 0)
//   loop              restart a file at its end (default false)
//   width, height     frame size requested from a device, 0 leaves it (default 0)
//   reconnect_period  seconds between attempts to reopen a lost source (default 1)
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <camera_info_manager/camera_info_manager.h>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/image_encodings.h>

#include "omni_description/guarded_thread.hpp"
#include "omni_description/ros_params.hpp"

namespace omni_vision {

namespace {

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;
using SteadyClock = std::chrono::steady_clock;

constexpr double kDefaultFileFps = 30.0;
constexpr double kMaxFps = 1000.0;
constexpr int kMaxFrameSide = 16384;
// Consecutive failed grabs after which a live source counts as lost.
constexpr int kLostAfterFailures = 5;

enum class SourceKind { Device, File, Stream };

struct Source {
  SourceKind kind = SourceKind::Device;
  int index = -1;    // a device index, when >= 0
  std::string path;  // device path, file path or stream URL
  std::string text;  // for messages and the diagnostics' hardware id
};

bool isDigits(const std::string& s) {
  return !s.empty() && s.size() < 9 && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

bool isCharDevice(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

Source readSource(const ros::NodeHandle& pnh) {
  const std::string name = pnh.resolveName("video_device");
  const std::string allowed =
      "; allowed: a V4L2 device path (/dev/video0), a device index >= 0 or a video file path";
  Source s;
  XmlRpc::XmlRpcValue raw;
  if (!pnh.getParam("video_device", raw)) {
    s.path = "/dev/video0";
  } else if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    const int index = static_cast<int>(raw);
    if (index < 0) throw ParameterError("parameter '" + name + "' is " + std::to_string(index) + allowed);
    s.index = index;
  } else if (raw.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string v = static_cast<std::string>(raw);
    if (v.empty()) throw ParameterError("parameter '" + name + "' is empty" + allowed);
    if (isDigits(v)) s.index = std::stoi(v);
    else s.path = v;
  } else {
    throw ParameterError("parameter '" + name + "' has the wrong type" + allowed);
  }
  if (s.index >= 0) {
    s.kind = SourceKind::Device;
    s.text = "video device index " + std::to_string(s.index);
  } else if (s.path.rfind("/dev/", 0) == 0 || isCharDevice(s.path)) {
    s.kind = SourceKind::Device;
    s.text = "video device " + s.path;
  } else if (s.path.find("://") != std::string::npos) {
    s.kind = SourceKind::Stream;
    s.text = "video stream " + s.path;
  } else {
    s.kind = SourceKind::File;
    s.text = "video file " + s.path;
  }
  return s;
}

std::string formatDouble(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

int readSide(const ros::NodeHandle& pnh, const std::string& name) {
  const int v = readParam<int>(pnh, name, 0);
  if (v < 0 || v > kMaxFrameSide)
    throw ParameterError("parameter '" + pnh.resolveName(name) + "' is " + std::to_string(v) +
                         "; allowed: 0 (leave the device's size) or an integer in [1, " +
                         std::to_string(kMaxFrameSide) + "] (pixels)");
  return v;
}

}  // namespace

class CaptureNodelet : public nodelet::Nodelet {
 public:
  ~CaptureNodelet() override { stop(); }

 private:
  enum class State { Starting, Streaming, Lost, Ended };

  void onInit() override {
    try {
      readParameters();
    } catch (const std::exception& e) {
      NODELET_FATAL("capture not started: %s", e.what());
      // The camera_info service goes now: Debian's nodelet loader deletes a nodelet that threw
      // after its callback queues (ros/nodelet_core#121, fixed upstream in #122), and its
      // ServiceServer would unadvertise through a freed queue (ASan: SEGV in drop()).
      info_manager_.reset();
      throw;
    }
    ros::NodeHandle nh = getNodeHandle();
    image_transport_ = std::make_unique<image_transport::ImageTransport>(nh);
    publisher_ = image_transport_->advertiseCamera("camera/image_raw", 5);

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, getPrivateNodeHandle(), getName());
    updater_->setHardwareID(source_.text);
    updater_->add("Capture", this, &CaptureNodelet::diagnose);
    diag_timer_ = nh.createTimer(ros::Duration(0.1), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> lock(diag_mutex_);
      updater_->update();
    });

    NODELET_INFO("capturing from %s, publishing %s (frame '%s')", source_.text.c_str(),
                 nh.resolveName("camera/image_raw").c_str(), frame_id_.c_str());
    running_ = true;
    // An exception here ends the process: with no frames the fusion's pose stops and with it
    // the follower, so nothing is left to do but exit non-zero.
    thread_ = omni_description::guardedThread(getName() + "/grab", [this] { grabLoop(); }, nullptr);
  }

  void readParameters() {
    ros::NodeHandle pnh = getPrivateNodeHandle();
    source_ = readSource(pnh);
    frame_id_ = readParam<std::string>(pnh, "frame_id", "camera_optical_frame");
    if (frame_id_.empty())
      throw ParameterError("parameter '" + pnh.resolveName("frame_id") +
                           "' is empty; allowed: a tf frame name");
    const std::string camera_name = readParam<std::string>(pnh, "camera_name", "camera");
    const std::string url = readParam<std::string>(pnh, "camera_info_url", "");

    fps_ = readParam<double>(pnh, "fps", 0.0);
    if (!(std::isfinite(fps_) && fps_ >= 0.0 && fps_ <= kMaxFps))
      throw ParameterError("parameter '" + pnh.resolveName("fps") + "' is " + formatDouble(fps_) +
                           "; allowed: 0 (the source's own rate) or a number in (0, " +
                           formatDouble(kMaxFps) + "] (frames per second)");
    loop_ = readParam<bool>(pnh, "loop", false);
    width_ = readSide(pnh, "width");
    height_ = readSide(pnh, "height");
    reconnect_period_ = readRange(pnh, "reconnect_period", 1.0, 0.0, 3600.0);
    if (source_.kind == SourceKind::File && (width_ > 0 || height_ > 0))
      NODELET_WARN("width/height are requests to a device; the video file keeps its own size");
    if (source_.kind != SourceKind::File && loop_)
      NODELET_WARN("loop applies to video files only; ignored for %s", source_.text.c_str());

    // The camera's namespace, so that camera_calibration's set_camera_info reaches it.
    ros::NodeHandle camera_nh(getNodeHandle(), "camera");
    info_manager_ = std::make_unique<camera_info_manager::CameraInfoManager>(camera_nh);
    if (!info_manager_->setCameraName(camera_name))
      throw ParameterError("parameter '" + pnh.resolveName("camera_name") + "' is '" + camera_name +
                           "'; allowed: a non-empty name of letters, digits and '_'");
    if (!info_manager_->validateURL(url))
      throw ParameterError("parameter '" + pnh.resolveName("camera_info_url") + "' is '" + url +
                           "'; allowed: empty (${ROS_HOME}/camera_info/" + camera_name +
                           ".yaml), a file:// or a package:// URL");
    info_manager_->loadCameraInfo(url);
    if (!info_manager_->isCalibrated())
      NODELET_WARN("camera '%s' is uncalibrated (camera_info_url '%s'): camera_info carries no "
                   "intrinsics; calibrate it with camera_calibration (see the README)",
                   camera_name.c_str(), url.c_str());
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(wait_mutex_);
      running_ = false;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    diag_timer_.stop();
  }

  // Sleeps until `until` or stop(); false when stopping.
  bool sleepUntil(SteadyClock::time_point until) {
    std::unique_lock<std::mutex> lock(wait_mutex_);
    wake_.wait_until(lock, until, [this] { return !running_; });
    return running_;
  }
  bool sleepFor(double seconds) {
    return sleepUntil(SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                               std::chrono::duration<double>(seconds)));
  }

  // Opens the source; on failure `why` says what went wrong.
  bool open(std::string& why) {
    capture_.release();
    if (source_.index < 0 && source_.kind != SourceKind::Stream && !exists(source_.path)) {
      why = "no such " + std::string(source_.kind == SourceKind::File ? "file" : "device") + " '" +
            source_.path + "'";
      return false;
    }
    const int preferred = source_.kind == SourceKind::Device ? cv::CAP_V4L2 : cv::CAP_FFMPEG;
    try {
      if (source_.index >= 0) {
        if (!capture_.open(source_.index, preferred)) capture_.open(source_.index, cv::CAP_ANY);
      } else {
        if (!capture_.open(source_.path, preferred)) capture_.open(source_.path, cv::CAP_ANY);
      }
    } catch (const cv::Exception& e) {
      why = std::string("OpenCV: ") + e.what();
      capture_.release();
      return false;
    }
    if (!capture_.isOpened()) {
      why = "cv::VideoCapture cannot open it";
      return false;
    }
    double expected = 0.0;
    if (source_.kind == SourceKind::File) {
      const double file_fps = capture_.get(cv::CAP_PROP_FPS);
      const double own = std::isfinite(file_fps) && file_fps > 0.0 && file_fps <= kMaxFps ? file_fps
                                                                                           : kDefaultFileFps;
      expected = fps_ > 0.0 ? fps_ : own;
      frame_period_ = 1.0 / expected;
    } else {
      if (width_ > 0) capture_.set(cv::CAP_PROP_FRAME_WIDTH, width_);
      if (height_ > 0) capture_.set(cv::CAP_PROP_FRAME_HEIGHT, height_);
      if (fps_ > 0.0) capture_.set(cv::CAP_PROP_FPS, fps_);
      const double device_fps = capture_.get(cv::CAP_PROP_FPS);
      expected = std::isfinite(device_fps) && device_fps > 0.0 ? device_fps : fps_;
      const int w = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
      const int h = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
      if ((width_ > 0 && w != width_) || (height_ > 0 && h != height_))
        NODELET_WARN("%s gives %dx%d frames, not the requested %dx%d", source_.text.c_str(), w, h,
                     width_, height_);
      if (fps_ > 0.0 && expected > 0.0 && std::abs(expected - fps_) > 0.5)
        NODELET_WARN("%s runs at %.1f fps, not the requested %.1f", source_.text.c_str(), expected, fps_);
    }
    std::lock_guard<std::mutex> lock(stats_mutex_);
    expected_rate_ = expected;
    backend_ = capture_.getBackendName();
    return true;
  }

  void setState(State state, const std::string& reason) {
    bool changed = false;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      changed = state != state_ || reason != state_reason_;
      state_ = state;
      state_reason_ = reason;
      if (state == State::Lost || state == State::Ended) last_frame_stamp_ = ros::Time();
      if (changed) {
        // A new rate window: the frames of the old state say nothing about the new one.
        rate_window_start_ = SteadyClock::now();
        rate_window_frames_ = frames_published_;
        rate_valid_ = false;
        measured_rate_ = 0.0;
      }
    }
    if (changed) {
      std::lock_guard<std::mutex> lock(diag_mutex_);
      updater_->force_update();
    }
  }

  void grabLoop() {
    bool open_ok = false;
    bool was_lost = false;
    int consecutive_failures = 0;
    int frames_since_open = 0;
    SteadyClock::time_point next_due = SteadyClock::now();
    // The source is lost or will not open: say why (once, until it opens again), show it on
    // the diagnostics and wait a reconnect period. `what_now` leads the log's "retrying".
    // False when stopping.
    auto lost = [&](const std::string& reason, const char* what_now) {
      if (!was_lost) NODELET_ERROR("%s; %sretrying every %.1f s", reason.c_str(), what_now, reconnect_period_);
      was_lost = true;
      setState(State::Lost, reason);
      return sleepFor(reconnect_period_);
    };
    while (running_) {
      if (!open_ok) {
        std::string why;
        if (!open(why)) {
          if (!lost("cannot open " + source_.text + ": " + why, "")) break;
          continue;
        }
        open_ok = true;
        frames_since_open = 0;
        consecutive_failures = 0;
        next_due = SteadyClock::now();
        if (was_lost) {
          std::lock_guard<std::mutex> lock(stats_mutex_);
          ++reconnects_;
        }
        NODELET_INFO("opened %s (%s backend, %.1f fps)", source_.text.c_str(), backend_.c_str(),
                     expected_rate_);
        was_lost = false;
        setState(State::Streaming, "");
      }

      if (source_.kind == SourceKind::File) {
        if (!sleepUntil(next_due)) break;
        const auto period = std::chrono::duration_cast<SteadyClock::duration>(
            std::chrono::duration<double>(frame_period_));
        next_due += period;
        // More than a frame behind (a slow decoder, a busy machine): restart the schedule
        // rather than burst.
        if (SteadyClock::now() > next_due + period) next_due = SteadyClock::now();
      }

      const bool grabbed = capture_.grab();
      const ros::Time stamp = ros::Time::now();
      cv::Mat frame;
      if (grabbed && !(capture_.retrieve(frame) && !frame.empty())) {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++failed_grabs_;
        continue;
      }
      if (!grabbed) {
        if (source_.kind == SourceKind::File) {
          capture_.release();
          open_ok = false;
          if (frames_since_open == 0) {
            // Opened, yet not one frame: a broken file. Treat it as lost, not as a loop.
            {
              std::lock_guard<std::mutex> lock(stats_mutex_);
              ++failed_grabs_;
            }
            if (!lost(source_.text + " has no readable frame", "")) break;
          } else if (loop_) {
            std::lock_guard<std::mutex> lock(stats_mutex_);
            ++loops_;
          } else {
            NODELET_INFO("end of %s after %d frames; loop is false, so no more frames",
                         source_.text.c_str(), frames_since_open);
            setState(State::Ended, "end of the video file (loop is false): no more frames");
            std::unique_lock<std::mutex> lock(wait_mutex_);
            wake_.wait(lock, [this] { return !running_; });
            break;
          }
          continue;
        }
        ++consecutive_failures;
        {
          std::lock_guard<std::mutex> lock(stats_mutex_);
          ++failed_grabs_;
        }
        const bool vanished = source_.index < 0 && source_.kind == SourceKind::Device && !exists(source_.path);
        if (vanished || consecutive_failures >= kLostAfterFailures) {
          capture_.release();
          open_ok = false;
          const std::string reason =
              source_.text + (vanished ? " vanished" : " gives no frames (" +
                                                          std::to_string(consecutive_failures) +
                                                          " failed grabs in a row)");
          // was_lost is false here (the source was open), so this always logs.
          if (!lost(reason, "publishing nothing, ")) break;
        } else if (!sleepFor(0.01)) {
          break;
        }
        continue;
      }
      consecutive_failures = 0;
      ++frames_since_open;
      publish(frame, stamp);
    }
    capture_.release();
  }

  void publish(cv::Mat& frame, const ros::Time& stamp) {
    if (frame.depth() == CV_16U) frame.convertTo(frame, CV_8U, 1.0 / 256.0);
    if (frame.depth() != CV_8U) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++failed_grabs_;
      return;
    }
    if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
    else if (frame.channels() == 4) cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);
    else if (frame.channels() != 3) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++failed_grabs_;
      return;
    }

    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = frame_id_;
    sensor_msgs::ImagePtr image = cv_bridge::CvImage(header, sensor_msgs::image_encodings::BGR8, frame).toImageMsg();
    auto info = boost::make_shared<sensor_msgs::CameraInfo>(info_manager_->getCameraInfo());
    const bool calibrated = info_manager_->isCalibrated();
    bool mismatch = false;
    if (!calibrated) {
      info->width = frame.cols;
      info->height = frame.rows;
    } else if (info->width != static_cast<unsigned>(frame.cols) || info->height != static_cast<unsigned>(frame.rows)) {
      mismatch = true;
    }
    info->header = header;

    bool warn_mismatch = false;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      if (!last_frame_stamp_.isZero() && expected_rate_ > 0.0 && source_.kind != SourceKind::File) {
        const double gap = (stamp - last_frame_stamp_).toSec();
        const double period = 1.0 / expected_rate_;
        if (gap > 1.5 * period) dropped_frames_ += static_cast<std::uint64_t>(std::lround(gap / period)) - 1;
      }
      last_frame_stamp_ = stamp;
      ++frames_published_;
      frame_width_ = frame.cols;
      frame_height_ = frame.rows;
      calibrated_ = calibrated;
      const std::string size = std::to_string(info->width) + "x" + std::to_string(info->height) +
                               " vs " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows);
      if (mismatch && size != mismatch_reported_) {
        mismatch_reported_ = size;
        warn_mismatch = true;
      }
      if (!mismatch) mismatch_reported_.clear();
      size_mismatch_ = mismatch;
    }
    if (warn_mismatch)
      NODELET_WARN("the calibration is for %ux%u images but %s gives %dx%d frames: camera_info does "
                   "not fit the images",
                   info->width, info->height, source_.text.c_str(), frame.cols, frame.rows);
    publisher_.publish(image, info);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    const auto now = SteadyClock::now();
    const double window = std::chrono::duration<double>(now - rate_window_start_).count();
    if (window >= 0.5) {
      measured_rate_ = static_cast<double>(frames_published_ - rate_window_frames_) / window;
      rate_valid_ = true;
      rate_window_start_ = now;
      rate_window_frames_ = frames_published_;
    }
    using diagnostic_msgs::DiagnosticStatus;
    switch (state_) {
      case State::Starting:
        stat.summary(DiagnosticStatus::WARN, "opening " + source_.text);
        break;
      case State::Lost:
        stat.summary(DiagnosticStatus::ERROR, state_reason_ + "; retrying every " +
                                                  formatDouble(reconnect_period_) + " s");
        break;
      case State::Ended:
        stat.summary(DiagnosticStatus::WARN, state_reason_);
        break;
      case State::Streaming:
        if (rate_valid_ && expected_rate_ > 0.0 && measured_rate_ < 0.5 * expected_rate_)
          stat.summaryf(DiagnosticStatus::WARN, "frame rate %.1f Hz, expected %.1f Hz", measured_rate_,
                        expected_rate_);
        else if (size_mismatch_)
          stat.summary(DiagnosticStatus::WARN, "camera_info does not fit the frames (" + mismatch_reported_ + ")");
        else
          stat.summary(DiagnosticStatus::OK, calibrated_ ? "streaming" : "streaming, uncalibrated");
        break;
    }
    stat.add("source", source_.text);
    stat.add("backend", backend_);
    stat.add("frame rate (Hz)", measured_rate_);
    stat.add("expected rate (Hz)", expected_rate_);
    stat.add("frames published", frames_published_);
    stat.add("failed grabs", failed_grabs_);
    stat.add("dropped frames", dropped_frames_);
    stat.add("reconnects", reconnects_);
    if (source_.kind == SourceKind::File) stat.add("loops", loops_);
    stat.add("frame size", std::to_string(frame_width_) + "x" + std::to_string(frame_height_));
    stat.add("calibrated", calibrated_ ? "true" : "false");
  }

  // Parameters.
  Source source_;
  std::string frame_id_;
  double fps_ = 0.0;
  bool loop_ = false;
  int width_ = 0, height_ = 0;
  double reconnect_period_ = 1.0;

  std::unique_ptr<camera_info_manager::CameraInfoManager> info_manager_;
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  image_transport::CameraPublisher publisher_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::mutex diag_mutex_;  // the updater is driven from the timer and the grab thread
  ros::Timer diag_timer_;

  // The grab thread and its stop signal.
  cv::VideoCapture capture_;  // grab thread only
  double frame_period_ = 1.0 / kDefaultFileFps;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::mutex wait_mutex_;
  std::condition_variable wake_;

  // Shared with the diagnostics, under stats_mutex_.
  std::mutex stats_mutex_;
  State state_ = State::Starting;
  std::string state_reason_;
  std::string backend_;
  double expected_rate_ = 0.0;
  double measured_rate_ = 0.0;
  bool rate_valid_ = false;
  SteadyClock::time_point rate_window_start_;
  std::uint64_t rate_window_frames_ = 0;
  std::uint64_t frames_published_ = 0;
  std::uint64_t failed_grabs_ = 0;
  std::uint64_t dropped_frames_ = 0;
  std::uint64_t reconnects_ = 0;
  std::uint64_t loops_ = 0;
  ros::Time last_frame_stamp_;
  int frame_width_ = 0, frame_height_ = 0;
  bool calibrated_ = false;
  bool size_mismatch_ = false;
  std::string mismatch_reported_;
};

}  // namespace omni_vision

PLUGINLIB_EXPORT_CLASS(omni_vision::CaptureNodelet, nodelet::Nodelet)

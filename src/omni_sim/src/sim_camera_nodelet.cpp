// omni_sim/SimCamera: the simulated overhead camera, a lockstep client of the simulator.
//
// Frame k is captured at the simulated time t_k = k / fps, rendered from the simulator's state
// (/sim/state: the robot's true pose, interpolated between the two samples around t_k, and the
// obstacles of the last sample at or before t_k) and published on
// camera/image_raw + camera/camera_info at t_k + latency, stamped t_k. After each frame it
// tells the simulator (/sim/sync, omni_msgs/SimSync) how far it may run: to the first cycle
// at or after the next publication time, so that every image reaches its subscribers at the
// simulated time it is due, at any sim_speed.
//
// camera_clock_offset (s) simulates a camera computer whose clock is ahead of the control
// computer's (the paper's two-PC split, sim.launch pc:=vision): every stamp is
// t_k + offset, while capture and publication stay at t_k and t_k + latency. Negative: the
// clock is behind (frames whose stamp would fall before time 0 are not taken).
//
// /sim/light (std_msgs/Float64) sets the room's light factor from the next frame on.
//
// All the work is done on one thread of its own; the subscriber callbacks only store the
// clock, the state and the light.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <boost/make_shared.hpp>
#include <camera_info_manager/camera_info_manager.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <omni_msgs/SimState.h>
#include <omni_msgs/SimSync.h>
#include <pluginlib/class_list_macros.hpp>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Float64.h>

#include "omni_description/guarded_thread.hpp"
#include "omni_description/inline_callback_queue.hpp"
#include "omni_description/lockstep_client.hpp"
#include "omni_description/ros_params.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_hw/loop_timing.hpp"
#include "omni_sim/frame_scheduler.hpp"
#include "omni_sim/obstacle_ros.hpp"
#include "omni_sim/sim_camera_renderer.hpp"

namespace omni_sim {

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;

namespace {

constexpr double kTimeEps = 1e-6;  // s: stamps are whole nanoseconds, frame times are not
constexpr double kDefaultStep = 0.002;  // the control loop's default period, until measured

std::string quoted(const ros::NodeHandle& nh, const std::string& name) {
  return "parameter '" + nh.resolveName(name) + "'";
}

// The calibration file's name without folder and extension, as the camera name (so that
// camera_info_manager finds the name it expects in the file).
std::string cameraNameOf(const std::string& url) {
  std::string stem = url.substr(url.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  const bool ok = !stem.empty() && std::all_of(stem.begin(), stem.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
  return ok ? stem : "camera";
}

// A list parameter of `count` numbers, each checked by `ok`; `fallback` when it is not set
// or is an empty list. The error names the parameter, its value and `allowed`.
std::vector<double> readNumbers(const ros::NodeHandle& nh, const std::string& name, std::size_t count,
                                const std::function<bool(double)>& ok, const std::string& allowed,
                                const std::vector<double>& fallback) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return fallback;
  std::vector<double> values;
  bool good = raw.getType() == XmlRpc::XmlRpcValue::TypeArray;
  for (int i = 0; good && i < raw.size(); ++i) {
    if (raw[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) values.push_back(static_cast<double>(raw[i]));
    else if (raw[i].getType() == XmlRpc::XmlRpcValue::TypeInt) values.push_back(static_cast<int>(raw[i]));
    else good = false;
  }
  if (good && values.empty()) return fallback;
  good = good && values.size() == count && std::all_of(values.begin(), values.end(), ok);
  if (good) return values;
  std::ostringstream s;
  s << quoted(nh, name) << " is ";
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeString) s << "'" << static_cast<std::string>(raw) << "'";
  else if (good || raw.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    s << "[";
    for (int i = 0; i < raw.size(); ++i) s << (i ? ", " : "") << raw[i];
    s << "]";
  } else {
    s << raw;
  }
  s << "; allowed: " << allowed;
  throw ParameterError(s.str());
}

using Obstacles = std::shared_ptr<const std::vector<Obstacle>>;

struct TruthSample {
  double stamp = 0.0;
  Eigen::Vector3d position{0.0, 0.0, 0.0};
  Eigen::Quaterniond orientation{1.0, 0.0, 0.0, 0.0};
  Obstacles obstacles;  // shared by the samples between two changes
};


}  // namespace

class SimCameraNodelet : public nodelet::Nodelet {
 public:
  ~SimCameraNodelet() override {
    // The callbacks run on roscpp's network thread, not the nodelet's queue: stop them first.
    clock_sub_.shutdown();
    truth_sub_.shutdown();
    light_sub_.shutdown();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  struct Pending {
    std::uint64_t k = 0;
    sensor_msgs::ImagePtr image;
  };

  void onInit() override {
    try {
      readParameters();
    } catch (const std::exception& e) {
      NODELET_FATAL("sim camera not started: %s", e.what());
      throw;
    }
    ros::NodeHandle& nh = getNodeHandle();
    image_transport::ImageTransport it(nh);
    // At sim_speed 0 frames come as fast as the CPU renders them; a slow subscriber in another
    // process (a python test under load) fell 30 frames behind once and lost frames. 120 frames
    // of 320x240 are 28 MB at most, per such subscriber.
    camera_pub_ = it.advertiseCamera("camera/image_raw", 120);
    sync_.advertise(nh, getName());
    // Handled on roscpp's network thread as they arrive: they only store and wake the camera
    // thread, and at each frame the simulator waits for the ground truth to get here.
    // The simulator's clock itself, past any remapping of the nodelet's: its loader keeps off
    // /clock, which it has no use for.
    ros::NodeHandle clock_nh;
    clock_sub_ = omni_description::subscribeInline(clock_nh, "/clock", 100, &SimCameraNodelet::onClock, this, inline_queue_);
    truth_sub_ = omni_description::subscribeInline(nh, "/sim/state", 1000, &SimCameraNodelet::onTruth, this, inline_queue_);
    light_sub_ = nh.subscribe("/sim/light", 10, &SimCameraNodelet::onLight, this);
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, getPrivateNodeHandle(), getName());
    updater_->setHardwareID("sim_camera");
    updater_->add("sim_camera", this, &SimCameraNodelet::diagnose);
    NODELET_INFO("sim camera: %dx%d at %.1f fps (latency %.3f s, clock offset %+.3f s), true camera h = %.3f m, "
                 "tilt %.2f deg, %zu markers%s%s; lockstep client '%s'",
                 intrinsics_.width, intrinsics_.height, schedule_->config().fps, schedule_->config().latency,
                 schedule_->config().clock_offset, pose_.height,
                 pose_.tilt * 180.0 / M_PI, scene_.markers.size(),
                 settings_.distractors ? ", distractors" : "", settings_.extra_balls.empty() ? "" : ", a decoy marker pair",
                 getName().c_str());
    // An exception here ends the process: with no frames the fusion's pose stops and with it
    // the follower, so nothing is left to do but exit non-zero.
    thread_ = omni_description::guardedThread(getName() + "/render", [this] { run(); }, nullptr);
  }

  void readParameters() {
    const ros::NodeHandle& pnh = getPrivateNodeHandle();
    const ros::NodeHandle& nh = getNodeHandle();

    // Intrinsics: the calibration file of the camera simulated.
    const std::string url =
        readParam<std::string>(pnh, "camera_info_url", "package://omni_vision/config/seed_camera.yaml");
    camera_info_manager::CameraInfoManager manager(ros::NodeHandle(nh, "camera"), cameraNameOf(url));
    if (!manager.validateURL(url))
      throw ParameterError(quoted(pnh, "camera_info_url") + " is '" + url +
                           "'; allowed: a file:// or package:// URL of a camera_info YAML");
    if (!manager.loadCameraInfo(url) || !manager.isCalibrated())
      throw ParameterError(quoted(pnh, "camera_info_url") + " is '" + url +
                           "': no calibration could be read from it; allowed: a camera_info YAML");
    info_ = manager.getCameraInfo();
    const std::string& model = info_.distortion_model;
    const std::size_t nd = info_.D.size();
    const bool model_ok = nd == 0 || std::all_of(info_.D.begin(), info_.D.end(), [](double d) { return d == 0.0; }) ||
                          (model == "plumb_bob" && (nd == 4 || nd == 5)) ||
                          (model == "rational_polynomial" && nd == 8);
    if (!model_ok)
      throw ParameterError(quoted(pnh, "camera_info_url") + " ('" + url + "') has distortion model '" + model +
                           "' with " + std::to_string(nd) +
                           " coefficients; allowed: plumb_bob (5) or rational_polynomial (8)");
    intrinsics_.width = static_cast<int>(info_.width);
    intrinsics_.height = static_cast<int>(info_.height);
    intrinsics_.K = cv::Matx33d(info_.K[0], info_.K[1], info_.K[2], info_.K[3], info_.K[4], info_.K[5],
                                info_.K[6], info_.K[7], info_.K[8]);
    intrinsics_.D.assign(info_.D.begin(), info_.D.end());

    // The true camera pose (what the calibration should find).
    pose_.height = readRange(pnh, "true_camera_height", 1.83, 0.0, 100.0);
    const double tilt_deg = readParam(pnh, "true_camera_tilt_deg", 45.47);
    if (!(std::isfinite(tilt_deg) && tilt_deg > 0.0 && tilt_deg < 90.0)) {
      std::ostringstream s;
      s << quoted(pnh, "true_camera_tilt_deg") << " is " << tilt_deg << "; allowed: a number in (0, 90)";
      throw ParameterError(s.str());
    }
    pose_.tilt = tilt_deg * M_PI / 180.0;

    FrameScheduler::Config timing;
    timing.fps = readRange(pnh, "fps", 30.0, 0.0, 1000.0);
    timing.latency = readRange(pnh, "latency", 0.0, 0.0, 10.0, false);
    // Beyond +-10 s a clock is not "off", it is unset; the fusion refuses fixes far sooner.
    timing.clock_offset = readRange(pnh, "camera_clock_offset", 0.0, -10.0, 10.0, false);
    schedule_ = std::make_unique<FrameScheduler>(timing);
    settings_.noise = readRange(pnh, "noise", 1.0, 0.0, 25.0, false);
    settings_.blur = readRange(pnh, "blur", 0.0, 0.0, 20.0, false);
    settings_.light = readRange(pnh, "light", 1.0, 0.0, 10.0, false);
    settings_.distractors = readParam(pnh, "distractors", false);
    const int seed = readParam(pnh, "seed", 1);
    if (seed < 0)
      throw ParameterError(quoted(pnh, "seed") + " is " + std::to_string(seed) + "; allowed: an integer >= 0");
    settings_.seed = static_cast<std::uint64_t>(seed);
    frame_id_ = readParam<std::string>(pnh, "frame_id", "camera_optical_frame");
    if (frame_id_.empty()) throw ParameterError(quoted(pnh, "frame_id") + " is ''; allowed: a frame name");

    // The robot as the URDF describes it: the marker balls, and the chassis cylinder.
    const std::string urdf = readParam<std::string>(nh, "robot_description", "");
    if (urdf.empty())
      throw ParameterError(quoted(nh, "robot_description") +
                           " is not set; load the URDF (omni_description/urdf/omni.urdf)");
    try {
      for (const auto& m : omni_description::markersFromUrdf(urdf)) {
        SimBall b;
        b.centre = m.position;
        b.radius = m.radius;
        b.rgb = m.rgba.head<3>().cwiseMax(0.0).cwiseMin(1.0);
        scene_.markers.push_back(b);
      }
      const omni_description::SimRobotModel model = omni_description::simModelFromUrdf(urdf, omni_description::defaultWheelJoints());
      scene_.chassis_radius = model.body_radius;
      scene_.chassis_height = model.body_height;
      scene_.chassis_centre_z = model.body_z;
    } catch (const std::runtime_error& e) {
      throw ParameterError(quoted(nh, "robot_description") + ": " + e.what());
    }

    // The balls' true colours, when they differ from the URDF's (centre first, as the URDF's
    // markers come): what the tracker's thresholds are calibrated against.
    const auto unit = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
    const char* rgb_names[] = {"marker_center_rgb", "marker_heading_rgb"};
    for (std::size_t i = 0; i < 2 && i < scene_.markers.size(); ++i) {
      Eigen::Vector3d& rgb = scene_.markers[i].rgb;
      const std::vector<double> v = readNumbers(pnh, rgb_names[i], 3, unit, "[r, g, b], three numbers in [0, 1]; empty: the URDF's colour",
                                                {rgb.x(), rgb.y(), rgb.z()});
      rgb = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    // A copy of the two marker balls with no robot under them, standing at a world pose: a
    // scene with two candidate pairs.
    const auto finite = [](double v) { return std::isfinite(v); };
    const std::vector<double> decoy =
        readNumbers(pnh, "decoy_markers", 3, finite, "[x, y, yaw] (m, m, rad) in world; empty: none", {});
    if (!decoy.empty()) {
      const Eigen::Isometry3d at = Eigen::Translation3d(decoy[0], decoy[1], 0.0) *
                                   Eigen::AngleAxisd(decoy[2], Eigen::Vector3d::UnitZ());
      for (const SimBall& m : scene_.markers) {
        SimBall b = m;
        b.centre = at * m.centre;
        settings_.extra_balls.push_back(b);
      }
    }

    try {
      SimCameraRenderer::validate(intrinsics_, pose_, scene_, settings_);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(std::string("the simulated camera from ") + quoted(pnh, "camera_info_url") + " ('" +
                           url + "') and the URDF: " + e.what());
    }
  }

  // ---- callbacks: store and wake the camera thread ----

  void onClock(const rosgraph_msgs::Clock& msg) {
    const double t = msg.clock.toSec();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (clock_ >= 0.0 && t < clock_ - 1e-3) {
        restart_ = true;  // a new simulation
        truth_.clear();
        clock_step_ = 0.0;
        truth_step_ = 0.0;
      } else if (clock_ >= 0.0 && t > clock_ + 1e-9) {
        const double step = t - clock_;
        clock_step_ = clock_step_ > 0.0 ? std::min(clock_step_, step) : step;
      }
      if (clock_ < 0.0) first_clock_ = t;
      clock_ = t;
      if (!wakeDue()) return;
    }
    cv_.notify_all();
  }

  void onLight(const std_msgs::Float64& msg) {
    if (!(std::isfinite(msg.data) && msg.data >= 0.0 && msg.data <= 10.0)) {
      NODELET_WARN_THROTTLE(5.0, "sim camera: light %g on /sim/light refused; allowed: [0, 10]", msg.data);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    light_ = msg.data;
  }

  void onTruth(const omni_msgs::SimState::ConstPtr& msg) {
    TruthSample s;
    s.stamp = msg->header.stamp.toSec();
    const auto& p = msg->robot;
    s.position = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    s.orientation = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
    if (!(s.position.allFinite() && s.orientation.coeffs().allFinite()) || s.orientation.norm() < 1e-6) return;
    s.orientation.normalize();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!truth_.empty() && s.stamp < truth_.back().stamp - 1e-3) {
        restart_ = true;
        truth_.clear();
        truth_step_ = 0.0;
      } else if (!truth_.empty() && s.stamp <= truth_.back().stamp + 1e-9) {
        return;  // a repeat
      }
      if (!truth_.empty()) {
        const double step = s.stamp - truth_.back().stamp;
        truth_step_ = truth_step_ > 0.0 ? std::min(truth_step_, step) : step;
      }
      if (!start_pose_known_) {
        start_pose_ = s;
        start_pose_known_ = true;
      }
      // Converted only when they change: the state comes at every simulator cycle a client waits at.
      if (!obstacles_ || msg->obstacles != obstacle_msgs_) {
        obstacle_msgs_ = msg->obstacles;
        auto list = std::make_shared<std::vector<Obstacle>>();
        try {
          for (const auto& o : msg->obstacles) list->push_back(fromMsg(o));
        } catch (const std::invalid_argument& e) {
          NODELET_WARN_THROTTLE(5.0, "sim camera: obstacles on /sim/state refused: %s", e.what());
          list->clear();
        }
        obstacles_ = list;
      }
      s.obstacles = obstacles_;
      truth_.push_back(s);
      if (truth_.size() > 100000) truth_.pop_front();  // nobody is capturing: bound the history
      ++truth_received_;
      if (!wakeDue()) return;
    }
    cv_.notify_all();
  }

  // Whether the camera thread has something to do (lock held): at many times real time the
  // clock and the ground truth come a thousand times a second, mostly between frames.
  bool wakeDue() const { return restart_ || simNow() >= wake_at_; }

  // ---- the camera thread ----

  // The newest simulated time known to have been reached (lock held).
  double simNow() const { return std::max(clock_, truth_.empty() ? -1.0 : truth_.back().stamp); }

  // The simulator's cycle period, measured from /clock (lock held).
  double simStep() const {
    if (clock_step_ > 0.0) return clock_step_;
    if (truth_step_ > 0.0) return truth_step_;
    if (first_clock_ > 0.0 && first_clock_ < kDefaultStep) return first_clock_;  // time starts at one period
    return kDefaultStep;
  }

  // Lets the simulator run to the first cycle at or after `target`, and waits there for us
  // (lock not held). The camera publishes no inputs of the simulator's.
  void sendSync(double target) {
    double cycle = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cycle = simStep();
    }
    sync_.send(target, 0, cycle);
  }

  // The pose at t, interpolated between the samples around it, and the obstacles of the last
  // sample at or before it (lock held, truth_ not empty).
  Eigen::Isometry3d poseAt(double t, bool& interpolated, Obstacles& obstacles) const {
    auto after = std::lower_bound(truth_.begin(), truth_.end(), t,
                                  [](const TruthSample& s, double time) { return s.stamp < time; });
    TruthSample a, b;
    double w = 0.0;
    interpolated = false;
    if (after == truth_.end()) {
      a = b = truth_.back();
    } else if (after == truth_.begin()) {
      a = b = truth_.front();
      interpolated = std::abs(a.stamp - t) < kTimeEps;
    } else {
      b = *after;
      a = *(after - 1);
      w = std::clamp((t - a.stamp) / (b.stamp - a.stamp), 0.0, 1.0);
      interpolated = true;
    }
    obstacles = (w >= 1.0 || (after != truth_.end() && std::abs(after->stamp - t) < kTimeEps)) ? b.obstacles : a.obstacles;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = a.orientation.slerp(w, b.orientation).toRotationMatrix();
    pose.translation() = (1.0 - w) * a.position + w * b.position;
    return pose;
  }

  void run() {
    using Action = FrameScheduler::Action;
    FrameScheduler& schedule = *schedule_;
    std::unique_lock<std::mutex> lock(mutex_);
    std::deque<Pending> pending;  // rendered, waiting for their publication time
    while (!stop_ && ros::ok()) {
      if (restart_) {
        restart_ = false;
        schedule.restart();
        pending.clear();
        NODELET_WARN("sim camera: simulated time went back; starting again");
      }
      FrameScheduler::Inputs in;
      in.sim_now = simNow();
      in.clock = clock_;
      in.have_truth = !truth_.empty();
      in.newest_truth = truth_.empty() ? 0.0 : truth_.back().stamp;
      in.truth_step = truth_step_;
      in.wall_now = omni_hw::monotonicNow();
      const FrameScheduler::Decision d = schedule.next(in);
      switch (d.action) {
        case Action::Start:
          lock.unlock();
          sendSync(d.sync_until);
          lock.lock();
          break;
        case Action::Skip:
          ++frames_skipped_;
          NODELET_WARN_THROTTLE(5.0, "sim camera: no state on /sim/state; frame at %.3f s skipped",
                                schedule.captureTime(d.frame));
          if (d.sync) {
            lock.unlock();
            sendSync(d.sync_until);
            lock.lock();
          }
          break;
        case Action::Capture: {
          bool interpolated = false;
          Obstacles obstacles;
          const double capture = schedule.captureTime(d.frame);
          const Eigen::Isometry3d pose = poseAt(capture, interpolated, obstacles);
          const double light = light_;
          if (!interpolated) ++frames_from_newest_;
          // The oldest sample still needed is the last one at or before the next capture.
          const double next_cap = schedule.captureTime(d.frame + 1);
          while (truth_.size() >= 2 && truth_[1].stamp <= next_cap) truth_.pop_front();
          const Eigen::Vector2d start = start_pose_.position.head<2>();
          lock.unlock();
          Pending p{d.frame, renderFrame(pose, d.frame, start, obstacles, capture, light)};
          lock.lock();
          pending.push_back(std::move(p));
          break;
        }
        case Action::Publish: {
          Pending p = std::move(pending.front());
          pending.pop_front();
          ++frames_published_;
          lock.unlock();
          auto info = boost::make_shared<sensor_msgs::CameraInfo>(info_);
          info->header = p.image->header;
          camera_pub_.publish(p.image, info);
          sendSync(d.sync_until);
          updater_->update();
          lock.lock();
          break;
        }
        case Action::Wait:
          // Nothing to do until the simulation reaches the next capture or publication (or
          // it was not started yet). A sync lost while the connection was being set up (or a
          // changed estimate of the cycle period) is made good by resending.
          wake_at_ = d.wake_at;
          cv_.wait_for(lock, std::chrono::milliseconds(schedule.started() ? 20 : 50));
          wake_at_ = -1.0;
          if (schedule.started() && sync_.sinceSent() > 0.1) {
            lock.unlock();
            sendSync(sync_.target());
            updater_->update();
            lock.lock();
          }
          break;
      }
    }
  }

  sensor_msgs::ImagePtr renderFrame(const Eigen::Isometry3d& pose, std::uint64_t k, const Eigen::Vector2d& start,
                                    const Obstacles& obstacles, double capture, double light) {
    if (!renderer_) {
      // Built at the first frame: the distractors keep away from where the robot starts.
      SimRenderSettings s = settings_;
      s.robot_start = start;
      const double t0 = omni_hw::monotonicNow();
      renderer_ = std::make_unique<SimCameraRenderer>(intrinsics_, pose_, scene_, s);
      NODELET_INFO("sim camera: scene ready in %.0f ms (robot starts at %.3f, %.3f)", (omni_hw::monotonicNow() - t0) * 1e3,
                   start.x(), start.y());
    }
    if (light >= 0.0) renderer_->setLight(light);
    const std::size_t n_obstacles = obstacles ? obstacles->size() : 0;
    renderer_->setObstacles(obstacles ? *obstacles : std::vector<Obstacle>{}, capture);
    auto image = boost::make_shared<sensor_msgs::Image>();
    image->header.stamp = ros::Time(stampOf(k));
    image->header.frame_id = frame_id_;
    image->height = static_cast<std::uint32_t>(intrinsics_.height);
    image->width = static_cast<std::uint32_t>(intrinsics_.width);
    image->encoding = sensor_msgs::image_encodings::BGR8;
    image->is_bigendian = 0;
    image->step = static_cast<std::uint32_t>(3 * intrinsics_.width);
    image->data.resize(static_cast<std::size_t>(image->step) * image->height);
    cv::Mat view(intrinsics_.height, intrinsics_.width, CV_8UC3, image->data.data(), image->step);
    const double t0 = omni_hw::monotonicNow();
    renderer_->render(pose, k, view);
    const double dt = omni_hw::monotonicNow() - t0;
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_rendered_;
    render_last_ = dt;
    render_sum_ += dt;
    render_max_ = std::max(render_max_, dt);
    last_stamp_ = stampOf(k);
    obstacles_drawn_ = n_obstacles;
    return image;
  }

  double stampOf(std::uint64_t k) const { return schedule_->stampOf(k); }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (frames_rendered_ == 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no frame yet (waiting for /sim/state)");
    else if (frames_skipped_ > 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "frames skipped for want of ground truth");
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "rendering in lockstep with the simulator");
    stat.add("frames rendered", frames_rendered_);
    stat.add("frames published", frames_published_);
    stat.add("frames skipped (no ground truth)", frames_skipped_);
    stat.add("frames from the newest ground truth (not interpolated)", frames_from_newest_);
    stat.add("ground truth samples received", truth_received_);
    stat.add("render time last (ms)", render_last_ * 1e3);
    stat.add("render time mean (ms)", frames_rendered_ ? render_sum_ / frames_rendered_ * 1e3 : 0.0);
    stat.add("render time max (ms)", render_max_ * 1e3);
    stat.add("last frame stamp (s)", last_stamp_);
    stat.add("obstacles drawn", obstacles_drawn_);
    stat.add("light", light_ >= 0.0 ? light_ : settings_.light);
    const FrameScheduler::Config& timing = schedule_->config();
    stat.add("fps", timing.fps);
    stat.add("latency (s)", timing.latency);
    stat.add("camera clock offset (s, stamps = capture time + this)", timing.clock_offset);
    stat.add("image size", std::to_string(intrinsics_.width) + "x" + std::to_string(intrinsics_.height));
    stat.add("simulator cycle (s)", simStep());
  }

  // Parameters.
  SimCameraIntrinsics intrinsics_;
  SimCameraPose pose_;
  SimRobotScene scene_;
  SimRenderSettings settings_;
  sensor_msgs::CameraInfo info_;
  std::string frame_id_;

  // ROS.
  image_transport::CameraPublisher camera_pub_;
  omni_description::LockstepClient<omni_msgs::SimSync> sync_;  // camera thread only
  omni_description::InlineCallbackQueue inline_queue_;  // outlives the subscribers
  ros::Subscriber clock_sub_, truth_sub_, light_sub_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;

  // Camera thread only.
  std::unique_ptr<FrameScheduler> schedule_;
  std::unique_ptr<SimCameraRenderer> renderer_;
  std::thread thread_;

  // Shared, under mutex_.
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool restart_ = false;
  double clock_ = -1.0, first_clock_ = -1.0, clock_step_ = 0.0, truth_step_ = 0.0;
  double wake_at_ = -1.0;  // the simulated time the camera thread waits for
  std::deque<TruthSample> truth_;
  Obstacles obstacles_;  // the newest sample's
  std::vector<omni_msgs::SimObstacle> obstacle_msgs_;  // as they came
  double light_ = -1.0;  // from /sim/light; negative: as launched
  std::size_t obstacles_drawn_ = 0;
  TruthSample start_pose_;
  bool start_pose_known_ = false;
  std::uint64_t truth_received_ = 0, frames_rendered_ = 0, frames_published_ = 0, frames_skipped_ = 0,
                frames_from_newest_ = 0;
  double render_last_ = 0.0, render_sum_ = 0.0, render_max_ = 0.0, last_stamp_ = 0.0;
};

}  // namespace omni_sim

PLUGINLIB_EXPORT_CLASS(omni_sim::SimCameraNodelet, nodelet::Nodelet)

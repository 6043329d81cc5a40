// latency_probe: the camera -> /cmd_vel latency of the running system, in wall time (run the
// simulation at sim_speed 1, or the robot). Every message is timed on roscpp's network thread as
// it comes in (callbacks inline), on the monotonic clock: /camera/camera_info (published with
// each image, with its header, without copying the image), /omni_vision/pose, /omni_control/pose
// and /cmd_vel. omni_control::LatencyMatcher pairs them. Prints the statistics every
// ~report_every frames (default 300) and at exit; ~csv names a file for every frame's hops.
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "omni_control/latency_matcher.hpp"
#include "omni_description/inline_callback_queue.hpp"

namespace {

double monotonic() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class Probe {
 public:
  Probe(ros::NodeHandle& nh, int report_every) : report_every_(report_every) {
    using omni_description::subscribeInline;
    info_ = subscribeInline(nh, "/camera/camera_info", 100, &Probe::onInfo, this, queue_);
    fix_ = subscribeInline(nh, "/omni_vision/pose", 100, &Probe::onFix, this, queue_);
    fused_ = subscribeInline(nh, "/omni_control/pose", 100, &Probe::onFused, this, queue_);
    cmd_ = subscribeInline(nh, "/cmd_vel", 100, &Probe::onCommand, this, queue_);
  }
  void report() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::printf("latency probe, %s (received: %zu images, %zu fixes, %zu fused poses, %zu commands)\n",
                matcher_.report().c_str(), counts_[0], counts_[1], counts_[2], counts_[3]);
    std::fflush(stdout);
  }
  // One line a frame: its stamp (s) and each hop (ms), to find which frames are slow.
  bool writeCsv(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(f, "stamp,total_ms,fix_ms,fused_ms,command_ms\n");
    for (const auto& s : matcher_.samples())
      std::fprintf(f, "%.6f,%.3f,%.3f,%.3f,%.3f\n", s.stamp_ns * 1e-9, s.total * 1e3, s.frame_to_fix * 1e3,
                   s.frame_to_fused * 1e3, s.fused_to_command * 1e3);
    return std::fclose(f) == 0;
  }

 private:
  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    const double t = monotonic();
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_[0];
    matcher_.frame(static_cast<std::int64_t>(m->header.stamp.toNSec()), t);
  }
  void onFix(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
    const double t = monotonic();
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_[1];
    matcher_.fix(static_cast<std::int64_t>(m->header.stamp.toNSec()), t);
  }
  void onFused(const nav_msgs::Odometry::ConstPtr& m) {
    const double t = monotonic();
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_[2];
    matcher_.fused(static_cast<std::int64_t>(m->header.stamp.toNSec()), t);
  }
  void onCommand(const geometry_msgs::Twist::ConstPtr&) {
    const double t = monotonic();
    bool due = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counts_[3];
      const std::size_t before = matcher_.samples().size();
      matcher_.command(t);
      const std::size_t n = matcher_.samples().size();
      due = report_every_ > 0 && n / report_every_ > before / report_every_;
    }
    if (due) report();
  }

  std::size_t report_every_;
  std::mutex mutex_;
  std::size_t counts_[4] = {0, 0, 0, 0};  // images, fixes, fused poses, commands received
  omni_control::LatencyMatcher matcher_;
  omni_description::InlineCallbackQueue queue_;  // outlives the subscribers
  ros::Subscriber info_, fix_, fused_, cmd_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "latency_probe");
  ros::NodeHandle nh, pnh("~");
  const int report_every = pnh.param("report_every", 300);
  if (report_every < 0) {
    ROS_FATAL("parameter '%s' is %d; allowed: >= 0 (0: only at exit)", pnh.resolveName("report_every").c_str(),
              report_every);
    return 1;
  }
  const std::string csv = pnh.param("csv", std::string());
  Probe probe(nh, report_every);
  ros::spin();
  probe.report();
  if (!csv.empty() && !probe.writeCsv(csv)) {
    ROS_ERROR("latency probe: cannot write '%s'", csv.c_str());
    return 1;
  }
  return 0;
}

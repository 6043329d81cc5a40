// The camera-to-command latency of the running system (ROS-free): which /cmd_vel answers which
// camera frame, from the order messages arrive in one process on one clock.
//
// A frame is followed by what arrives next: the tracker's fix with the frame's stamp, the first
// fused pose after that fix (the fusion publishes one at each fix it takes in), and the first
// command after that fused pose (the follower steps on each fused pose). The latency is the time
// from the frame to that command. Only frames while the follower commands count: a command came
// within `commanding_window` before the frame (it commands at 50 Hz while a goal runs), and one
// answers the frame within `answer_window`; other frames wait for nothing.
//
// The order holds only when every message is timed as it comes off its socket, on one thread
// (roscpp's network thread, callbacks run inline): a receiver that hands each connection to a
// thread of its own (rospy) can take a fused pose before the fix it answers.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace omni_control {

struct LatencySample {
  double total = 0.0;            // s, frame -> command
  double frame_to_fix = 0.0;     // s
  double fix_to_fused = 0.0;     // s
  double fused_to_command = 0.0; // s
};

class LatencyMatcher {
 public:
  explicit LatencyMatcher(double commanding_window = 0.05, double answer_window = 0.5);

  // Each event with its arrival time (s, one monotonic clock) and, where it has one, its stamp.
  void frame(std::int64_t stamp_ns, double t);
  void fix(std::int64_t stamp_ns, double t);
  void fused(double t);
  void command(double t);

  const std::vector<LatencySample>& samples() const { return samples_; }
  // "median M, p90 P, p99 Q, max X ms" of one field (nearest rank), or "no samples".
  static std::string summary(std::vector<double> values_s);
  std::string report() const;

 private:
  struct Waiting {
    std::int64_t stamp;
    double t_frame, t_fix = -1.0, t_fused = -1.0;
  };
  void expire(double t);

  double commanding_window_, answer_window_;
  double last_command_ = -1e18;
  std::deque<Waiting> frames_;  // waiting for their fix
  std::deque<Waiting> fixes_;   // fix in, waiting for a fused pose
  std::deque<Waiting> fused_;   // fused pose in, waiting for a command
  std::vector<LatencySample> samples_;
};

}  // namespace omni_control

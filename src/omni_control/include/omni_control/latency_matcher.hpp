// The camera-to-command latency of the running system (ROS-free): which /cmd_vel answers which
// camera frame, from the messages' stamps and the times they arrive in one process on one clock.
//
// A frame is answered by the tracker's fix with the frame's stamp, then by the fused pose the
// fusion publishes on taking that fix in, then by the first command after that fused pose (the
// follower steps on each fused pose). The latency is the time from the frame to that command.
// The fused pose answering a fix is told by its stamp, not by when it arrives: the fusion
// stamps every fused pose with its newest odometry, so the one it sends on a fix repeats the
// stamp of the one it sent on that odometry, and the fix it answers is the first one stamped at
// or after it. The fix and its fused pose come from two processes over two connections, and
// either may reach this one first. Only frames while the follower commands count: a command
// came within `commanding_window` before the frame (it commands at 50 Hz while a goal runs),
// and one answers the frame within `answer_window`; other frames wait for nothing.
//
// Times are taken as each message comes off its socket, on one thread (roscpp's network
// thread, callbacks run inline).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace omni_control {

struct LatencySample {
  double total = 0.0;            // s, frame -> command
  double frame_to_fix = 0.0;     // s
  double frame_to_fused = 0.0;   // s
  double fused_to_command = 0.0; // s
};

class LatencyMatcher {
 public:
  explicit LatencyMatcher(double commanding_window = 0.05, double answer_window = 0.5);

  // Each event with its arrival time (s, one monotonic clock) and, where it has one, its stamp.
  void frame(std::int64_t stamp_ns, double t);
  void fix(std::int64_t stamp_ns, double t);
  void fused(std::int64_t stamp_ns, double t);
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
  struct Answer {
    std::int64_t stamp;
    double t;
  };
  void expire(double t);
  // `w`'s fix has its fused pose at t: it waits for a command now.
  void answered(Waiting w, double t);

  double commanding_window_, answer_window_;
  double last_command_ = -1e18;
  std::deque<Waiting> frames_;  // waiting for their fix
  std::deque<Waiting> fixes_;   // fix in, waiting for a fused pose
  std::deque<Answer> answers_;  // fused poses on a fix that came in before that fix
  std::deque<Waiting> fused_;   // fused pose in, waiting for a command
  std::int64_t last_fused_stamp_ = -1;
  std::int64_t last_fix_stamp_ = -1;
  std::vector<LatencySample> samples_;
};

}  // namespace omni_control

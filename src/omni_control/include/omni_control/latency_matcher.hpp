// The camera-to-command latency of the running system (ROS-free): which /cmd_vel answers which
// camera frame, from the messages' stamps and the times they arrive in one process on one clock.
//
// A frame is answered by the tracker's fix with the frame's stamp, then by the fused pose the
// fusion publishes on taking that fix in, then by the first command after that fused pose (the
// follower steps on each fused pose). The latency is the time from the frame to that command.
// The fused pose answering a fix is told by its stamp, not by when it arrives: the fusion
// stamps every fused pose with its newest odometry, so the one it sends on a fix repeats the
// stamp of the one it sent on that odometry, and the fix it answers is the first one stamped at
// or after it.
//
// The four messages come from four processes over four connections, and a busy machine can
// hand them to this one in any order: the fix before its image's camera_info, the fused pose
// before the fix, the command before the fix. So a frame is a record filled in as its parts
// come, its time is the earliest of their arrivals (the image was published before any of
// them), and the command answering it is taken from the commands seen since, whenever the
// record is complete. Only frames while the follower commands count: a command came within
// `commanding_window` before the frame (it commands at 50 Hz while a goal runs), and one answers
// the frame within `answer_window`; a frame whose fused pose no command follows in that time
// is counted as unanswered (the goal ended, or the follower stalled).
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
  std::int64_t stamp_ns = 0;     // the frame's stamp
  double total = 0.0;            // s, frame -> command
  double frame_to_fix = 0.0;     // s
  double frame_to_fused = 0.0;   // s
  double fused_to_command = 0.0; // s
};

class LatencyMatcher {
 public:
  explicit LatencyMatcher(double commanding_window = 0.05, double answer_window = 0.1);

  // Each event with its arrival time (s, one monotonic clock) and, where it has one, its stamp.
  void frame(std::int64_t stamp_ns, double t);
  void fix(std::int64_t stamp_ns, double t);
  void fused(std::int64_t stamp_ns, double t);
  void command(double t);

  const std::vector<LatencySample>& samples() const { return samples_; }
  // Frames whose fused pose came but no command within the answer window.
  std::size_t unanswered() const { return unanswered_; }
  // "median M, p90 P, p99 Q, max X ms" of one field (nearest rank), or "no samples".
  static std::string summary(std::vector<double> values_s);
  std::string report() const;

 private:
  struct Frame {
    std::int64_t stamp;
    double t_info = -1.0, t_fix = -1.0, t_fused = -1.0;  // arrivals; negative: not yet
    double first() const;  // the earliest arrival
  };
  struct Answer {
    std::int64_t stamp;
    double t;
  };
  void expire(double t);
  bool commanding(double t) const { return t - last_command_ <= commanding_window_; }
  // The frame of this stamp, made if the follower commands; null if none.
  Frame* record(std::int64_t stamp_ns, double t);
  // Turns every frame with its fix, fused pose and a command after it into a sample.
  void complete();

  double commanding_window_, answer_window_;
  double last_command_ = -1e18;
  std::deque<Frame> frames_;    // by stamp, not yet answered
  std::deque<Answer> answers_;  // fused poses on a fix that came in before that fix
  std::deque<double> commands_; // arrivals within the answer window
  std::int64_t last_fused_stamp_ = -1;
  std::int64_t last_fix_stamp_ = -1;
  std::size_t unanswered_ = 0;
  std::vector<LatencySample> samples_;
};

}  // namespace omni_control

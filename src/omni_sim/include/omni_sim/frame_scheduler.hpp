// When the simulated camera captures and publishes its frames (ROS-free).
//
// Frame k is captured at the simulated time t_k = k / fps, from the ground truth at t_k, and
// published at t_k + latency. The scheduler is told what the camera knows (the simulated
// time, the last /clock, the newest ground-truth sample, the wall clock) and says what to do
// next; the camera renders and publishes. Capture waits for the ground truth of t_k, unless
// the clock has passed t_k and no newer sample is due, or none came within a grace period.
#pragma once

#include <cstdint>
#include <deque>

namespace omni_sim {

class FrameScheduler {
 public:
  struct Config {
    double fps = 30.0;
    double latency = 0.0;       // s from capture to publication
    double clock_offset = 0.0;  // s the camera computer's clock is ahead (its stamps)
    double grace = 0.2;         // s of wall time to wait for a ground-truth sample past t_k
  };

  struct Inputs {
    double sim_now = -1.0;     // s of simulated time reached (negative: none yet)
    double clock = -1.0;       // s of the last /clock
    bool have_truth = false;   // a ground-truth sample is held
    double newest_truth = 0.0; // s, its stamp
    double truth_step = 0.0;   // s between ground-truth samples (0: not known yet)
    double wall_now = 0.0;     // s on the monotonic clock
  };

  enum class Action {
    Wait,     // until `wake_at` (simulated time) or new input
    Start,    // the first frame is `frame`: tell the simulator `sync_until`
    Capture,  // render frame `frame` from the ground truth at its time
    Skip,     // no ground truth for frame `frame`; tell the simulator `sync_until` if `sync`
    Publish,  // publish frame `frame`, then tell the simulator `sync_until`
  };

  struct Decision {
    Action action = Action::Wait;
    std::uint64_t frame = 0;
    bool sync = false;
    double sync_until = 0.0;  // s the simulator may run to without hearing from the camera
    double wake_at = -1.0;    // s of simulated time worth waking at (Wait); negative: none
  };

  // Throws std::invalid_argument for fps <= 0, latency < 0 or grace < 0.
  explicit FrameScheduler(Config config);

  Decision next(const Inputs& in);
  // Simulated time went back: start again from the next frame, dropping what is pending.
  void restart();

  double captureTime(std::uint64_t k) const { return k / config_.fps; }
  double publishTime(std::uint64_t k) const { return k / config_.fps + config_.latency; }
  // The camera computer's stamp of frame k: its capture time on a clock ahead by the offset.
  double stampOf(std::uint64_t k) const { return k / config_.fps + config_.clock_offset; }
  const Config& config() const { return config_; }
  bool started() const { return started_; }
  std::size_t pending() const { return pending_.size(); }

 private:
  bool captureDue(const Inputs& in, double t_cap);

  Config config_;
  bool started_ = false;
  std::uint64_t next_ = 0;             // next frame to capture
  double blocked_since_ = -1.0;        // wall time the clock passed t_k without a sample
  std::deque<std::uint64_t> pending_;  // captured, waiting for t_k + latency
};

}  // namespace omni_sim

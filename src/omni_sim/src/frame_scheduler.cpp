#include "omni_sim/frame_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace omni_sim {
namespace {

constexpr double kTimeEps = 1e-6;  // s: stamps are whole nanoseconds, frame times are not

}  // namespace

FrameScheduler::FrameScheduler(Config config) : config_(config) {
  if (!(std::isfinite(config_.fps) && config_.fps > 0.0))
    throw std::invalid_argument("fps is " + std::to_string(config_.fps) + "; allowed: > 0");
  if (!(std::isfinite(config_.latency) && config_.latency >= 0.0))
    throw std::invalid_argument("latency is " + std::to_string(config_.latency) + "; allowed: >= 0");
  if (!(std::isfinite(config_.grace) && config_.grace >= 0.0))
    throw std::invalid_argument("grace is " + std::to_string(config_.grace) + "; allowed: >= 0");
}

void FrameScheduler::restart() {
  started_ = false;
  pending_.clear();
  blocked_since_ = -1.0;
}

bool FrameScheduler::captureDue(const Inputs& in, double t_cap) {
  if (in.have_truth && in.newest_truth >= t_cap - kTimeEps) return true;
  if (in.clock < t_cap - kTimeEps) return false;
  const bool none_due = in.truth_step > 0.0 && in.have_truth && in.newest_truth + in.truth_step > in.clock + kTimeEps;
  if (blocked_since_ < 0.0) blocked_since_ = in.wall_now;
  return none_due || in.wall_now - blocked_since_ > config_.grace;
}

FrameScheduler::Decision FrameScheduler::next(const Inputs& in) {
  Decision d;
  if (!started_) {
    if (in.sim_now < 0.0) return d;
    // The first frame after the time we joined at (and with a stamp after time 0: a clock
    // behind would give early frames a negative stamp).
    next_ = static_cast<std::uint64_t>(std::floor(in.sim_now * config_.fps + kTimeEps)) + 1;
    if (config_.clock_offset < 0.0)
      next_ = std::max(next_, static_cast<std::uint64_t>(std::floor(-config_.clock_offset * config_.fps + kTimeEps)) + 1);
    started_ = true;
    d.action = Action::Start;
    d.frame = next_;
    d.sync = true;
    d.sync_until = publishTime(next_);
    return d;
  }

  const double t_cap = captureTime(next_);
  if (captureDue(in, t_cap)) {
    blocked_since_ = -1.0;
    d.frame = next_++;
    if (!in.have_truth) {
      d.action = Action::Skip;
      // With a frame still to publish, its publication tells the simulator.
      d.sync = pending_.empty();
      d.sync_until = publishTime(next_);
      return d;
    }
    d.action = Action::Capture;
    pending_.push_back(d.frame);
    return d;
  }

  if (!pending_.empty() && in.sim_now >= publishTime(pending_.front()) - kTimeEps) {
    d.action = Action::Publish;
    d.frame = pending_.front();
    pending_.pop_front();
    d.sync = true;
    d.sync_until = publishTime(pending_.empty() ? next_ : pending_.front());
    return d;
  }

  d.wake_at = std::min(t_cap, pending_.empty() ? t_cap : publishTime(pending_.front())) - kTimeEps;
  return d;
}

}  // namespace omni_sim

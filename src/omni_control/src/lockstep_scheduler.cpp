#include "omni_control/lockstep_scheduler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace omni_control {

namespace {
constexpr double kTimeEps = 1e-6;  // stamps are whole nanoseconds
}

LockstepScheduler::LockstepScheduler(LockstepConfig config, Freshness fresh)
    : config_(config), fresh_(std::move(fresh)) {
  if (!(config_.rate > 0.0) || !std::isfinite(config_.rate))
    throw std::invalid_argument("lockstep: rate " + std::to_string(config_.rate) + " Hz, must be > 0");
  if (!fresh_) throw std::invalid_argument("lockstep: no freshness rule");
}

double LockstepScheduler::start(double clock, double wall) {
  k_ = static_cast<std::int64_t>(std::floor(clock * config_.rate + kTimeEps)) + 1;
  last_clock_ = clock;
  return chooseTarget(clock, wall);
}

void LockstepScheduler::addPose(const MeasuredPose& pose) {
  const double last = pending_.empty() ? pose_.stamp : pending_.back().stamp;
  if (pose.stamp < last - kTimeEps) {
    // Time went back (a simulator restart): start afresh rather than mix two histories.
    pose_period_ = 0.0;
    pending_.clear();
  } else if (last > 0.0 && pose.stamp > last) {
    const double gap = pose.stamp - last;
    pose_period_ = pose_period_ > 0.0 ? 0.9 * pose_period_ + 0.1 * gap : gap;
  }
  pending_.push_back(pose);
}

void LockstepScheduler::addCameraSync(double until) {
  if (camera_frames_.empty() || until > camera_frames_.back() + kTimeEps)
    camera_frames_.push_back(until);
  else if (until < camera_frames_.back() - kTimeEps)
    camera_frames_.assign(1, until);  // a new simulation
}

// The target after a step at `after`: the camera's frame if it comes first.
double LockstepScheduler::chooseTarget(double after, double wall) {
  while (camera_frames_.size() > 1 && camera_frames_.front() <= after + kTimeEps) camera_frames_.pop_front();
  const double t = wakeTime(), cu = camera_frames_.empty() ? -1.0 : camera_frames_.front();
  camera_step_ = cu > after + kTimeEps && cu < t - kTimeEps && (missed_ < config_.max_missed || fresh_(cu, pose_));
  target_ = camera_step_ ? cu : t;
  camera_done_at_ = -1.0;
  held_at_ = -1.0;
  target_at_ = wall;
  return target_;
}

void LockstepScheduler::take(LockstepDecision& d) {
  pose_ = pending_.front();
  pending_.pop_front();
  d.pose = pose_;
}

LockstepDecision LockstepScheduler::decide(const LockstepInput& in) {
  LockstepDecision d;
  const double clock = in.clock;
  if (clock < last_clock_ - kTimeEps) {
    // The clock went back (simulator restarted): join it again.
    d.note = LockstepDecision::Note::ClockWentBack;
    d.clock_was = last_clock_;
    camera_frames_.clear();  // the old run's
    pending_.clear();
    missed_ = 0;
    d.action = LockstepDecision::Action::Sync;
    d.until = start(clock, in.wall);
    return d;
  }
  last_clock_ = clock;
  const double t = wakeTime();
  bool ready = false;
  if (camera_step_) {
    const bool camera_done = cameraUntil() > target_ + kTimeEps;
    if (camera_done && camera_done_at_ < 0.0) camera_done_at_ = in.wall;
    const bool act = !pending_.empty();
    const double grace = pose_.pose ? config_.fix_grace : config_.first_fix_grace;
    ready = camera_done && (act || in.wall - camera_done_at_ > grace);
    if (camera_done) camera_framed_ = true;
    // A camera that dies at its frame never moves on; the simulator drops it at once, and this
    // step goes on soon after: its frames take milliseconds (the first one, with the scene to
    // build and connections to make, longer).
    const double step = in.clock_step > 0.0 ? in.clock_step : config_.min_clock_step;
    if (!camera_done && held_at_ < 0.0 && clock > target_ - step + kTimeEps) held_at_ = in.wall;
    const double bound = camera_framed_ ? config_.camera_silence : config_.first_fix_grace;
    if (!ready && !camera_done && held_at_ >= 0.0 && in.wall - held_at_ > bound) {
      d.note = LockstepDecision::Note::CameraStuck;
      camera_frames_.clear();
      camera_absent_ = true;
      ready = true;
    }
    if (!ready) {
      d.resend = in.since_sync > config_.resend_after && clock < target_ - kTimeEps;
      return d;
    }
    while (!pending_.empty()) take(d);
    missed_ = act ? 0 : missed_ + 1;
    d.action = act ? LockstepDecision::Action::Step : LockstepDecision::Action::Sync;
    d.time = target_;
    d.until = chooseTarget(target_, in.wall);
    return d;
  }
  // Poses older than t are taken now; the first of t (odometry's) by this step.
  while (!pending_.empty() && pending_.front().stamp < t - kTimeEps) take(d);
  const bool pose_of_t_in = !pending_.empty();
  const bool have_pose_of_t = pose_of_t_in || (pose_.pose && pose_.stamp >= t - kTimeEps);
  // No pose to wait for if the source is dead, or its next one is not due by t.
  const bool source_dead = !fresh_(t, pose_);
  const bool none_due = pose_.pose && pose_period_ > 0.0 && pose_.stamp + 0.5 * pose_period_ > t + kTimeEps;
  ready = have_pose_of_t || (clock >= t - kTimeEps && (source_dead || none_due));
  if (!ready && clock >= t - kTimeEps && in.since_sync > config_.late_pose) ready = true;  // late pose: go on
  // The simulator got past the camera's last frame only after the camera's sync: wait for it
  // here too, so that the next target sees the camera's next frame.
  const double camera_until = cameraUntil();
  const bool camera_stale = camera_until >= 0.0 && camera_until < t - kTimeEps;
  // Nor has its first sync come yet: it may have gone before the caller subscribed.
  const bool camera_unknown = config_.camera && camera_until < 0.0 && !camera_absent_;
  if (ready && (camera_stale || camera_unknown)) {
    if (in.wall - target_at_ > config_.no_camera_sync) {
      d.note = camera_stale ? LockstepDecision::Note::CameraSilentSince : LockstepDecision::Note::CameraSilentYet;
      camera_frames_.clear();
      camera_absent_ = true;
    } else {
      ready = false;
    }
  }
  if (!ready) {
    d.resend = in.since_sync > config_.resend_after && clock < target_ - kTimeEps;
    return d;
  }
  if (pose_of_t_in) take(d);
  ++k_;
  d.action = LockstepDecision::Action::Step;
  d.time = t;
  d.until = chooseTarget(t, in.wall);
  return d;
}

}  // namespace omni_control

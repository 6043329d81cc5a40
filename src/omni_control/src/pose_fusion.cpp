#include "omni_control/pose_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_control {

namespace {

bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }

}  // namespace

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.yaw + b.yaw)};
}

Pose2D inverse(const Pose2D& p) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {-c * p.x - s * p.y, s * p.x - c * p.y, wrapAngle(-p.yaw)};
}

Pose2D interpolate(const Pose2D& a, const Pose2D& b, double w) {
  return {a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), wrapAngle(a.yaw + w * wrapAngle(b.yaw - a.yaw))};
}

// ---- PoseHistory ----

bool PoseHistory::add(double t, const Pose2D& pose) {
  if (!std::isfinite(t) || !finite(pose)) return false;
  if (!samples_.empty() && t <= samples_.back().t) return false;
  samples_.push_back({t, pose});
  // Keep one sample at or before newest − length, so that the whole span can be looked up.
  while (samples_.size() > 2 && samples_[1].t <= t - length_) samples_.pop_front();
  return true;
}

std::optional<Pose2D> PoseHistory::at(double t, double max_extrapolation) const {
  if (samples_.empty() || !std::isfinite(t) || t < samples_.front().t) return std::nullopt;
  const Sample& last = samples_.back();
  if (t >= last.t) {
    if (t == last.t) return last.pose;
    if (t - last.t > max_extrapolation) return std::nullopt;
    if (samples_.size() < 2) return last.pose;  // no velocity known yet: hold
    const Sample& prev = samples_[samples_.size() - 2];
    return interpolate(prev.pose, last.pose, (t - prev.t) / (last.t - prev.t));
  }
  // First sample later than t; the one before it is at or before t.
  const auto after = std::upper_bound(samples_.begin(), samples_.end(), t,
                                      [](double time, const Sample& s) { return time < s.t; });
  const Sample& a = *(after - 1);
  const Sample& b = *after;
  return interpolate(a.pose, b.pose, (t - a.t) / (b.t - a.t));
}

double PoseHistory::oldest() const {
  return samples_.empty() ? std::numeric_limits<double>::quiet_NaN() : samples_.front().t;
}

double PoseHistory::newest() const {
  return samples_.empty() ? std::numeric_limits<double>::quiet_NaN() : samples_.back().t;
}

double PoseHistory::spacing() const {
  return samples_.size() < 2 ? std::numeric_limits<double>::quiet_NaN()
                             : samples_.back().t - samples_[samples_.size() - 2].t;
}

// ---- PoseFusion ----

const char* toString(FixResult result) {
  switch (result) {
    case FixResult::Accepted: return "accepted";
    case FixResult::NonFinite: return "non-finite";
    case FixResult::Future: return "stamp in the future";
    case FixResult::TooOld: return "stamp too old";
    case FixResult::OutOfOrder: return "stamp not newer than the last fix";
    case FixResult::NoOdometry: return "no odometry at the stamp";
    case FixResult::NoHeading: return "position only, no full fix within max_heading_age";
  }
  return "?";
}

std::string validate(const PoseFusionConfig& c) {
  using omni_description::checkRange;
  std::string e = omni_description::firstError(
      {checkRange("max_future", c.max_future, 0.0, 10.0, false), checkRange("max_age", c.max_age, 0.0, 60.0),
       checkRange("camera_timeout", c.camera_timeout, 0.0, kMaxCameraTimeout),
       checkRange("correction_gain", c.correction_gain, 0.0, 1.0),
       checkRange("history_length", c.history_length, 0.0, 600.0),
       checkRange("max_extrapolation", c.max_extrapolation, 0.0, 10.0, false),
       checkRange("rate_window", c.rate_window, 0.0, 60.0),
       checkRange("max_heading_age", c.max_heading_age, 0.0, 10.0)});
  std::ostringstream s;
  if (e.empty() && c.history_length < c.max_age)
    s << "history_length is " << c.history_length << "; allowed: at least max_age (" << c.max_age << ")";
  if (e.empty() && !finite(c.initial))
    s << "initial pose is (" << c.initial.x << ", " << c.initial.y << ", " << c.initial.yaw
      << "); allowed: finite numbers";
  return e.empty() ? s.str() : e;
}

PoseFusion::PoseFusion(PoseFusionConfig config)
    : config_(config),
      history_(config.history_length),
      correction_(config.initial),
      last_delay_(std::numeric_limits<double>::quiet_NaN()) {
  const std::string error = validate(config_);
  if (!error.empty()) throw std::invalid_argument(error);
  correction_.yaw = wrapAngle(correction_.yaw);
}

bool PoseFusion::addOdometry(double t, const Pose2D& odom) { return history_.add(t, odom); }

FixResult PoseFusion::addFix(double stamp, const Pose2D& world_pose, double now, bool heading_seen) {
  auto done = [this](FixResult r) {
    ++counts_[static_cast<std::size_t>(r)];
    return r;
  };
  if (!std::isfinite(stamp) || !std::isfinite(now) || !finite(world_pose)) return done(FixResult::NonFinite);
  last_delay_ = now - stamp;
  if (stamp > now + config_.max_future) return done(FixResult::Future);
  if (stamp < now - config_.max_age) return done(FixResult::TooOld);
  if (has_fix_ && stamp <= last_fix_stamp_) return done(FixResult::OutOfOrder);
  if (!history_.empty() && stamp < history_.oldest()) return done(FixResult::TooOld);
  const std::optional<Pose2D> odom = history_.at(stamp, config_.max_extrapolation);
  if (!odom) return done(FixResult::NoOdometry);

  if (!heading_seen && !(has_fix_ && stamp - last_heading_stamp_ <= config_.max_heading_age))
    return done(FixResult::NoHeading);

  Pose2D target = world_pose;
  // Position only: the heading the odometry has carried since the last full fix.
  target.yaw = heading_seen ? wrapAngle(target.yaw) : compose(correction_, *odom).yaw;
  if (has_fix_ && config_.correction_gain < 1.0) {
    // Blend the robot's pose in world at the stamp, not the correction's (x, y, yaw): a
    // yaw change of the correction pivots about the odom origin, which would swing the
    // robot by the yaw step × its distance from there. Position and heading errors of
    // the robot each shrink by (1 − gain) per fix.
    const Pose2D predicted = compose(correction_, *odom);
    target = interpolate(predicted, target, config_.correction_gain);
  }
  // T_wo = T_wb · T_ob(stamp)⁻¹.
  correction_ = compose(target, inverse(*odom));
  has_fix_ = true;
  last_fix_stamp_ = stamp;
  if (heading_seen)
    last_heading_stamp_ = stamp;
  else
    ++position_only_;
  arrivals_.push_back(now);
  while (!arrivals_.empty() && arrivals_.front() <= now - config_.rate_window) arrivals_.pop_front();
  return done(FixResult::Accepted);
}

bool PoseFusion::odometryDue(double stamp) const {
  const double period = history_.spacing();
  // NaN compares false: no period known, nothing due.
  return history_.newest() + period <= stamp + 1e-9;
}

std::optional<StampedPose> PoseFusion::latest() const {
  if (history_.empty() || !fresh(history_.newest())) return std::nullopt;
  return StampedPose{history_.newest(), fuse(history_.newestPose())};
}

double PoseFusion::fixAge(double now) const {
  return has_fix_ ? now - last_fix_stamp_ : std::numeric_limits<double>::infinity();
}

double PoseFusion::fixRate(double now) const {
  const auto n = std::count_if(arrivals_.begin(), arrivals_.end(),
                               [&](double t) { return t > now - config_.rate_window && t <= now; });
  return static_cast<double>(n) / config_.rate_window;
}

std::uint64_t PoseFusion::rejected() const {
  return std::accumulate(counts_.begin() + 1, counts_.end(), std::uint64_t{0});
}

void PoseFusion::reset() {
  history_.clear();
  correction_ = config_.initial;
  correction_.yaw = wrapAngle(correction_.yaw);
  has_fix_ = false;
  last_fix_stamp_ = 0.0;
  last_heading_stamp_ = 0.0;
  last_delay_ = std::numeric_limits<double>::quiet_NaN();
  arrivals_.clear();
}

}  // namespace omni_control

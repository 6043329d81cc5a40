#include "omni_control/follower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_control {

std::string validate(const FollowerConfig& c) {
  using omni_description::checkPositive;
  return omni_description::firstError(
      {validate(c.limits), validate(c.linear, "linear/"), validate(c.angular, "angular/"),
       checkPositive("xy_tolerance", c.xy_tolerance), checkPositive("yaw_tolerance", c.yaw_tolerance),
       checkPositive("settle_time", c.settle_time),
       omni_description::checkRange("pose_timeout", c.pose_timeout, 0.0, kMaxPoseTimeout),
       omni_description::checkRange("max_future", c.max_future, 0.0, 1.0, false),
       checkPositive("lost_timeout", c.lost_timeout), checkPositive("max_tracking_error", c.max_tracking_error),
       checkPositive("settle_timeout", c.settle_timeout),
       omni_description::checkRange("feedforward_lead", c.feedforward_lead, 0.0, 1.0, false),
       validate(pathLimits(c, PathGoal())), validate(pathOptions(c, false))});
}

PathLimits pathLimits(const FollowerConfig& config, const PathGoal& path) {
  PathLimits l;
  l.axes = config.limits;
  l.max_lateral_acceleration = config.max_lateral_acceleration;
  l.max_jerk = config.max_jerk;
  l.max_speed = path.max_speed;
  return l;
}

PathOptions pathOptions(const FollowerConfig& config, bool timed) {
  PathOptions o;
  o.corner_angle = config.corner_angle;
  o.corner_tolerance = config.corner_tolerance;
  o.timed = timed;
  return o;
}

const char* toString(FollowerState state) {
  switch (state) {
    case FollowerState::Idle: return "idle";
    case FollowerState::Tracking: return "tracking";
    case FollowerState::Settling: return "settling";
    case FollowerState::Holding: return "holding (pose stale)";
    case FollowerState::Succeeded: return "succeeded";
    case FollowerState::Aborted: return "aborted";
  }
  return "?";
}

PoseAge classifyPose(const FollowerConfig& config, double now, bool have_pose, double stamp) {
  if (!have_pose || !std::isfinite(stamp)) return PoseAge::Missing;
  if (stamp - now > config.max_future) return PoseAge::Future;
  if (now - stamp > config.pose_timeout) return PoseAge::Stale;
  return PoseAge::Fresh;
}

const char* toString(PoseAge age) {
  switch (age) {
    case PoseAge::Fresh: return "fresh";
    case PoseAge::Missing: return "none";
    case PoseAge::Stale: return "stale";
    case PoseAge::Future: return "stamped in the future";
  }
  return "?";
}

HardwareGate::Change HardwareGate::update(int level, const std::string& message) {
  if (level < kOk || level > kStale) return Change::Refused;
  const bool fault = level >= kError;
  const bool was = faulted_;
  faulted_ = fault;
  if (fault) message_ = message.empty() ? (level == kStale ? "stale" : "error") : message;
  if (fault && !was) return Change::FaultBegan;
  if (!fault && was) return Change::FaultEnded;
  return Change::None;
}

std::string HardwareGate::reason() const { return faulted_ ? "hardware fault: " + message_ : ""; }

PoseFollower::PoseFollower(FollowerConfig config) {
  const std::string error = setConfig(config);
  if (!error.empty()) throw std::invalid_argument(error);
}

std::string PoseFollower::setConfig(const FollowerConfig& config) {
  std::string error = validate(config);
  if (!error.empty()) return error;
  config_ = config;
  pid_x_.setGains(config.linear);
  pid_y_.setGains(config.linear);
  pid_yaw_.setGains(config.angular);
  return "";
}

PathTrajectory PoseFollower::planFrom(const Pose2D& from, const PathGoal& path, std::size_t first) const {
  const std::vector<PathWaypoint> waypoints(path.waypoints.begin() + static_cast<std::ptrdiff_t>(first),
                                            path.waypoints.end());
  const bool timed = path.timed && first == 0;
  return PathTrajectory(from, waypoints, pathLimits(config_, path), pathOptions(config_, timed));
}

void PoseFollower::adopt(PathTrajectory trajectory, double now, std::size_t first) {
  trajectory_ = std::move(trajectory);
  first_waypoint_ = first;
  t0_ = now;
  last_reference_time_ = 0.0;
  last_update_ = -1.0;
  in_tolerance_since_ = -1.0;
  pid_x_.reset();
  pid_y_.reset();
  pid_yaw_.reset();
  state_ = FollowerState::Tracking;
  ++plans_;
}

namespace {
// What is wrong with a path before any planning, or empty.
std::string requestError(const PathGoal& path) {
  if (path.waypoints.empty()) return "the path is empty";
  if (!std::isfinite(path.max_speed) || path.max_speed < 0.0)
    return "max_speed " + omni_description::formatNumber(path.max_speed) + " m/s (allowed: 0, the configured limit, or more)";
  return "";
}
}  // namespace

std::string PoseFollower::check(const Pose2D& from, const PathGoal& path) const {
  const std::string error = requestError(path);
  if (!error.empty()) return error;
  return PathTrajectory::check(from, path.waypoints, pathLimits(config_, path), pathOptions(config_, path.timed));
}

void PoseFollower::start(const Pose2D& from, const PathGoal& path, double now) {
  const std::string error = requestError(path);
  if (!error.empty()) throw std::invalid_argument(error);
  // Planned before anything changes: a refused path leaves the follower as it was.
  PathTrajectory trajectory = planFrom(from, path, 0);
  path_ = path;
  stats_ = {};
  error_sq_sum_ = 0.0;
  abort_reason_.clear();
  started_ = now;
  progress_base_ = 0.0;
  progress_span_ = 1.0;
  adopt(std::move(trajectory), now, 0);
}

void PoseFollower::addSample(double error) {
  error_sq_sum_ += error * error;
  ++stats_.samples;
  stats_.rms = std::sqrt(error_sq_sum_ / static_cast<double>(stats_.samples));
  stats_.max = std::max(stats_.max, error);
}

void PoseFollower::cancel() {
  if (busy()) state_ = FollowerState::Idle;
}

void PoseFollower::abort(const std::string& reason) {
  if (!busy()) return;
  state_ = FollowerState::Aborted;
  abort_reason_ = reason;
}

FollowerOutput PoseFollower::update(double now, const std::optional<Pose2D>& pose, double pose_stamp) {
  FollowerOutput out;
  if (!busy()) return out;
  // A pose from the future (a clock ahead) is no pose: it would steer on a time not yet here.
  const bool fresh = pose && std::isfinite(pose->x) && std::isfinite(pose->y) && std::isfinite(pose->yaw) &&
                     classifyPose(config_, now, true, pose_stamp) == PoseAge::Fresh;
  if (!fresh) {
    if (state_ != FollowerState::Holding) {
      state_ = FollowerState::Holding;
      hold_since_ = now;
      // The robot stops near where the last fresh pose put it: the path resumes from there
      // through the waypoints it had not passed (the last one always remains).
      std::size_t next = 0;
      while (next + 1 < trajectory_.waypointCount() && trajectory_.waypointTime(next) <= last_reference_time_ + 1e-9)
        ++next;
      const double done = trajectory_.progress(last_reference_time_);
      progress_base_ += progress_span_ * done;
      progress_span_ *= 1.0 - done;
      resume_from_ = first_waypoint_ + next;
    }
    if (now - hold_since_ > config_.lost_timeout) {
      char reason[96];
      std::snprintf(reason, sizeof reason, "pose lost for %.1f s (pose_timeout %.2f s)", now - hold_since_,
                    config_.pose_timeout);
      abort(reason);
      return out;
    }
    out.active = true;  // an explicit zero: stop, and keep the goal
    return out;
  }
  if (state_ == FollowerState::Holding) {
    try {
      adopt(planFrom(*pose, path_, resume_from_), now, resume_from_);  // the old timing is void
    } catch (const std::invalid_argument& e) {
      abort(std::string("the path cannot resume from here: ") + e.what());
      return out;
    }
  }

  const double dt = last_update_ >= 0.0 ? now - last_update_ : 0.0;
  last_update_ = now;
  const double t = now - t0_;
  // The error is taken where the robot should have been when the pose was measured: a pose
  // a step or two old (a late fix, a camera going quiet before pose_timeout) must not read
  // as the robot falling behind and wind the command up.
  last_reference_time_ = std::clamp(std::min(t, pose_stamp - t0_), 0.0, trajectory_.duration());
  const PathTrajectory::Sample ref = trajectory_.at(last_reference_time_);
  const Pose2D& p = *pose;
  const double ex = ref.pose.x - p.x, ey = ref.pose.y - p.y;
  const double eyaw = wrapAngle(ref.pose.yaw - p.yaw);
  out.reference = ref.pose;
  out.reference_velocity = ref.velocity;
  out.position_error = std::hypot(ex, ey);
  out.yaw_error = eyaw;
  const Pose2D& goal = path_.last();
  out.goal_distance = std::hypot(goal.x - p.x, goal.y - p.y);
  out.progress = progress_base_ + progress_span_ * trajectory_.progress(last_reference_time_);
  const double goal_yaw_error = wrapAngle(goal.yaw - p.yaw);
  addSample(out.position_error);

  if (out.position_error > config_.max_tracking_error) {
    char reason[128];
    std::snprintf(reason, sizeof reason, "%.3f m behind the reference (max_tracking_error %.3f m): blocked?",
                  out.position_error, config_.max_tracking_error);
    abort(reason);
    return out;
  }
  if (t >= trajectory_.duration()) {
    state_ = FollowerState::Settling;
    const bool inside = out.goal_distance <= config_.xy_tolerance && std::abs(goal_yaw_error) <= config_.yaw_tolerance;
    if (!inside) {
      in_tolerance_since_ = -1.0;
    } else if (in_tolerance_since_ < 0.0) {
      in_tolerance_since_ = now;
    }
    if (inside && now - in_tolerance_since_ >= config_.settle_time - 1e-9) {
      state_ = FollowerState::Succeeded;
      return out;
    }
    if (t > trajectory_.duration() + config_.settle_timeout) {
      char reason[128];
      std::snprintf(reason, sizeof reason, "not within tolerance %.1f s after the trajectory's end (%.1f mm, %.2f deg off)",
                    config_.settle_timeout, out.goal_distance * 1e3, goal_yaw_error * 180.0 / M_PI);
      abort(reason);
      return out;
    }
  }

  const PathTrajectory::Sample ahead = trajectory_.at(t + config_.feedforward_lead);
  double ux = ahead.velocity.vx, uy = ahead.velocity.vy, uw = ahead.velocity.wz;
  if (dt > 0.0) {
    ux += pid_x_.update(ex, dt);
    uy += pid_y_.update(ey, dt);
    uw += pid_yaw_.update(eyaw, dt);
  } else {
    // First step of a plan: proportional only, the integral and derivative need a dt.
    ux += pid_x_.proportional(ex);
    uy += pid_y_.proportional(ey);
    uw += pid_yaw_.proportional(eyaw);
  }
  out.active = true;
  out.world = {ux, uy, uw};
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  out.body = {c * ux + s * uy, -s * ux + c * uy, uw};
  return out;
}

}  // namespace omni_control

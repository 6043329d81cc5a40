#include "omni_control/goal_lifecycle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace omni_control {

namespace {
std::string describe(const PathGoal& path, const std::string& source) {
  const Pose2D& goal = path.last();
  char text[200];
  const std::size_t n = path.waypoints.size();
  std::snprintf(text, sizeof text, "%s (%.3f, %.3f, %.1f deg)%s from %s",
                n == 1 ? "goal" : ("path of " + std::to_string(n) + " waypoints to").c_str(), goal.x, goal.y,
                goal.yaw * 180.0 / M_PI, path.timed ? ", timed," : "", source.c_str());
  return text;
}
}  // namespace

const char* toString(GoalStatus status) {
  switch (status) {
    case GoalStatus::Succeeded: return "succeeded";
    case GoalStatus::Aborted: return "aborted";
    case GoalStatus::Preempted: return "preempted";
    case GoalStatus::Rejected: return "rejected";
  }
  return "?";
}

GoalLifecycle::GoalLifecycle(FollowerConfig config) : follower_(std::move(config)) {}

bool GoalLifecycle::poseFresh(double now, const MeasuredPose& pose) const {
  return classifyPose(follower_.config(), now, pose.pose.has_value(), pose.stamp) == PoseAge::Fresh;
}

GoalLifecycle::Submission GoalLifecycle::submit(GoalId id, const PathGoal& path, const std::string& source, double now,
                                                const MeasuredPose& pose) {
  Submission s;
  s.reason = hardware_.faulted() ? hardware_.reason()
                                 : checkWaypoints(path, [this](const Pose2D& p) { return area_.check(p); });
  if (s.reason.empty() && !poseFresh(now, pose)) s.reason = "no fresh pose of the robot (camera lost or not seeing it)";
  // From where the robot is now: a timed path over the limits is refused here, not at its start.
  if (s.reason.empty()) s.reason = follower_.check(*pose.pose, path);
  if (!s.reason.empty()) {
    refuse(s.reason);
    return s;
  }
  // A goal still pending is replaced at once; a running one when the new one starts.
  if (pending_) s.replaced = GoalOutcome{pending_->id, GoalStatus::Preempted, "preempted by a newer goal (" + source + ")", {}};
  pending_ = Pending{id, path};
  source_ = source;
  ++counters_.accepted;
  s.accepted = true;
  return s;
}

void GoalLifecycle::refuse(const std::string& reason) {
  ++counters_.refused;
  last_refusal_ = reason;
}

GoalOutcome GoalLifecycle::outcome(GoalStatus status, const std::string& text, double now,
                                   const MeasuredPose& pose) const {
  GoalOutcome o{active_, status, text, {}};
  const TrackingStats& stats = follower_.stats();
  o.result.rms_error = stats.rms;
  o.result.max_error = stats.max;
  const bool arrived = status == GoalStatus::Succeeded && follower_.arrival() >= follower_.pathStart();
  o.result.duration = (arrived ? follower_.arrival() : now) - follower_.pathStart();
  if (pose.pose) {
    const Pose2D& goal = follower_.goal();
    o.result.final_position_error = std::hypot(goal.x - pose.pose->x, goal.y - pose.pose->y);
    o.result.final_yaw_error = wrapAngle(goal.yaw - pose.pose->yaw);
    o.result.final_pose = pose.pose;
  }
  return o;
}

GoalLifecycle::Step GoalLifecycle::step(double now, const MeasuredPose& pose, bool teleop_in_control) {
  Step s;
  last_now_ = now;
  last_pose_ = pose;
  startDue(now, pose, s);
  const unsigned plans_before = follower_.planCount();
  const FollowerState before = follower_.state();
  s.output = follower_.update(now, pose.pose, pose.stamp);
  if (!follower_.busy() && now < braking_until_ - kStartSlack) s.output.active = true;  // an explicit zero: braking
  last_reference_velocity_ = follower_.busy() ? s.output.reference_velocity : Twist2D{};
  if (follower_.planCount() != plans_before) s.new_plan = true;  // resumed after a hold
  s.state_changed = follower_.state() != before;

  // Teleop in control while a goal runs: the driver takes over, the goal ends.
  if (follower_.busy() && teleop_in_control) {
    s.ended.push_back(outcome(GoalStatus::Aborted, "overridden by teleop", now, pose));
    follower_.cancel();
    active_ = kNoClient;
    last_outcome_ = "aborted: overridden by teleop";
    s.notable = true;
  } else if (s.state_changed) {
    endByFollower(now, pose, s);
  }
  return s;
}

// The goal from parameters once the pose is fresh, then the pending goal.
void GoalLifecycle::startDue(double now, const MeasuredPose& pose, Step& s) {
  const auto start_due = [&] { return start_goal_ && poseFresh(now, pose) && !pending_ && !follower_.busy(); };
  if (start_due()) {
    // Checked again: the camera's footprint may have come since the parameters were read.
    const std::string why = hardware_.faulted() ? hardware_.reason() : area_.check(*start_goal_);
    if (!why.empty()) {
      refuse(why);
      s.notable = true;
      s.notices.push_back({GoalNotice::Level::Error, "goal from parameters refused: " + why});
      start_goal_.reset();
    }
  }
  if (start_due()) {
    pending_ = Pending{kNoClient, singleGoal(*start_goal_)};
    start_goal_.reset();
    source_ = "parameters";
    ++counters_.accepted;
    s.notices.push_back({GoalNotice::Level::Info, describe(pending_->path, source_)});
  }
  if (!pending_) return;
  // A timed path waits for its start time; its trajectory starts at that time itself when
  // the step comes less than kLateStart after it (steps fall between), else at the step.
  const double start_time = pending_->path.start_time;
  if (!hardware_.faulted() && start_time >= 0.0 && start_time > now + kStartSlack) return;
  const auto refused = [&](const std::string& why) {
    s.ended.push_back({pending_->id, GoalStatus::Aborted, why, {}});
    last_outcome_ = "aborted: " + why;
  };
  if (!hardware_.faulted() && poseFresh(now, pose) && follower_.busy()) {
    // A newer path starts from rest: the running one ends now and the base brakes first, for
    // as long as the trajectory's own deceleration would take from its reference velocity.
    s.ended.push_back(outcome(GoalStatus::Preempted, "preempted by a newer goal (" + source_ + ")", now, pose));
    follower_.cancel();
    active_ = kNoClient;
    const Twist2D& v = last_reference_velocity_;
    const TrajectoryLimits& l = config().limits;
    const double brake = std::max({std::abs(v.vx) / l.linear.max_deceleration, std::abs(v.vy) / l.linear.max_deceleration,
                                   std::abs(v.wz) / l.angular.max_deceleration});
    last_reference_velocity_ = {};
    if (brake > kMinBrake) {
      braking_until_ = now + brake;
      s.output.active = true;
      return;
    }
  }
  if (!hardware_.faulted() && now < braking_until_ - kStartSlack) return;
  if (hardware_.faulted()) {
    refused(hardware_.reason());  // submitted just before the fault came
  } else if (!poseFresh(now, pose)) {
    refused("no fresh pose of the robot when the goal was due to start");
  } else {
    // Planned again from where the robot is now (it was checked from its pose at submission).
    try {
      follower_.start(*pose.pose, pending_->path, start_time >= 0.0 && now - start_time < kLateStart ? start_time : now);
      s.started = pending_->path.last();
      active_ = pending_->id;
      s.new_plan = true;
    } catch (const std::invalid_argument& e) {
      refused(std::string("refused at its start: ") + e.what());
    }
  }
  pending_.reset();
}

// The follower's own ends: reached, aborted (lost pose, blocked, not settled), or holding.
void GoalLifecycle::endByFollower(double now, const MeasuredPose& pose, Step& s) {
  s.notable = true;
  const FollowerState after = follower_.state();
  if (after == FollowerState::Succeeded) {
    char text[128];
    std::snprintf(text, sizeof text, "reached: %.1f mm, %.2f deg off; from the reference %.1f mm RMS, %.1f mm max",
                  s.output.goal_distance * 1e3, std::abs(wrapAngle(follower_.goal().yaw - pose.pose->yaw)) * 180.0 / M_PI,
                  follower_.stats().rms * 1e3, follower_.stats().max * 1e3);
    s.ended.push_back(outcome(GoalStatus::Succeeded, text, now, pose));
    last_outcome_ = std::string("succeeded: ") + text;
    active_ = kNoClient;
    s.notices.push_back({GoalNotice::Level::Info, std::string("goal ") + text});
  } else if (after == FollowerState::Aborted) {
    s.ended.push_back(outcome(GoalStatus::Aborted, follower_.abortReason(), now, pose));
    last_outcome_ = "aborted: " + follower_.abortReason();
    active_ = kNoClient;
    s.notices.push_back({GoalNotice::Level::Warn, "goal aborted: " + follower_.abortReason()});
  } else if (after == FollowerState::Holding) {
    char text[128];
    std::snprintf(text, sizeof text, "pose stale (%.2f s old); stopped, holding the goal", now - pose.stamp);
    s.notices.push_back({GoalNotice::Level::Warn, text});
  }
}

GoalLifecycle::Cancel GoalLifecycle::cancel(GoalId id) {
  if (id == kNoClient) return Cancel::NotOurs;
  if (pending_ && pending_->id == id) {
    pending_.reset();
    return Cancel::Pending;
  }
  if (active_ == id) {
    follower_.cancel();
    active_ = kNoClient;
    last_outcome_ = "canceled";
    return Cancel::Active;
  }
  return Cancel::NotOurs;
}

std::vector<GoalOutcome> GoalLifecycle::stop(const std::string& text, bool& was_busy) {
  std::vector<GoalOutcome> ended;
  was_busy = follower_.busy() || pending_.has_value();
  if (pending_) ended.push_back({pending_->id, GoalStatus::Aborted, text, {}});
  if (active_ != kNoClient) ended.push_back(outcome(GoalStatus::Aborted, text, last_now_, last_pose_));
  pending_.reset();
  active_ = kNoClient;
  follower_.cancel();
  last_outcome_ = "stopped by service";
  return ended;
}

HardwareGate::Change GoalLifecycle::hardwareStatus(int level, const std::string& message,
                                                   std::vector<GoalOutcome>& ended, std::vector<GoalNotice>& notices) {
  const HardwareGate::Change change = hardware_.update(level, message);
  // On every ERROR, not only the first: nothing may run while it lasts.
  if (change != HardwareGate::Change::Refused && hardware_.faulted()) abortAll(ended, notices);
  return change;
}

// Ends the running, pending and start goals with the hardware fault.
void GoalLifecycle::abortAll(std::vector<GoalOutcome>& ended, std::vector<GoalNotice>& notices) {
  const std::string reason = hardware_.reason();
  if (follower_.busy()) {
    ended.push_back(outcome(GoalStatus::Aborted, reason, last_now_, last_pose_));
    follower_.abort(reason);
    active_ = kNoClient;
    last_outcome_ = "aborted: " + reason;
    ++counters_.hardware_aborts;
    notices.push_back({GoalNotice::Level::Error, "goal aborted: " + reason});
  }
  if (pending_) {
    ended.push_back({pending_->id, GoalStatus::Aborted, reason, {}});
    pending_.reset();
    last_outcome_ = "aborted: " + reason;
  }
  if (start_goal_) {
    refuse(reason);
    start_goal_.reset();
    notices.push_back({GoalNotice::Level::Error, "goal from parameters dropped: " + reason});
  }
}

}  // namespace omni_control

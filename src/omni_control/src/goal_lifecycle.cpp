#include "omni_control/goal_lifecycle.hpp"

#include <cmath>
#include <cstdio>

namespace omni_control {

namespace {
std::string describe(const Pose2D& goal, const std::string& source) {
  char text[160];
  std::snprintf(text, sizeof text, "goal (%.3f, %.3f, %.1f deg) from %s", goal.x, goal.y, goal.yaw * 180.0 / M_PI,
                source.c_str());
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

GoalLifecycle::Submission GoalLifecycle::submit(GoalId id, const Pose2D& goal, const std::string& source, double now,
                                                const MeasuredPose& pose) {
  Submission s;
  s.reason = hardware_.faulted() ? hardware_.reason() : area_.check(goal);
  if (s.reason.empty() && !poseFresh(now, pose)) s.reason = "no fresh pose of the robot (camera lost or not seeing it)";
  if (!s.reason.empty()) {
    refuse(s.reason);
    return s;
  }
  // A goal still pending is replaced at once; a running one when the new one starts.
  if (pending_) s.replaced = GoalOutcome{pending_->id, GoalStatus::Preempted, "preempted by a newer goal (" + source + ")"};
  pending_ = Pending{id, goal};
  source_ = source;
  ++counters_.accepted;
  s.accepted = true;
  return s;
}

void GoalLifecycle::refuse(const std::string& reason) {
  ++counters_.refused;
  last_refusal_ = reason;
}

GoalLifecycle::Step GoalLifecycle::step(double now, const MeasuredPose& pose, bool teleop_in_control) {
  Step s;
  startDue(now, pose, s);
  const unsigned plans_before = follower_.planCount();
  const FollowerState before = follower_.state();
  s.output = follower_.update(now, pose.pose, pose.stamp);
  if (follower_.planCount() != plans_before) s.new_plan = true;  // resumed after a hold
  s.state_changed = follower_.state() != before;

  // Teleop in control while a goal runs: the driver takes over, the goal ends.
  if (follower_.busy() && teleop_in_control) {
    follower_.cancel();
    s.ended.push_back({active_, GoalStatus::Aborted, "overridden by teleop"});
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
    pending_ = Pending{kNoClient, *start_goal_};
    start_goal_.reset();
    source_ = "parameters";
    ++counters_.accepted;
    s.notices.push_back({GoalNotice::Level::Info, describe(pending_->goal, source_)});
  }
  if (!pending_) return;
  if (hardware_.faulted()) {
    // Submitted just before the fault came.
    s.ended.push_back({pending_->id, GoalStatus::Aborted, hardware_.reason()});
    last_outcome_ = "aborted: " + hardware_.reason();
  } else if (poseFresh(now, pose)) {
    if (follower_.busy())
      s.ended.push_back({active_, GoalStatus::Preempted, "preempted by a newer goal (" + source_ + ")"});
    follower_.start(*pose.pose, pending_->goal, now);
    s.started = pending_->goal;
    active_ = pending_->id;
    s.new_plan = true;
  } else {
    s.ended.push_back({pending_->id, GoalStatus::Aborted, "no fresh pose of the robot when the goal was due to start"});
    last_outcome_ = "aborted: " + s.ended.back().text;
  }
  pending_.reset();
}

// The follower's own ends: reached, aborted (lost pose, blocked, not settled), or holding.
void GoalLifecycle::endByFollower(double now, const MeasuredPose& pose, Step& s) {
  s.notable = true;
  const FollowerState after = follower_.state();
  if (after == FollowerState::Succeeded) {
    char text[128];
    std::snprintf(text, sizeof text, "reached: %.1f mm, %.2f deg off, %.1f mm max off the line",
                  s.output.goal_distance * 1e3, std::abs(wrapAngle(follower_.goal().yaw - pose.pose->yaw)) * 180.0 / M_PI,
                  follower_.maxLineDeviation() * 1e3);
    s.ended.push_back({active_, GoalStatus::Succeeded, text});
    last_outcome_ = std::string("succeeded: ") + text;
    active_ = kNoClient;
    s.notices.push_back({GoalNotice::Level::Info, std::string("goal ") + text});
  } else if (after == FollowerState::Aborted) {
    s.ended.push_back({active_, GoalStatus::Aborted, follower_.abortReason()});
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
  if (pending_) ended.push_back({pending_->id, GoalStatus::Aborted, text});
  if (active_ != kNoClient) ended.push_back({active_, GoalStatus::Aborted, text});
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
    follower_.abort(reason);
    ended.push_back({active_, GoalStatus::Aborted, reason});
    active_ = kNoClient;
    last_outcome_ = "aborted: " + reason;
    ++counters_.hardware_aborts;
    notices.push_back({GoalNotice::Level::Error, "goal aborted: " + reason});
  }
  if (pending_) {
    ended.push_back({pending_->id, GoalStatus::Aborted, reason});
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

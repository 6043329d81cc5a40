// The life of the follower's goals (ROS-free): a goal (a path; a goal pose is a path of one
// waypoint) is checked (rejected, or accepted and pending), starts at the next control step
// (a timed path: at its start time; after a moving path it preempts: once braked) (active), and ends succeeded, aborted (no fresh
// pose at its start, lost pose, blocked, not settled in time, a hardware fault, teleop taking
// over, the stop service) or preempted (by a newer goal), or is canceled by its client. The
// PID control itself is PoseFollower's; the ROS layer maps goal ids to action handles, logs
// the notices and publishes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omni_control/follower.hpp"
#include "omni_control/goal_validation.hpp"

namespace omni_control {

// Names a goal for its client; kNoClient for goals nobody waits on (rviz, parameters).
using GoalId = std::uint64_t;
constexpr GoalId kNoClient = 0;

enum class GoalStatus { Succeeded, Aborted, Preempted, Rejected };

// How a path went, for its client: the errors from the trajectory's reference while it ran,
// and where the robot ended.
struct PathResult {
  double rms_error = 0.0, max_error = 0.0;  // m
  double final_position_error = 0.0;        // m from the last waypoint
  double final_yaw_error = 0.0;             // rad, last waypoint − pose
  // s from the start to the end: for a path reached, to when the robot came within the
  // tolerances for good (not counting the settle_time that confirms it).
  double duration = 0.0;
  std::optional<Pose2D> final_pose;         // none when the path never started
};

struct GoalOutcome {
  GoalId id = kNoClient;
  GoalStatus status = GoalStatus::Aborted;
  std::string text;
  PathResult result;
};

// A line for the log, worded for it.
struct GoalNotice {
  enum class Level { Info, Warn, Error };
  Level level = Level::Info;
  std::string text;
};

// The robot's pose as last measured: none yet, or `pose` at `stamp` (s).
struct MeasuredPose {
  std::optional<Pose2D> pose;
  double stamp = -1.0;
};

class GoalLifecycle {
 public:
  explicit GoalLifecycle(FollowerConfig config = {});

  // What one control step did.
  struct Step {
    FollowerOutput output;
    std::vector<GoalOutcome> ended;
    std::optional<Pose2D> started;  // the last waypoint of the path that started at this step
    bool new_plan = false;          // a trajectory was planned (a start, or resuming after a hold)
    bool state_changed = false;     // the follower's state changed
    bool notable = false;           // worth a diagnostics update now
    std::vector<GoalNotice> notices;
  };
  struct Submission {
    bool accepted = false;
    std::string reason;                   // why not, when refused
    std::optional<GoalOutcome> replaced;  // a pending goal it replaced
  };
  struct Counters {
    std::uint64_t accepted = 0, refused = 0, hardware_aborts = 0;
  };

  // Empty when valid; the config is unchanged otherwise.
  std::string setConfig(const FollowerConfig& config) { return follower_.setConfig(config); }
  const FollowerConfig& config() const { return follower_.config(); }
  // Whether `pose` may steer at `now`.
  bool poseFresh(double now, const MeasuredPose& pose) const;

  // The goal given at start (parameters): runs once the pose is fresh, checked again then.
  void setStartGoal(const Pose2D& goal) { start_goal_ = goal; }
  // A path in world from `source`: refused (hardware fault, a waypoint outside the area, no
  // fresh pose, a path the trajectory generator refuses from the robot's pose) or pending,
  // replacing a path still pending (preempted at once); a running path is preempted when
  // this one starts.
  Submission submit(GoalId id, const PathGoal& path, const std::string& source, double now, const MeasuredPose& pose);
  Submission submit(GoalId id, const Pose2D& goal, const std::string& source, double now, const MeasuredPose& pose) {
    return submit(id, singleGoal(goal), source, now, pose);
  }
  // Counts a goal refused before it could be submitted (its frame, its values).
  void refuse(const std::string& reason);
  // One control step at `now`; `teleop_in_control`: the driver's commands outrank ours now.
  Step step(double now, const MeasuredPose& pose, bool teleop_in_control);

  enum class Cancel { NotOurs, Pending, Active };
  // The client canceled goal `id`: dropped if pending, stopped if running.
  Cancel cancel(GoalId id);
  // The stop service: ends the pending and the running goal with `text`. `was_busy`: there was one.
  std::vector<GoalOutcome> stop(const std::string& text, bool& was_busy);

  // One hardware status (a DiagnosticStatus level and message); while faulted every goal is
  // ended with the fault and new ones are refused.
  HardwareGate::Change hardwareStatus(int level, const std::string& message, std::vector<GoalOutcome>& ended,
                                      std::vector<GoalNotice>& notices);

  const PoseFollower& follower() const { return follower_; }
  const HardwareGate& hardware() const { return hardware_; }
  const GoalArea& area() const { return area_; }
  GoalArea& area() { return area_; }
  // The running goal's client (kNoClient when none, or nobody waits on it).
  GoalId activeId() const { return active_; }
  bool pending() const { return pending_.has_value(); }
  const std::string& lastOutcome() const { return last_outcome_; }
  const std::string& lastRefusal() const { return last_refusal_; }
  const Counters& counters() const { return counters_; }

 private:
  void startDue(double now, const MeasuredPose& pose, Step& s);
  void endByFollower(double now, const MeasuredPose& pose, Step& s);
  void abortAll(std::vector<GoalOutcome>& ended, std::vector<GoalNotice>& notices);
  // The outcome of the running path, with its result at `now` from `pose`.
  GoalOutcome outcome(GoalStatus status, const std::string& text, double now, const MeasuredPose& pose) const;

  PoseFollower follower_;
  HardwareGate hardware_;
  GoalArea area_;
  // A timed path starts at the first step not before its start time (to a stamp's rounding)
  // and keeps its timing when that step is less than kLateStart late.
  static constexpr double kStartSlack = 1e-6, kLateStart = 0.1;
  // A preempted path slower than this (its braking time, s) needs no braking.
  static constexpr double kMinBrake = 0.02;
  double braking_until_ = -1.0;       // a preempted path brakes until then
  Twist2D last_reference_velocity_;   // of the running path, world
  std::optional<Pose2D> start_goal_;
  double last_now_ = 0.0;    // of the last step, for the results of ends between steps
  MeasuredPose last_pose_;
  struct Pending {
    GoalId id;
    PathGoal path;
  };
  std::optional<Pending> pending_;
  GoalId active_ = kNoClient;
  std::string source_;  // of the newest accepted goal
  std::string last_outcome_ = "none yet";
  std::string last_refusal_;
  Counters counters_;
};

const char* toString(GoalStatus status);

}  // namespace omni_control

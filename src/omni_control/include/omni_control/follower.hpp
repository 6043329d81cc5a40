// The trajectory follower (ROS-free): the paper's eq. 2 around a path's trajectory.
//
//   Ẋm = Ẋr + Kp·e + Ki·∫e + Kd·ė   per world axis x, y, θ (θ error wrapped),
//
// with Xr from PathTrajectory (a goal pose is a path of one waypoint), then rotated into the
// body frame by the measured heading. The error is taken to the reference at the pose's
// stamp; the reference velocity is fed forward. After the trajectory ends the reference is
// the last waypoint; the path is done when the pose stays within the tolerances for
// settle_time. A stale pose stops the robot and holds the path, which then resumes from the
// robot through the waypoints not yet passed; the path is aborted when the pose stays away,
// when the robot falls too far behind the reference (blocked) or when it does not settle in
// time.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include "omni_control/path_goal.hpp"
#include "omni_control/path_trajectory.hpp"
#include "omni_control/pid.hpp"
#include "omni_control/trajectory.hpp"

namespace omni_control {

struct FollowerConfig {
  TrajectoryLimits limits;          // per body axis
  double max_lateral_acceleration = 0.5;       // m/s², on curves
  double max_jerk = 0.0;                       // m/s³ along the path; 0: no jerk limit
  double corner_angle = 10.0 * M_PI / 180.0;   // rad: a sharper turn between segments is a corner
  double corner_tolerance = 0.0;               // m: 0 stops at corners, more cuts them by that much
  PidGains linear{3.0, 2.0, 0.0, 0.05, 0.15, 0.04};  // x and y
  PidGains angular{3.0, 2.0, 0.0, 0.2, 0.6, 0.04};
  double xy_tolerance = 0.002;      // m
  double yaw_tolerance = 0.004;     // rad (0.23°)
  double settle_time = 0.2;         // s within both tolerances
  double pose_timeout = 0.2;        // s: an older pose is stale, so stop and hold (at most 1 s)
  double max_future = 0.05;         // s a pose's stamp may be ahead of now; later: refused (clock ahead?)
  double lost_timeout = 2.0;        // s of stale pose before the goal is aborted
  double max_tracking_error = 0.1;  // m from the reference before the goal is aborted
  double settle_timeout = 10.0;     // s after the trajectory's end before the goal is aborted
  // The reference velocity is taken this far ahead: a command holds for a control period
  // and the base ramps to it, so the velocity due mid-period is the one to send.
  double feedforward_lead = 0.02;   // s: one control period, measured best
};
// Empty when valid; otherwise a message naming the parameter, its value and what is allowed.
std::string validate(const FollowerConfig& config);
// The trajectory generator's limits and options for `path` under `config`.
PathLimits pathLimits(const FollowerConfig& config, const PathGoal& path);
PathOptions pathOptions(const FollowerConfig& config, bool timed);

// Upper bound on pose_timeout: a stale pose must stop the robot within a second.
constexpr double kMaxPoseTimeout = 1.0;

enum class PoseAge { Fresh, Missing, Stale, Future };
// Whether a pose stamped `stamp` may steer at `now`; a Future one counts as no pose.
PoseAge classifyPose(const FollowerConfig& config, double now, bool have_pose, double stamp);
const char* toString(PoseAge age);

enum class FollowerState { Idle, Tracking, Settling, Holding, Succeeded, Aborted };
const char* toString(FollowerState state);

struct FollowerOutput {
  bool active = false;   // a command to send (also zero while holding)
  Twist2D body;          // the command, body frame
  Twist2D world;         // the same in world
  Pose2D reference;      // where the robot should be now
  Twist2D reference_velocity;  // and how fast, world
  double position_error = 0.0;  // |reference − pose| (m)
  double yaw_error = 0.0;       // reference − pose (rad)
  double goal_distance = 0.0;   // |goal − pose| (m)
  double progress = 0.0;        // 0–1 of the path
};

// The errors of a path's run, from its fresh poses.
struct TrackingStats {
  double rms = 0.0, max = 0.0;  // |reference − pose| (m)
  std::size_t samples = 0;
};

// The hardware's health as the control loop reports it (a DiagnosticStatus level and
// message). A fault ends the running goal and refuses new ones until the hardware reports
// OK or WARN again; an ended goal is never resumed by itself, it has to be sent again.
class HardwareGate {
 public:
  // diagnostic_msgs/DiagnosticStatus levels.
  static constexpr int kOk = 0, kWarn = 1, kError = 2, kStale = 3;
  enum class Change { None, FaultBegan, FaultEnded, Refused };
  // One status. ERROR and STALE (health unknown) are faults. A level outside 0..3 is
  // Refused and changes nothing.
  Change update(int level, const std::string& message);
  bool faulted() const { return faulted_; }
  // "hardware fault: <message>" while faulted, else "".
  std::string reason() const;
  // For diagnostics: "ok", or the reason.
  std::string status() const { return faulted_ ? reason() : "ok"; }

 private:
  bool faulted_ = false;
  std::string message_;
};

class PoseFollower {
 public:
  explicit PoseFollower(FollowerConfig config = {});
  // Empty when valid; the config is unchanged otherwise. Gains change bumplessly.
  std::string setConfig(const FollowerConfig& config);
  const FollowerConfig& config() const { return config_; }

  // Plans `path` from `from`, starting at `now` (s). Throws std::invalid_argument for
  // non-finite poses or a path the trajectory generator refuses (with its reason).
  void start(const Pose2D& from, const PathGoal& path, double now);
  void start(const Pose2D& from, const Pose2D& goal, double now) { start(from, singleGoal(goal), now); }
  // Why start() would refuse `path` from `from`, or empty.
  std::string check(const Pose2D& from, const PathGoal& path) const;
  // Ends the goal without a result: no more commands.
  void cancel();
  // Ends a running goal as Aborted with `reason` (e.g. a hardware fault); no-op when idle.
  void abort(const std::string& reason);
  // One control step at `now`: `pose` measured at `pose_stamp` (nullopt when none yet).
  FollowerOutput update(double now, const std::optional<Pose2D>& pose, double pose_stamp);

  FollowerState state() const { return state_; }
  bool busy() const {
    return state_ == FollowerState::Tracking || state_ == FollowerState::Settling || state_ == FollowerState::Holding;
  }
  const std::string& abortReason() const { return abort_reason_; }
  const PathTrajectory& trajectory() const { return trajectory_; }
  const PathGoal& path() const { return path_; }
  // The last waypoint.
  const Pose2D& goal() const { return path_.last(); }
  const TrackingStats& stats() const { return stats_; }
  // When the path started (s), and when the current trajectory did (later after a hold).
  double pathStart() const { return started_; }
  // When the robot came within the tolerances for good (Succeeded only): the path's end, the
  // settle_time after it being the check that it stays.
  double arrival() const { return in_tolerance_since_; }
  double trajectoryStart() const { return t0_; }
  // The waypoints the current trajectory runs through: path().waypoints from this index on.
  std::size_t firstWaypoint() const { return first_waypoint_; }
  // Bumped whenever a new trajectory is planned (start, or resuming after a hold).
  unsigned planCount() const { return plans_; }

 private:
  // The trajectory from `from` through path's waypoints from `first` on, timed only from the
  // start; throws std::invalid_argument as PathTrajectory does.
  PathTrajectory planFrom(const Pose2D& from, const PathGoal& path, std::size_t first) const;
  // Runs `trajectory` from `now`, the feedback afresh.
  void adopt(PathTrajectory trajectory, double now, std::size_t first);
  void addSample(double error);

  FollowerConfig config_;
  FollowerState state_ = FollowerState::Idle;
  PathTrajectory trajectory_;
  PathGoal path_;
  std::size_t first_waypoint_ = 0;
  std::size_t resume_from_ = 0;  // where the path resumes after a hold
  // Progress of the whole path at the current trajectory's start, and the share it covers.
  double progress_base_ = 0.0, progress_span_ = 1.0;
  double last_reference_time_ = 0.0;  // of the current trajectory, at the last fresh pose
  PidAxis pid_x_, pid_y_, pid_yaw_;
  double started_ = 0.0;
  double t0_ = 0.0;
  double last_update_ = -1.0;
  double hold_since_ = 0.0;
  double in_tolerance_since_ = -1.0;
  TrackingStats stats_;
  double error_sq_sum_ = 0.0;
  std::string abort_reason_;
  unsigned plans_ = 0;
};

}  // namespace omni_control

#pragma once
// When the follower steps in lockstep with a simulator: ROS-free, fed the clock, the poses
// and the simulated camera's syncs, and asked again whenever one of them comes.
//
// Step k runs at exactly t_k = k / rate of simulated time, with the pose of t_k, and the
// simulator is not let past t_k before the step's command is in. So the same run results at
// any sim_speed.
//
// A camera frame's fix is acted on at once, not at the next t_k: a camera frame due before t_k
// gets a step of its own at the camera's sync time (the simulator waits for the camera there
// anyway), held until the camera has published and the fused pose of its fix is in. Whether
// such a step runs, and on what, is thus decided by simulated time, and the fusion has taken
// the fix in before the simulator reaches the next odometry. A fix not in fix_grace of wall time
// after the camera moved on is taken as none (the tracker found no robot; first_fix_grace
// before the first pose, whose connection may still be being made); after max_missed of those
// in a row, frames get no step until the pose is fresh again, so that a camera that sees no
// robot does not slow the simulation down.
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>

#include "omni_control/goal_lifecycle.hpp"

namespace omni_control {

struct LockstepConfig {
  double rate = 50.0;             // Hz: the regular steps
  bool camera = false;            // a simulated camera's syncs are followed
  double fix_grace = 0.05;        // s of wall time after the camera moved on: its frame had no fix
  double first_fix_grace = 0.5;   // the same before the first pose
  double camera_silence = 0.15;   // s of wall time held at its frame: the camera is gone
  double late_pose = 0.2;         // s of wall time since the sync: a pose due at t_k is late, go on
  double no_camera_sync = 0.2;    // s of wall time with no camera sync where one is due: go without
  double resend_after = 0.1;      // s of wall time: a sync not answered is sent again
  int max_missed = 3;             // camera frames in a row with no fix before they get no step
  double min_clock_step = 0.002;  // s: the simulator's cycle until one is measured
};

// What the caller sees at a decision.
struct LockstepInput {
  double clock = 0.0;       // simulated time now: the newest /clock
  double wall = 0.0;        // monotonic wall time, s
  double clock_step = 0.0;  // the simulator's cycle as measured (0: not yet)
  double since_sync = 0.0;  // wall s since the last sync was sent
};

struct LockstepDecision {
  enum class Action {
    Wait,  // nothing to do until a pose, a sync or the clock comes (or a short timeout)
    Step,  // a control step at `time`, then a sync to `until`
    Sync,  // a sync to `until` alone (a camera frame without a fix, a restarted simulation)
  };
  enum class Note {
    None,
    ClockWentBack,      // the simulator restarted: joined again from `clock_was`
    CameraStuck,        // the camera did not move on from its frame: stepping without it
    CameraSilentSince,  // no sync of the camera's since its last frame: stepping without it
    CameraSilentYet,    // no sync of the camera's yet: stepping without it
  };
  Action action = Action::Wait;
  Note note = Note::None;
  double time = 0.0;
  double until = -1.0;
  double clock_was = 0.0;
  std::optional<MeasuredPose> pose;  // the newest pose this decision took: the caller's pose now
  bool resend = false;               // Wait: send a sync to target() again (one may be lost)
};

class LockstepScheduler {
 public:
  // Whether a pose is fresh at a time (the follower's own rule).
  using Freshness = std::function<bool(double now, const MeasuredPose& pose)>;

  LockstepScheduler(LockstepConfig config, Freshness fresh);

  // Joins the simulation at `clock`: the first target, to be sent as a sync.
  double start(double clock, double wall);
  // A pose came (already checked); one older than the last starts the history afresh.
  void addPose(const MeasuredPose& pose);
  // The camera synced to `until`, its next frame's time.
  void addCameraSync(double until);

  LockstepDecision decide(const LockstepInput& in);

  // The regular step's time: a clock at it must bring a decision.
  double wakeTime() const { return static_cast<double>(k_) / config_.rate; }
  // What the simulator was last told it may run to.
  double target() const { return target_; }
  // The camera's newest sync (negative: none).
  double cameraUntil() const { return camera_frames_.empty() ? -1.0 : camera_frames_.back(); }
  // The measured spacing of pose stamps (0: not yet).
  double posePeriod() const { return pose_period_; }
  const MeasuredPose& pose() const { return pose_; }
  std::size_t pendingPoses() const { return pending_.size(); }

 private:
  double chooseTarget(double after, double wall);
  void take(LockstepDecision& d);  // the front pending pose becomes the pose

  LockstepConfig config_;
  Freshness fresh_;
  std::int64_t k_ = 1;
  double last_clock_ = 0.0;
  double target_ = 0.0;
  bool camera_step_ = false;     // target_ is a camera frame's, before t_k
  double camera_done_at_ = -1.0;  // wall time the camera was seen past target_
  double target_at_ = 0.0;       // wall time target_ was set
  double held_at_ = -1.0;        // wall time the clock was seen at the camera's frame
  bool camera_framed_ = false;   // the camera has moved on from a frame of ours before
  bool camera_absent_ = false;   // no sync of the camera's seen in time: steps go without it
  int missed_ = 0;               // camera steps in a row that got no pose
  // The camera's syncs (its frames' times) not yet stepped past, oldest first, and always its
  // newest: a frame due just after a step can have been published, and the camera have synced
  // on to its next, before that step chooses its next target; the frame still gets its step.
  std::deque<double> camera_frames_;
  std::deque<MeasuredPose> pending_;  // come in, taken by the steps in order
  MeasuredPose pose_;
  double pose_period_ = 0.0;
};

}  // namespace omni_control

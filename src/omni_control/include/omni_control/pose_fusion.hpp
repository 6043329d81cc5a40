// Camera + wheel-odometry fusion (ROS-free): the world -> odom correction.
//
// The camera measures T_wb, the pose of base_link in world, at the image's capture stamp,
// which arrives late by the camera latency. Odometry gives T_ob, base_link in odom, at
// 50 Hz. The correction T_wo = T_wb(camera) · T_ob(stamp)⁻¹ uses odometry AT THE FIX'S
// STAMP (from a short history), so that world -> base_link = T_wo · T_ob(now) is right
// now and not one latency behind: at 0.3 m/s a 50 ms latency would otherwise cost 15 mm.
//
// Clock offsets: only arrival − stamp = latency − offset (offset: camera clock ahead) is
// observable, so an offset cannot be told from latency and is NOT estimated or corrected
// here: "correcting" it would mean assuming some latency. A camera clock ahead by more
// than latency + max_future makes every fix a Future rejection; one behind by more than
// max_age − latency makes every fix TooOld. Either way the fused pose goes silent (the
// follower stops) and the rejection carries the measured arrival − stamp, so the warning
// tells the operator how far off the clock is: fix the clock (chrony/NTP). A smaller offset
// is accepted and costs what a latency error would: speed × offset (3 mm per 10 ms at
// 0.3 m/s).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "omni_control/kinematics.hpp"  // Pose2D, wrapAngle

namespace omni_control {

// a ∘ b: b expressed in a's frame, mapped to a's parent.
Pose2D compose(const Pose2D& a, const Pose2D& b);
Pose2D inverse(const Pose2D& p);
// From a to b by w ∈ [0, 1] (beyond it, extrapolated): position linearly, yaw the short way.
Pose2D interpolate(const Pose2D& a, const Pose2D& b, double w);

// Odometry poses at their stamps, newest last, bounded to `length` seconds.
class PoseHistory {
 public:
  explicit PoseHistory(double length = 2.0) : length_(length) {}

  // False (and nothing stored) for a non-finite sample or one not newer than the newest.
  bool add(double t, const Pose2D& pose);
  // The pose at t: interpolated between the samples around it; past the newest sample,
  // extrapolated from the last two by at most max_extrapolation seconds. Empty before
  // the oldest sample, or further ahead.
  std::optional<Pose2D> at(double t, double max_extrapolation = 0.0) const;

  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  double oldest() const;  // NaN when empty
  double newest() const;  // NaN when empty
  // The time between the two newest samples: the odometry's period. NaN with fewer than two.
  double spacing() const;
  const Pose2D& newestPose() const { return samples_.back().pose; }  // not empty
  double length() const { return length_; }
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    double t;
    Pose2D pose;
  };
  double length_;
  std::deque<Sample> samples_;
};

enum class FixResult {
  Accepted,
  NonFinite,   // NaN or infinity in the stamp, pose or time
  Future,      // stamp later than now + max_future (camera clock ahead?)
  TooOld,      // stamp earlier than now − max_age, or than the odometry history
  OutOfOrder,  // stamp not later than the last accepted fix
  NoOdometry,  // the odometry does not reach the stamp (odometry missing or late)
  NoHeading,   // a position-only fix with no full fix within max_heading_age before it
};
constexpr std::size_t kFixResultCount = 7;
const char* toString(FixResult result);

// Upper bound on camera_timeout: dead reckoning on the wheels alone for longer is not allowed.
constexpr double kMaxCameraTimeout = 1.0;

struct PoseFusionConfig {
  double max_future = 0.05;         // s a stamp may be ahead of now (clock jitter)
  double max_age = 1.0;             // s a stamp may be behind now
  double camera_timeout = 0.2;      // s after its stamp a fix is no longer fresh (at most 1 s)
  double correction_gain = 1.0;     // (0, 1]: share of each fix's innovation taken
  double history_length = 2.0;      // s of odometry kept; >= max_age
  double max_extrapolation = 0.05;  // s odometry may be extrapolated past its newest sample
  double rate_window = 1.0;         // s over which the fix rate is counted
  // s a position-only fix (the heading ball hidden) may follow the last full fix: the heading
  // meanwhile is the odometry's, which drifts by the wheels' slip.
  double max_heading_age = 2.0;
  Pose2D initial;                   // world -> odom until the first fix
};

// Empty when valid; otherwise a message naming the field, its value and what is allowed.
std::string validate(const PoseFusionConfig& config);

// base_link in world at `stamp`.
struct StampedPose {
  double stamp = 0.0;
  Pose2D pose;
};

class PoseFusion {
 public:
  // Throws std::invalid_argument for an invalid config (see validate()).
  explicit PoseFusion(PoseFusionConfig config);

  // Odometry base_link in odom at t. False when refused: non-finite, or not newer than the
  // previous sample (a clock that went back needs reset()).
  bool addOdometry(double t, const Pose2D& odom);

  // A camera fix: base_link in world at `stamp`, received at time `now`. `heading_seen` false:
  // a position-only fix (the tracker saw the centre ball alone): its yaw is ignored, the
  // heading stays the odometry's since the last full fix, and it is refused (NoHeading) when
  // that fix is more than max_heading_age older.
  FixResult addFix(double stamp, const Pose2D& world_pose, double now, bool heading_seen = true);
  // Whether an odometry sample at or before `stamp` is still due, by the odometry's period: a
  // fix that beat that sample in is better taken after it (interpolated, not extrapolated),
  // and then does not depend on which of the two came first.
  bool odometryDue(double stamp) const;

  // world -> odom: the initial value until the first fix.
  const Pose2D& correction() const { return correction_; }
  // base_link in world for an odometry pose: correction ∘ odom.
  Pose2D fuse(const Pose2D& odom) const { return compose(correction_, odom); }
  // The fused pose at the newest odometry sample, stamped with it: what goes out at each
  // odometry sample and also at each accepted fix, so that a fix's correction reaches the
  // follower at once rather than at the next odometry. Empty without odometry, or while the
  // last fix is not fresh at that sample (silence means "camera lost").
  std::optional<StampedPose> latest() const;

  bool hasFix() const { return has_fix_; }
  double lastFixStamp() const { return last_fix_stamp_; }
  // now − stamp of the last accepted fix; infinity before the first.
  double fixAge(double now) const;
  // True while the last accepted fix is at most camera_timeout old (to a nanosecond, the
  // resolution of stamps: exactly camera_timeout old is fresh despite rounding).
  bool fresh(double now) const { return fixAge(now) <= config_.camera_timeout + 1e-9; }
  // Accepted fixes per second, by arrival time, over the last rate_window.
  double fixRate(double now) const;
  // arrival − stamp of the last fix seen (accepted or not): latency + clock offset.
  double lastDelay() const { return last_delay_; }

  std::uint64_t accepted() const { return counts_[0]; }
  // Of those, position-only fixes (the heading ball hidden).
  std::uint64_t acceptedPositionOnly() const { return position_only_; }
  std::uint64_t count(FixResult result) const { return counts_[static_cast<std::size_t>(result)]; }
  std::uint64_t rejected() const;

  const PoseFusionConfig& config() const { return config_; }
  const PoseHistory& history() const { return history_; }
  // Back to the start: no history, no fix, the initial correction; counters are kept.
  void reset();

 private:
  PoseFusionConfig config_;
  PoseHistory history_;
  Pose2D correction_;
  bool has_fix_ = false;
  double last_fix_stamp_ = 0.0;
  double last_heading_stamp_ = 0.0;  // of the last full fix
  double last_delay_;
  std::deque<double> arrivals_;  // of accepted fixes, within rate_window
  std::array<std::uint64_t, kFixResultCount> counts_{};
  std::uint64_t position_only_ = 0;
};

}  // namespace omni_control

#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/follower.hpp"

using namespace omni_control;

// ---- PID axis ----

TEST(PidAxis, ProportionalIntegralAndDerivativeParts) {
  PidAxis pid({2.0, 0.5, 0.0, 0.0, 0.0, 0.0});
  // Constant error 0.1 for 1 s at 100 Hz: u = Kp·e + Ki·e·t.
  double u = 0.0;
  for (int i = 0; i < 100; ++i) u = pid.update(0.1, 0.01);
  EXPECT_NEAR(u, 2.0 * 0.1 + 0.5 * 0.1 * 1.0, 1e-12);
  EXPECT_NEAR(pid.integralTerm(), 0.05, 1e-12);

  // Unfiltered derivative of a ramp e = 0.3·t is 0.3.
  PidAxis d({0.0, 0.0, 1.0, 0.0, 0.0, 0.0});
  for (int i = 0; i <= 10; ++i) u = d.update(0.3 * i * 0.01, 0.01);
  EXPECT_NEAR(u, 0.3, 1e-12);
}

TEST(PidAxis, FilteredDerivativeTamesAStep) {
  // A 1 mm step in the error (pixel noise) is 0.1 m/s of raw derivative at 100 Hz.
  PidAxis raw({0.0, 0.0, 1.0, 0.0, 0.0, 0.0});
  PidAxis filtered({0.0, 0.0, 1.0, 0.0, 0.0, 0.04});
  raw.update(0.0, 0.01);
  filtered.update(0.0, 0.01);
  const double u_raw = raw.update(0.001, 0.01);
  const double u_filt = filtered.update(0.001, 0.01);
  EXPECT_NEAR(u_raw, 0.1, 1e-12);
  EXPECT_NEAR(u_filt, 0.1 * 0.01 / 0.05, 1e-12);  // first-order: α = dt / (τ + dt)
  // Then it decays with time constant τ.
  double u = 0.0;
  for (int i = 0; i < 20; ++i) u = filtered.update(0.001, 0.01);
  EXPECT_LT(u, 0.02 * std::pow(0.8, 19) + 1e-9);
}

TEST(PidAxis, AntiWindupClampsAndStopsIntegrating) {
  // Integral limit: |Ki·∫e| never exceeds it.
  PidAxis clamped({0.0, 10.0, 0.0, 0.05, 0.0, 0.0});
  for (int i = 0; i < 1000; ++i) clamped.update(1.0, 0.01);
  EXPECT_NEAR(clamped.integralTerm(), 0.05, 1e-12);

  // Saturated output: no integration while the error pushes into the limit, so the
  // output comes off the limit as soon as the error changes sign.
  PidAxis pid({1.0, 1.0, 0.0, 0.0, 0.1, 0.0});
  for (int i = 0; i < 500; ++i) EXPECT_LE(pid.update(0.5, 0.01), 0.1 + 1e-12);
  EXPECT_TRUE(pid.saturated());
  EXPECT_LT(pid.integralTerm(), 0.01);  // would be 2.5 without anti-windup
  EXPECT_LT(pid.update(-0.05, 0.01), 0.0);
}

TEST(PidAxis, NonFiniteInputLeavesStateAlone) {
  PidAxis pid({1.0, 1.0, 0.1, 0.0, 0.0, 0.0});
  pid.update(0.1, 0.01);
  const double integral = pid.integralTerm();
  EXPECT_EQ(pid.update(NAN, 0.01), 0.0);
  EXPECT_EQ(pid.update(0.1, 0.0), 0.0);
  EXPECT_EQ(pid.update(0.1, INFINITY), 0.0);
  EXPECT_EQ(pid.integralTerm(), integral);
  EXPECT_NE(validate(PidGains{-1.0, 0, 0, 0, 0, 0}, "linear/").find("linear/kp is -1"), std::string::npos);
  EXPECT_NE(validate(PidGains{1.0, NAN, 0, 0, 0, 0}, "angular/").find("angular/ki"), std::string::npos);
}

// ---- the follower in a loop with a simple plant ----

namespace {
// The base as the follower sees it: the base controller's per-axis acceleration limits on
// the body twist at 500 Hz, perfect wheels, the pose measured exactly.
struct Plant {
  Pose2D pose;
  Twist2D body, target;
  BaseControllerConfig limits;
  bool blocked = false;
  void step(double dt) {
    body.vx = limitAxis(body.vx, target.vx, limits.linear, dt);
    body.vy = limitAxis(body.vy, target.vy, limits.linear, dt);
    body.wz = limitAxis(body.wz, target.wz, limits.angular, dt);
    if (blocked) return;
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    pose.x += (c * body.vx - s * body.vy) * dt;
    pose.y += (s * body.vx + c * body.vy) * dt;
    pose.yaw = wrapAngle(pose.yaw + body.wz * dt);
  }
};

struct RunResult {
  FollowerState end = FollowerState::Idle;
  double time = 0.0;
  Pose2D pose;
  double max_line_deviation = 0.0;
  double max_turn_from_start = 0.0;
  // Off the line when the first replan came, and the most after it (-1: no replan).
  double deviation_at_replan = -1.0, max_deviation_after_replan = -1.0;
};

// Follower at 50 Hz, plant at 500 Hz, until the goal ends or `limit` seconds pass.
RunResult drive(PoseFollower& f, Plant& plant, const Pose2D& goal, double limit = 20.0, double stale_from = 1e9,
          double stale_until = 1e9) {
  f.start(plant.pose, goal, 0.0);
  RunResult r;
  const double start_yaw = plant.pose.yaw;
  const LineTrajectory line(plant.pose, goal, f.config().limits);  // for the distance off the line
  double stamp = 0.0;
  for (int k = 0; k <= static_cast<int>(limit * 500); ++k) {
    const double t = k * 0.002;
    if (k % 10 == 0) {
      if (t < stale_from || t >= stale_until) stamp = t;  // else the pose stops coming
      const FollowerOutput out = f.update(t, plant.pose, stamp);
      plant.target = out.active ? out.body : Twist2D{};
      if (!f.busy()) {
        r.end = f.state();
        r.time = t;
        break;
      }
    }
    plant.step(0.002);
    r.max_turn_from_start = std::max(r.max_turn_from_start, std::abs(wrapAngle(plant.pose.yaw - start_yaw)));
    const double deviation = line.distanceFromLine(plant.pose.x, plant.pose.y);
    r.max_line_deviation = std::max(r.max_line_deviation, deviation);
    if (f.planCount() > 1 && r.deviation_at_replan < 0.0) r.deviation_at_replan = deviation;
    if (r.deviation_at_replan >= 0.0) r.max_deviation_after_replan = std::max(r.max_deviation_after_replan, deviation);
  }
  r.pose = plant.pose;
  return r;
}
}  // namespace

TEST(PoseFollower, SeedRunReachesTheGoal) {
  PoseFollower f;
  Plant plant;
  plant.pose = {0.0, 1.2, 0.0};
  const RunResult r = drive(f, plant, {0.4, 2.0, 0.0});
  ASSERT_EQ(r.end, FollowerState::Succeeded);
  EXPECT_LT(std::hypot(r.pose.x - 0.4, r.pose.y - 2.0), f.config().xy_tolerance);
  EXPECT_LT(std::abs(r.pose.yaw), f.config().yaw_tolerance);
  // The plant lags the profile by its ramps only: well under a millimetre off the line.
  EXPECT_LT(r.max_line_deviation, 1e-3);
  // The trajectory's own 2.8 s, plus settling.
  EXPECT_GT(r.time, f.trajectory().duration());
  EXPECT_LT(r.time, f.trajectory().duration() + 1.5);
}

TEST(PoseFollower, ClosedLoopStepResponseRemovesAnOffset) {
  // The robot starts 20 mm right of where the plan starts: feedback pulls it onto the line
  // at about Kp (3/s), with no overshoot beyond the integral's.
  PoseFollower f;
  Plant plant;
  plant.pose = {0.02, 1.5, 0.0};
  f.start({0.0, 1.5, 0.0}, {0.0, 1.5, 0.0}, 0.0);
  double overshoot = 0.0, at_1s = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.002;
    if (k % 10 == 0) {
      const auto out = f.update(t, plant.pose, t);
      plant.target = out.active ? out.body : Twist2D{};
    }
    plant.step(0.002);
    overshoot = std::max(overshoot, -plant.pose.x);
    if (k == 500) at_1s = plant.pose.x;
  }
  EXPECT_LT(at_1s, 0.02 * std::exp(-1.0));  // faster than e^{-t} (Kp alone gives e^{-3t})
  EXPECT_LT(overshoot, 0.004);
  EXPECT_EQ(f.state(), FollowerState::Succeeded);
}

TEST(PoseFollower, WrapsTheHeadingTheShortWay) {
  PoseFollower f;
  Plant plant;
  plant.pose = {0.0, 1.5, 3.0};
  const RunResult r = drive(f, plant, {0.2, 1.7, -3.0});
  ASSERT_EQ(r.end, FollowerState::Succeeded);
  EXPECT_LT(std::abs(wrapAngle(r.pose.yaw + 3.0)), f.config().yaw_tolerance);
  EXPECT_LT(r.max_turn_from_start, 2 * M_PI - 6.0 + 0.01);  // 0.28 rad, never the long way
}

TEST(PoseFollower, StalePoseHoldsThenResumes) {
  PoseFollower f;
  Plant plant;
  plant.pose = {0.0, 1.2, 0.0};
  // The pose stops for 1 s in mid-run (less than lost_timeout): stop, hold, go on.
  const RunResult r = drive(f, plant, {0.4, 2.0, 0.0}, 20.0, 1.0, 2.0);
  EXPECT_EQ(r.end, FollowerState::Succeeded);
  EXPECT_EQ(f.planCount(), 2u);
  EXPECT_LT(std::hypot(r.pose.x - 0.4, r.pose.y - 2.0), f.config().xy_tolerance);
  // The stop itself leaves the line: the stale pose first reads as the robot running ahead,
  // which slows both world axes by the same feedback, then each body axis brakes alone.
  ASSERT_GE(r.deviation_at_replan, 0.0);
  EXPECT_LT(r.deviation_at_replan, 8e-3);
  // Replanned from where it stopped, straight to the goal: never further off than there.
  EXPECT_LT(r.max_deviation_after_replan, r.deviation_at_replan + 0.2e-3);
}

TEST(PoseFollower, APoseAFewStepsOldIsComparedWithTheReferenceAtItsStamp) {
  // Mid-cruise on the seed line, the robot exactly on its reference; then the poses stop
  // coming (a camera gone quiet, not yet pose_timeout). The last pose, compared with where
  // the robot should be *now*, would read as falling behind by the cruise speed × its age
  // and raise the command above cruise; compared at its stamp it reads as on track.
  PoseFollower f;
  f.start({0.0, 1.2, 0.0}, {0.4, 2.0, 0.0}, 0.0);
  const double t1 = 1.2;  // cruising
  const Pose2D on_track = f.trajectory().at(t1).pose;
  FollowerOutput fresh{};
  for (double t = 0.0; t <= t1 + 1e-9; t += 0.02) fresh = f.update(t, f.trajectory().at(t).pose, t);
  const double cruise = std::hypot(fresh.world.vx, fresh.world.vy);
  ASSERT_NEAR(cruise, std::hypot(0.18, 0.36), 0.005);
  for (double t = t1 + 0.02; t <= t1 + 0.04 + 1e-9; t += 0.02) {
    const FollowerOutput late = f.update(t, on_track, t1);  // 20 and 40 ms old (< pose_timeout)
    EXPECT_EQ(f.state(), FollowerState::Tracking);
    EXPECT_NEAR(late.position_error, 0.0, 1e-6) << "at " << t;
    EXPECT_NEAR(std::hypot(late.world.vx, late.world.vy), cruise, 1e-3) << "at " << t;
  }
}

TEST(PoseFollower, StaleCommandsAZeroAndAbortsWhenThePoseStaysAway) {
  PoseFollower f;
  f.start({0.0, 1.2, 0.0}, {0.4, 2.0, 0.0}, 0.0);
  const Pose2D p{0.0, 1.2, 0.0};
  auto out = f.update(0.0, p, 0.0);
  EXPECT_TRUE(out.active);
  out = f.update(0.5, p, 0.0);  // 0.5 s old > pose_timeout 0.2 s
  EXPECT_EQ(f.state(), FollowerState::Holding);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.body.vx, 0.0);
  EXPECT_EQ(out.body.vy, 0.0);
  EXPECT_EQ(out.body.wz, 0.0);
  out = f.update(1.0, std::nullopt, 0.0);
  EXPECT_EQ(f.state(), FollowerState::Holding);
  out = f.update(2.6, p, 0.0);  // held 2.1 s > lost_timeout 2 s
  EXPECT_EQ(f.state(), FollowerState::Aborted);
  EXPECT_FALSE(out.active);
  EXPECT_NE(f.abortReason().find("pose lost"), std::string::npos);
  // A NaN pose counts as no pose.
  f.start(p, {0.4, 2.0, 0.0}, 10.0);
  f.update(10.0, Pose2D{NAN, 1.2, 0.0}, 10.0);
  EXPECT_EQ(f.state(), FollowerState::Holding);
}

TEST(PoseFollower, BlockedRobotAborts) {
  PoseFollower f;
  Plant plant;
  plant.pose = {0.0, 1.2, 0.0};
  plant.blocked = true;
  const RunResult r = drive(f, plant, {0.4, 2.0, 0.0});
  EXPECT_EQ(r.end, FollowerState::Aborted);
  EXPECT_NE(f.abortReason().find("behind the reference"), std::string::npos);
  // Within the time the reference needs to get max_tracking_error ahead.
  EXPECT_LT(r.time, 1.0);
}

TEST(PoseFollower, CancelStopsCommands) {
  PoseFollower f;
  f.start({0.0, 1.2, 0.0}, {0.4, 2.0, 0.0}, 0.0);
  EXPECT_TRUE(f.update(0.0, Pose2D{0.0, 1.2, 0.0}, 0.0).active);
  f.cancel();
  EXPECT_EQ(f.state(), FollowerState::Idle);
  EXPECT_FALSE(f.update(0.02, Pose2D{0.0, 1.2, 0.0}, 0.02).active);
}

TEST(PoseFollower, ConfigIsValidated) {
  FollowerConfig c;
  c.xy_tolerance = 0.0;
  EXPECT_NE(validate(c).find("xy_tolerance is 0"), std::string::npos);
  EXPECT_THROW(PoseFollower{c}, std::invalid_argument);
  PoseFollower f;
  c = FollowerConfig{};
  c.linear.kp = NAN;
  EXPECT_FALSE(f.setConfig(c).empty());
  EXPECT_EQ(f.config().linear.kp, FollowerConfig{}.linear.kp);
}

TEST(PoseFollower, PoseTimeoutIsAtMostOneSecond) {
  FollowerConfig c;
  c.pose_timeout = 1.0;
  EXPECT_EQ(validate(c), "");
  c.pose_timeout = 1.5;
  EXPECT_NE(validate(c).find("pose_timeout is 1.5; allowed: a number in (0, 1]"), std::string::npos);
  c = FollowerConfig{};
  c.max_future = -0.01;
  EXPECT_NE(validate(c).find("max_future"), std::string::npos);
}

TEST(PoseFollower, APoseFromTheFutureIsNoPose) {
  const FollowerConfig c;  // max_future 0.05 s, pose_timeout 0.2 s
  EXPECT_EQ(classifyPose(c, 10.0, true, 10.0), PoseAge::Fresh);
  EXPECT_EQ(classifyPose(c, 10.0, true, 10.04), PoseAge::Fresh);  // clock jitter
  EXPECT_EQ(classifyPose(c, 10.0, true, 10.06), PoseAge::Future);
  EXPECT_EQ(classifyPose(c, 10.0, true, 9.7), PoseAge::Stale);
  EXPECT_EQ(classifyPose(c, 10.0, false, 10.0), PoseAge::Missing);
  EXPECT_EQ(classifyPose(c, 10.0, true, NAN), PoseAge::Missing);

  // A camera clock 1 s ahead: every pose is refused, so the robot stops and the goal is
  // aborted after lost_timeout, as for no pose at all.
  PoseFollower f;
  const Pose2D p{0.0, 1.2, 0.0};
  f.start(p, {0.4, 2.0, 0.0}, 0.0);
  EXPECT_TRUE(f.update(0.0, p, 0.0).active);
  FollowerOutput out = f.update(0.02, Pose2D{0.01, 1.21, 0.0}, 1.02);
  EXPECT_EQ(f.state(), FollowerState::Holding);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.body.vx, 0.0);
  EXPECT_EQ(out.body.vy, 0.0);
  EXPECT_EQ(out.body.wz, 0.0);
  for (double t = 0.04; t < 2.5 && f.busy(); t += 0.02) {
    out = f.update(t, p, t + 1.0);
    EXPECT_EQ(out.body.vx, 0.0);
    EXPECT_EQ(out.body.vy, 0.0);
  }
  EXPECT_EQ(f.state(), FollowerState::Aborted);
  EXPECT_NE(f.abortReason().find("pose lost"), std::string::npos);
}

TEST(PoseFollower, AbortEndsARunningGoalOnly) {
  PoseFollower f;
  f.abort("hardware fault: x");  // idle: nothing to end
  EXPECT_EQ(f.state(), FollowerState::Idle);
  EXPECT_EQ(f.abortReason(), "");
  const Pose2D p{0.0, 1.2, 0.0};
  f.start(p, {0.4, 2.0, 0.0}, 0.0);
  f.update(0.0, p, 0.0);
  f.abort("hardware fault: wheel_1 stalled");
  EXPECT_EQ(f.state(), FollowerState::Aborted);
  EXPECT_EQ(f.abortReason(), "hardware fault: wheel_1 stalled");
  EXPECT_FALSE(f.update(0.02, p, 0.02).active);  // and it stays ended with a good pose
  EXPECT_EQ(f.state(), FollowerState::Aborted);
}

// ---- the hardware gate ----

TEST(HardwareGate, AnErrorFaultsUntilOkAndNamesTheMessage) {
  HardwareGate g;
  EXPECT_FALSE(g.faulted());
  EXPECT_EQ(g.reason(), "");
  EXPECT_EQ(g.update(HardwareGate::kOk, "ok"), HardwareGate::Change::None);
  EXPECT_EQ(g.update(HardwareGate::kWarn, "slow bus"), HardwareGate::Change::None);
  EXPECT_FALSE(g.faulted());
  EXPECT_EQ(g.update(HardwareGate::kError, "driver 2 stalled"), HardwareGate::Change::FaultBegan);
  EXPECT_TRUE(g.faulted());
  EXPECT_EQ(g.reason(), "hardware fault: driver 2 stalled");
  // Still in ERROR: no new fault, the newest message.
  EXPECT_EQ(g.update(HardwareGate::kError, "driver 2 stalled, driver 3 silent"), HardwareGate::Change::None);
  EXPECT_EQ(g.reason(), "hardware fault: driver 2 stalled, driver 3 silent");
  EXPECT_EQ(g.update(HardwareGate::kOk, "ok"), HardwareGate::Change::FaultEnded);
  EXPECT_FALSE(g.faulted());
  EXPECT_EQ(g.status(), "ok");
}

TEST(HardwareGate, StaleIsAFaultAndABadLevelIsRefused) {
  HardwareGate g;
  EXPECT_EQ(g.update(HardwareGate::kStale, ""), HardwareGate::Change::FaultBegan);
  EXPECT_EQ(g.reason(), "hardware fault: stale");
  EXPECT_EQ(g.update(7, "?"), HardwareGate::Change::Refused);
  EXPECT_EQ(g.update(-1, "?"), HardwareGate::Change::Refused);
  EXPECT_TRUE(g.faulted());  // unchanged by the refused ones
  EXPECT_EQ(g.update(HardwareGate::kWarn, "recovering"), HardwareGate::Change::FaultEnded);
  EXPECT_EQ(g.update(200, "?"), HardwareGate::Change::Refused);
  EXPECT_FALSE(g.faulted());
}

// ---- paths on the same plant ----

namespace {
struct PathRun {
  FollowerState end = FollowerState::Idle;
  double time = 0.0;
  Pose2D pose;
  double max_error = 0.0;       // from the reference at the pose's time (m)
  double sum_sq = 0.0;
  int samples = 0;
  bool progress_monotone = true;
  double last_progress = 0.0;
  std::vector<double> closest;  // per waypoint: the plant's closest pass (m)
};

PathRun followPath(PoseFollower& f, Plant& plant, const PathGoal& path, double limit = 40.0, double stale_from = 1e9,
                   double stale_until = 1e9) {
  f.start(plant.pose, path, 0.0);
  PathRun r;
  r.closest.assign(path.waypoints.size(), 1e9);
  double stamp = 0.0;
  for (int k = 0; k <= static_cast<int>(limit * 500); ++k) {
    const double t = k * 0.002;
    if (k % 10 == 0) {
      if (t < stale_from || t >= stale_until) stamp = t;
      const FollowerOutput out = f.update(t, plant.pose, stamp);
      plant.target = out.active ? out.body : Twist2D{};
      if (!f.busy()) {
        r.end = f.state();
        r.time = t;
        break;
      }
      if (stamp == t) {
        r.max_error = std::max(r.max_error, out.position_error);
        r.sum_sq += out.position_error * out.position_error;
        ++r.samples;
        if (out.progress < r.last_progress - 1e-9) r.progress_monotone = false;
        r.last_progress = out.progress;
      }
    }
    plant.step(0.002);
    for (std::size_t i = 0; i < path.waypoints.size(); ++i)
      r.closest[i] = std::min(r.closest[i], std::hypot(plant.pose.x - path.waypoints[i].pose.x,
                                                       plant.pose.y - path.waypoints[i].pose.y));
  }
  r.pose = plant.pose;
  return r;
}

PathGoal circle(double cx, double cy, double radius, int points, double max_speed) {
  PathGoal g;
  g.max_speed = max_speed;
  for (int i = 0; i <= points; ++i) {
    const double a = -M_PI / 2 + 2 * M_PI * i / points;
    g.waypoints.push_back({{cx + radius * std::cos(a), cy + radius * std::sin(a), 0.0}, 0.0});
  }
  return g;
}
}  // namespace

TEST(PoseFollowerPath, FollowsACircleWithoutStoppingCloseToItsReference) {
  // r 0.4 m at 0.3 m/s as a 100-gon (25 mm chords, 3.6° turns: gentle, no corner), starting
  // on it. On this plant (exact pose, the base's ramps) what is left is each command held
  // for a 20 ms step while the velocity turns (0.225 m/s² centripetal): under a millimetre.
  PoseFollower f;
  Plant plant;
  plant.pose = {0.0, 1.6, 0.0};
  const PathGoal path = circle(0.0, 2.0, 0.4, 100, 0.3);
  const PathRun r = followPath(f, plant, path);
  ASSERT_EQ(r.end, FollowerState::Succeeded);
  EXPECT_LT(r.max_error, 1.5e-3);
  EXPECT_LT(std::sqrt(r.sum_sq / r.samples), 1e-3);
  EXPECT_TRUE(r.progress_monotone);
  EXPECT_NEAR(r.last_progress, 1.0, 1e-9);
  // Never stopping on the way: the circle's length at 0.3 m/s plus the two ramps and settling.
  const double length = 2 * M_PI * 0.4;
  EXPECT_LT(r.time, length / 0.3 + 1.5);
  EXPECT_GT(f.trajectory().duration(), length / 0.3);
  for (std::size_t i = 1; i + 1 < path.waypoints.size(); ++i) EXPECT_FALSE(f.trajectory().stopsAt(i)) << i;
  // The follower's own statistics agree with the ones taken here.
  EXPECT_NEAR(f.stats().max, r.max_error, 1e-9);
}

TEST(PoseFollowerPath, StopsAtTheCornersOfASquare) {
  PoseFollower f;
  Plant plant;
  plant.pose = {-0.25, 1.75, 0.0};
  PathGoal square;
  for (auto [x, y] : {std::pair{0.25, 1.75}, {0.25, 2.25}, {-0.25, 2.25}, {-0.25, 1.75}})
    square.waypoints.push_back({{x, y, 0.0}, 0.0});
  const PathRun r = followPath(f, plant, square);
  ASSERT_EQ(r.end, FollowerState::Succeeded);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(f.trajectory().stopsAt(i));
    EXPECT_LT(r.closest[i], 1e-3) << "corner " << i;  // stopped at, not cut
  }
  EXPECT_LT(r.max_error, 1.5e-3);
}

TEST(PoseFollowerPath, CutsCornersWithinTheirToleranceWhenAsked) {
  FollowerConfig c;
  c.corner_tolerance = 0.03;
  PoseFollower f(c);
  Plant plant;
  plant.pose = {-0.25, 1.75, 0.0};
  PathGoal path;
  path.waypoints = {{{0.25, 1.75, 0.0}, 0.0}, {{0.25, 2.25, 0.0}, 0.0}};
  const PathRun r = followPath(f, plant, path);
  ASSERT_EQ(r.end, FollowerState::Succeeded);
  EXPECT_FALSE(f.trajectory().stopsAt(0));
  EXPECT_GT(r.closest[0], 0.005);         // cut
  EXPECT_LT(r.closest[0], 0.03 + 1e-3);   // within the tolerance
}

TEST(PoseFollowerPath, AHoldResumesThroughTheWaypointsNotYetPassed) {
  // Four waypoints along a line with a dog-leg; the pose stops for 1 s after the robot has
  // passed the first two. The resumed trajectory runs from where it stopped through the
  // rest: it never goes back to the first ones.
  PoseFollower f;
  Plant plant;
  plant.pose = {-0.5, 2.0, 0.0};
  PathGoal path;
  path.waypoints = {{{-0.3, 2.0, 0.0}, 0.0}, {{-0.1, 2.0, 0.0}, 0.0}, {{0.1, 2.2, 0.0}, 0.0}, {{0.3, 2.2, 0.0}, 0.0}};
  const double passed = PoseFollower().check(plant.pose, path).empty()
                            ? PathTrajectory(plant.pose, path.waypoints, pathLimits(f.config(), path)).waypointTime(1) + 0.1
                            : 0.0;
  ASSERT_GT(passed, 0.1);
  const PathRun r = followPath(f, plant, path, 40.0, passed, passed + 1.0);
  ASSERT_EQ(r.end, FollowerState::Succeeded);
  EXPECT_EQ(f.planCount(), 2u);
  EXPECT_EQ(f.firstWaypoint(), 2u);
  EXPECT_LT(std::hypot(r.pose.x - 0.3, r.pose.y - 2.2), f.config().xy_tolerance);
  EXPECT_TRUE(r.progress_monotone);
}

TEST(PoseFollowerPath, RefusesWhatTheGeneratorRefuses) {
  PoseFollower f;
  const Pose2D from{0.0, 2.0, 0.0};
  EXPECT_EQ(f.check(from, PathGoal()), "the path is empty");
  PathGoal slow = singleGoal({0.3, 2.0, 0.0});
  slow.max_speed = -0.1;
  EXPECT_NE(f.check(from, slow).find("max_speed"), std::string::npos);
  // Timed: 0.3 m in 0.5 s is beyond 0.36 m/s.
  PathGoal fast = singleGoal({0.3, 2.0, 0.0});
  fast.timed = true;
  fast.waypoints[0].time = 0.5;
  const std::string why = f.check(from, fast);
  EXPECT_NE(why.find("segment 0"), std::string::npos) << why;
  EXPECT_THROW(f.start(from, fast, 0.0), std::invalid_argument);
  EXPECT_FALSE(f.busy());
  // The same at an easy pace is taken, and its timing kept.
  fast.waypoints[0].time = 3.0;
  EXPECT_EQ(f.check(from, fast), "");
  f.start(from, fast, 0.0);
  EXPECT_NEAR(f.trajectory().duration(), 3.0, 1e-9);
}

TEST(PoseFollowerPath, MaxSpeedCapsTheSpeedAlongThePath) {
  // A diagonal in the body frame: the axes alone would allow 0.36·√2 along it.
  PoseFollower f;
  PathGoal path = singleGoal({0.5, 2.5, 0.0});
  path.max_speed = 0.2;
  f.start({0.0, 2.0, 0.0}, path, 0.0);
  double top = 0.0;
  for (double t = 0.0; t <= f.trajectory().duration(); t += 0.005) {
    const auto v = f.trajectory().at(t).velocity;
    top = std::max(top, std::hypot(v.vx, v.vy));
  }
  EXPECT_LE(top, 0.2 + 1e-6);
  EXPECT_GT(top, 0.2 - 1e-3);
}

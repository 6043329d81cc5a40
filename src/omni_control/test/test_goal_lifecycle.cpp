#include <gtest/gtest.h>

#include "omni_control/goal_lifecycle.hpp"

using namespace omni_control;

namespace {
constexpr double kDt = 0.02;  // the follower's step
const Pose2D kStart{0.0, 1.2, 0.0};
const Pose2D kGoal{0.4, 2.0, 0.0};

GoalLifecycle makeLifecycle() {
  GoalLifecycle g;
  g.area() = GoalArea(Workspace::rectangle(-0.7, 0.7, 1.0, 3.0));
  return g;
}

MeasuredPose at(const Pose2D& p, double stamp) { return {p, stamp}; }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST(GoalLifecycle, SubmittedGoalIsPendingThenActiveAtTheNextStep) {
  GoalLifecycle g = makeLifecycle();
  const auto s = g.submit(7, kGoal, "move_base action", 1.0, at(kStart, 1.0));
  ASSERT_TRUE(s.accepted);
  EXPECT_FALSE(s.replaced);
  EXPECT_TRUE(g.pending());
  EXPECT_EQ(g.activeId(), kNoClient);
  const auto step = g.step(1.0, at(kStart, 1.0), false);
  ASSERT_TRUE(step.started);
  EXPECT_EQ(step.started->x, kGoal.x);
  EXPECT_TRUE(step.new_plan);
  EXPECT_TRUE(step.ended.empty());
  EXPECT_FALSE(g.pending());
  EXPECT_EQ(g.activeId(), 7u);
  EXPECT_TRUE(g.follower().busy());
  EXPECT_TRUE(step.output.active);
  EXPECT_EQ(g.counters().accepted, 1u);
}

TEST(GoalLifecycle, GoalAtThePoseSucceedsAfterSettling) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(3, kStart, "rviz", 0.0, at(kStart, 0.0)).accepted);
  GoalLifecycle::Step step;
  double t = 0.0;
  for (; t < 1.0 && (step.ended.empty()); t += kDt) step = g.step(t, at(kStart, t), false);
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].id, 3u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Succeeded);
  EXPECT_TRUE(contains(step.ended[0].text, "reached"));
  EXPECT_TRUE(step.notable);
  EXPECT_TRUE(step.state_changed);
  EXPECT_TRUE(contains(g.lastOutcome(), "succeeded: reached"));
  EXPECT_EQ(g.activeId(), kNoClient);
  EXPECT_GE(t, g.config().settle_time);
}

TEST(GoalLifecycle, RejectsGoalsOutsideTheAreaWithoutAFreshPoseOrDuringAFault) {
  GoalLifecycle g = makeLifecycle();
  auto s = g.submit(1, {5.0, 2.0, 0.0}, "rviz", 1.0, at(kStart, 1.0));
  EXPECT_FALSE(s.accepted);
  EXPECT_FALSE(s.reason.empty());
  s = g.submit(2, kGoal, "rviz", 1.0, MeasuredPose{});
  EXPECT_FALSE(s.accepted);
  EXPECT_TRUE(contains(s.reason, "no fresh pose"));
  s = g.submit(3, kGoal, "rviz", 1.0, at(kStart, 0.5));  // 0.5 s old > pose_timeout
  EXPECT_TRUE(contains(s.reason, "no fresh pose"));
  std::vector<GoalOutcome> ended;
  std::vector<GoalNotice> notices;
  EXPECT_EQ(g.hardwareStatus(HardwareGate::kError, "motor 2 stalled", ended, notices), HardwareGate::Change::FaultBegan);
  s = g.submit(4, kGoal, "rviz", 1.0, at(kStart, 1.0));
  EXPECT_TRUE(contains(s.reason, "motor 2 stalled"));
  g.refuse("the goal has no frame_id");
  EXPECT_EQ(g.counters().refused, 5u);
  EXPECT_EQ(g.lastRefusal(), "the goal has no frame_id");
  EXPECT_EQ(g.counters().accepted, 0u);
  EXPECT_FALSE(g.pending());
}

TEST(GoalLifecycle, NewerGoalPreemptsThePendingOneAtOnceAndTheRunningOneWhenItStarts) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(1, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  const auto s = g.submit(2, {0.2, 2.0, 0.0}, "b", 0.0, at(kStart, 0.0));
  ASSERT_TRUE(s.replaced);
  EXPECT_EQ(s.replaced->id, 1u);
  EXPECT_EQ(s.replaced->status, GoalStatus::Preempted);
  EXPECT_EQ(s.replaced->text, "preempted by a newer goal (b)");
  auto step = g.step(0.0, at(kStart, 0.0), false);
  EXPECT_TRUE(step.ended.empty());
  EXPECT_EQ(g.activeId(), 2u);
  step = g.step(kDt, at(kStart, kDt), false);
  ASSERT_TRUE(g.submit(3, kGoal, "c", kDt, at(kStart, kDt)).accepted);
  step = g.step(2 * kDt, at(kStart, 2 * kDt), false);
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].id, 2u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Preempted);
  EXPECT_EQ(step.ended[0].text, "preempted by a newer goal (c)");
  EXPECT_EQ(g.activeId(), 3u);
}

TEST(GoalLifecycle, CancelDropsAPendingGoalAndStopsARunningOne) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(1, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  EXPECT_EQ(g.cancel(9), GoalLifecycle::Cancel::NotOurs);
  EXPECT_EQ(g.cancel(kNoClient), GoalLifecycle::Cancel::NotOurs);
  EXPECT_EQ(g.cancel(1), GoalLifecycle::Cancel::Pending);
  EXPECT_FALSE(g.pending());
  auto step = g.step(0.0, at(kStart, 0.0), false);
  EXPECT_FALSE(step.started);
  ASSERT_TRUE(g.submit(2, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  g.step(0.0, at(kStart, 0.0), false);
  EXPECT_EQ(g.cancel(2), GoalLifecycle::Cancel::Active);
  EXPECT_FALSE(g.follower().busy());
  EXPECT_EQ(g.lastOutcome(), "canceled");
  step = g.step(kDt, at(kStart, kDt), false);
  EXPECT_FALSE(step.output.active);
  EXPECT_TRUE(step.ended.empty());
}

TEST(GoalLifecycle, TeleopInControlAbortsTheRunningGoal) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(5, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  g.step(0.0, at(kStart, 0.0), false);
  const auto step = g.step(kDt, at(kStart, kDt), true);
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].id, 5u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Aborted);
  EXPECT_EQ(step.ended[0].text, "overridden by teleop");
  EXPECT_TRUE(step.notable);
  EXPECT_FALSE(g.follower().busy());
  EXPECT_EQ(g.lastOutcome(), "aborted: overridden by teleop");
  // Teleop with no goal running ends nothing.
  EXPECT_TRUE(g.step(2 * kDt, at(kStart, 2 * kDt), true).ended.empty());
}

TEST(GoalLifecycle, StalePoseAtTheStartAbortsThePendingGoal) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(4, kGoal, "a", 1.0, at(kStart, 1.0)).accepted);
  const auto step = g.step(1.5, at(kStart, 1.0), false);  // 0.5 s old by the step
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].id, 4u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Aborted);
  EXPECT_TRUE(contains(step.ended[0].text, "no fresh pose of the robot when the goal was due to start"));
  EXPECT_FALSE(step.started);
  EXPECT_FALSE(g.follower().busy());
}

TEST(GoalLifecycle, StalePoseHoldsThenAbortsWhenItStaysAway) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(6, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  g.step(0.0, at(kStart, 0.0), false);
  auto step = g.step(0.5, at(kStart, 0.0), false);
  EXPECT_EQ(g.follower().state(), FollowerState::Holding);
  ASSERT_EQ(step.notices.size(), 1u);
  EXPECT_EQ(step.notices[0].level, GoalNotice::Level::Warn);
  EXPECT_TRUE(contains(step.notices[0].text, "pose stale (0.50 s old)"));
  EXPECT_TRUE(step.ended.empty());
  step = g.step(2.6, at(kStart, 0.0), false);  // held 2.1 s > lost_timeout
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Aborted);
  EXPECT_TRUE(contains(step.ended[0].text, "pose lost"));
  EXPECT_EQ(g.activeId(), kNoClient);
}

TEST(GoalLifecycle, NotSettlingInTimeAborts) {
  FollowerConfig c;
  c.settle_timeout = 0.5;
  GoalLifecycle g(c);
  g.area() = GoalArea(Workspace::rectangle(-0.7, 0.7, 1.0, 3.0));
  const Pose2D goal{0.0, 1.2, 0.0};
  const Pose2D off{0.005, 1.2, 0.0};  // 5 mm off the goal, beyond xy_tolerance, and it never moves
  ASSERT_TRUE(g.submit(8, goal, "a", 0.0, at(off, 0.0)).accepted);
  GoalLifecycle::Step step;
  double t = 0.0;
  for (; t < 5.0 && step.ended.empty(); t += kDt) step = g.step(t, at(off, t), false);
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].id, 8u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Aborted);
  EXPECT_GE(t, c.settle_timeout);
  EXPECT_LT(t, 2.0);
  EXPECT_TRUE(contains(g.lastOutcome(), "aborted: "));
}

TEST(GoalLifecycle, HardwareFaultEndsTheRunningPendingAndStartGoals) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(1, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  g.step(0.0, at(kStart, 0.0), false);
  ASSERT_TRUE(g.submit(2, {0.2, 2.0, 0.0}, "b", 0.0, at(kStart, 0.0)).accepted);
  g.setStartGoal(kGoal);
  std::vector<GoalOutcome> ended;
  std::vector<GoalNotice> notices;
  EXPECT_EQ(g.hardwareStatus(HardwareGate::kError, "driver 1 silent", ended, notices),
            HardwareGate::Change::FaultBegan);
  ASSERT_EQ(ended.size(), 2u);
  EXPECT_EQ(ended[0].id, 1u);
  EXPECT_EQ(ended[1].id, 2u);
  for (const auto& o : ended) {
    EXPECT_EQ(o.status, GoalStatus::Aborted);
    EXPECT_TRUE(contains(o.text, "driver 1 silent"));
  }
  EXPECT_EQ(notices.size(), 2u);  // the running goal aborted, the start goal dropped
  EXPECT_EQ(g.counters().hardware_aborts, 1u);
  EXPECT_FALSE(g.follower().busy());
  EXPECT_FALSE(g.pending());
  // Nothing resumes: a step ends and starts nothing, and goals are refused until OK.
  const auto step = g.step(kDt, at(kStart, kDt), false);
  EXPECT_TRUE(step.ended.empty());
  EXPECT_FALSE(step.started);
  ended.clear();
  EXPECT_EQ(g.hardwareStatus(HardwareGate::kOk, "", ended, notices), HardwareGate::Change::FaultEnded);
  EXPECT_TRUE(ended.empty());
  EXPECT_TRUE(g.submit(3, kGoal, "a", kDt, at(kStart, kDt)).accepted);
  // A level outside 0..3 changes nothing.
  EXPECT_EQ(g.hardwareStatus(7, "", ended, notices), HardwareGate::Change::Refused);
  EXPECT_TRUE(g.pending());
}

TEST(GoalLifecycle, StartGoalRunsOnceThePoseIsFreshAndIsCheckedAgain) {
  GoalLifecycle g = makeLifecycle();
  g.setStartGoal(kGoal);
  auto step = g.step(0.0, MeasuredPose{}, false);
  EXPECT_FALSE(step.started);
  step = g.step(kDt, at(kStart, kDt), false);
  ASSERT_TRUE(step.started);
  ASSERT_FALSE(step.notices.empty());
  EXPECT_EQ(step.notices[0].text, "goal (0.400, 2.000, 0.0 deg) from parameters");
  EXPECT_EQ(g.activeId(), kNoClient);  // nobody waits on it
  EXPECT_EQ(g.counters().accepted, 1u);

  // A footprint that came after the parameters were read can refuse it.
  GoalLifecycle h = makeLifecycle();
  h.setStartGoal(kGoal);
  ASSERT_TRUE(h.area().setFootprint({{-0.5, 1.0}, {0.0, 1.0}, {0.0, 1.5}, {-0.5, 1.5}}).empty());
  step = h.step(0.0, at(kStart, 0.0), false);
  EXPECT_FALSE(step.started);
  ASSERT_EQ(step.notices.size(), 1u);
  EXPECT_EQ(step.notices[0].level, GoalNotice::Level::Error);
  EXPECT_TRUE(contains(step.notices[0].text, "goal from parameters refused"));
  EXPECT_EQ(h.counters().refused, 1u);
  EXPECT_FALSE(h.step(kDt, at(kStart, kDt), false).started);  // not retried
}

TEST(GoalLifecycle, StopEndsThePendingAndTheRunningGoal) {
  GoalLifecycle g = makeLifecycle();
  bool was_busy = true;
  EXPECT_TRUE(g.stop("stopped", was_busy).empty());
  EXPECT_FALSE(was_busy);
  ASSERT_TRUE(g.submit(1, kGoal, "a", 0.0, at(kStart, 0.0)).accepted);
  g.step(0.0, at(kStart, 0.0), false);
  ASSERT_TRUE(g.submit(2, kGoal, "b", 0.0, at(kStart, 0.0)).accepted);
  const auto ended = g.stop("stopped", was_busy);
  EXPECT_TRUE(was_busy);
  ASSERT_EQ(ended.size(), 2u);
  EXPECT_EQ(ended[0].id, 2u);
  EXPECT_EQ(ended[1].id, 1u);
  EXPECT_EQ(ended[1].status, GoalStatus::Aborted);
  EXPECT_EQ(g.lastOutcome(), "stopped by service");
  EXPECT_FALSE(g.follower().busy());
  EXPECT_FALSE(g.step(kDt, at(kStart, kDt), false).started);
}

// ---- paths ----

TEST(GoalLifecycle, APathWithAWaypointOutsideTheAreaIsRefusedNamingIt) {
  GoalLifecycle g = makeLifecycle();
  PathGoal path;
  path.waypoints = {{{0.0, 1.5, 0.0}, 0.0}, {{0.9, 1.5, 0.0}, 0.0}, {{0.0, 2.0, 0.0}, 0.0}};
  const auto s = g.submit(4, path, "follow_path", 0.0, at(kStart, 0.0));
  EXPECT_FALSE(s.accepted);
  EXPECT_TRUE(contains(s.reason, "waypoint 1")) << s.reason;
  EXPECT_EQ(g.counters().refused, 1u);
  EXPECT_FALSE(g.pending());
}

TEST(GoalLifecycle, ATimedPathOverTheLimitsIsRefusedAtSubmission) {
  GoalLifecycle g = makeLifecycle();
  PathGoal path = singleGoal(kGoal);  // 0.89 m
  path.timed = true;
  path.waypoints[0].time = 1.0;
  const auto s = g.submit(5, path, "follow_path", 0.0, at(kStart, 0.0));
  EXPECT_FALSE(s.accepted);
  EXPECT_TRUE(contains(s.reason, "segment 0")) << s.reason;
}

TEST(GoalLifecycle, ATimedPathStartsAtItsStartTimeAndKeepsItsTiming) {
  GoalLifecycle g = makeLifecycle();
  PathGoal path = singleGoal(kGoal);
  path.timed = true;
  path.waypoints[0].time = 4.0;
  path.start_time = 2.01;  // between two steps
  ASSERT_TRUE(g.submit(6, path, "follow_path", 1.0, at(kStart, 1.0)).accepted);
  double t = 1.0;
  for (; t < 2.0; t += kDt) {
    const auto step = g.step(t, at(kStart, t), false);
    ASSERT_FALSE(step.started) << "started early at " << t;
    EXPECT_FALSE(step.output.active);
  }
  GoalLifecycle::Step step;
  for (; !step.started && t < 2.1; t += kDt) step = g.step(t, at(kStart, t), false);
  ASSERT_TRUE(step.started);
  EXPECT_GE(t - kDt, 2.01);
  EXPECT_DOUBLE_EQ(g.follower().trajectoryStart(), 2.01);  // the timing, not the step's
  EXPECT_NEAR(g.follower().trajectory().duration(), 4.0, 1e-9);
}

TEST(GoalLifecycle, TheOutcomeCarriesThePathsResult) {
  GoalLifecycle g = makeLifecycle();
  const Pose2D goal{0.0, 1.2005, 0.001};
  ASSERT_TRUE(g.submit(8, goal, "follow_path", 0.0, at(kStart, 0.0)).accepted);
  GoalLifecycle::Step step;
  double t = 0.0;
  for (; t < 2.0 && step.ended.empty(); t += kDt) step = g.step(t, at(kStart, t), false);
  ASSERT_EQ(step.ended.size(), 1u);
  const GoalOutcome& o = step.ended[0];
  EXPECT_EQ(o.status, GoalStatus::Succeeded);
  ASSERT_TRUE(o.result.final_pose);
  EXPECT_NEAR(o.result.final_position_error, 0.0005, 1e-12);
  EXPECT_NEAR(o.result.final_yaw_error, 0.001, 1e-12);
  // To the arrival, not to the success that settle_time later confirms it.
  EXPECT_NEAR(o.result.duration, t - kDt - g.config().settle_time, kDt + 1e-9);
  EXPECT_GT(o.result.max_error, 0.0);  // the reference moves the half millimetre; the pose does not
  EXPECT_LE(o.result.rms_error, o.result.max_error);
}

TEST(GoalLifecycle, ANewerPathPreemptingAMovingOneStartsOnceTheBaseHasBraked) {
  GoalLifecycle g = makeLifecycle();
  ASSERT_TRUE(g.submit(1, kGoal, "follow_path", 0.0, at(kStart, 0.0)).accepted);
  double t = 0.0;
  // Cruising after 1.2 s, the robot on its reference.
  for (; t < 1.2; t += kDt) g.step(t, at(g.follower().busy() ? g.follower().trajectory().at(t).pose : kStart, t), false);
  const Pose2D here = g.follower().trajectory().at(t).pose;
  const auto v = g.follower().trajectory().at(t).velocity;
  ASSERT_GT(std::hypot(v.vx, v.vy), 0.3);
  ASSERT_TRUE(g.submit(2, {0.0, 2.0, 0.0}, "follow_path", t, at(here, t)).accepted);
  auto step = g.step(t, at(here, t), false);
  ASSERT_EQ(step.ended.size(), 1u);
  EXPECT_EQ(step.ended[0].id, 1u);
  EXPECT_EQ(step.ended[0].status, GoalStatus::Preempted);
  EXPECT_FALSE(step.started);
  // Zero commands for the trajectory's braking time from its 0.36 m/s (1.0 m/s²), then the start.
  const double brake = std::max(std::abs(v.vx), std::abs(v.vy)) / g.config().limits.linear.max_deceleration;
  const double t_preempt = t;
  EXPECT_TRUE(step.output.active);
  for (t += kDt; !step.started && t < t_preempt + 2.0; t += kDt) {
    step = g.step(t, at(here, t), false);
    if (!step.started) {
      EXPECT_TRUE(step.output.active);
      EXPECT_EQ(step.output.body.vx, 0.0);
      EXPECT_EQ(step.output.body.vy, 0.0);
    }
  }
  ASSERT_TRUE(step.started);
  EXPECT_NEAR(t - kDt - t_preempt, brake, kDt + 1e-9);
  EXPECT_EQ(g.activeId(), 2u);
}

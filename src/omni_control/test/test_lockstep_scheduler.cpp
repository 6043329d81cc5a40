#include <stdexcept>

#include <gtest/gtest.h>

#include "omni_control/lockstep_scheduler.hpp"

using omni_control::LockstepConfig;
using omni_control::LockstepDecision;
using omni_control::LockstepInput;
using omni_control::LockstepScheduler;
using omni_control::MeasuredPose;
using omni_control::Pose2D;
using Action = LockstepDecision::Action;
using Note = LockstepDecision::Note;

namespace {

constexpr double kEps = 1e-9;

MeasuredPose poseAt(double stamp) { return MeasuredPose{Pose2D{stamp, 0.0, 0.0}, stamp}; }

// The follower's rule, with a pose timeout of 0.2 s; `alive` false: every pose is stale.
struct Fresh {
  bool alive = true;
  LockstepScheduler::Freshness rule() {
    return [this](double now, const MeasuredPose& p) { return alive && p.pose && now - p.stamp <= 0.2; };
  }
};

LockstepInput at(double clock, double wall, double since_sync = 0.0) {
  LockstepInput in;
  in.clock = clock;
  in.wall = wall;
  in.clock_step = 0.002;
  in.since_sync = since_sync;
  return in;
}

LockstepConfig withCamera() {
  LockstepConfig c;
  c.camera = true;
  return c;
}

}  // namespace

TEST(LockstepScheduler, StepsAtTheRateEachOnThePoseOfItsTime) {
  Fresh fresh;
  LockstepScheduler s(LockstepConfig{}, fresh.rule());
  EXPECT_NEAR(s.start(0.0, 0.0), 0.02, kEps);
  s.addPose(poseAt(0.0));
  s.addPose(poseAt(0.02));
  // The older pose is taken on the way; the step runs on the pose of its own time.
  LockstepDecision d = s.decide(at(0.02, 0.0));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.time, 0.02, kEps);
  EXPECT_NEAR(d.until, 0.04, kEps);
  ASSERT_TRUE(d.pose);
  EXPECT_NEAR(d.pose->stamp, 0.02, kEps);
  // At 0.04 with the source alive and its pose of 0.04 due: the step waits for it.
  EXPECT_EQ(s.decide(at(0.03, 0.001)).action, Action::Wait);
  d = s.decide(at(0.04, 0.002));
  EXPECT_EQ(d.action, Action::Wait);
  EXPECT_FALSE(d.pose);
  EXPECT_FALSE(d.resend);
  s.addPose(poseAt(0.04));
  EXPECT_NEAR(s.posePeriod(), 0.02, kEps);
  d = s.decide(at(0.04, 0.003));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.time, 0.04, kEps);
  EXPECT_NEAR(d.pose->stamp, 0.04, kEps);
  // A pose of the step's time is enough, before the clock shows it.
  s.addPose(poseAt(0.06));
  d = s.decide(at(0.059, 0.004));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.time, 0.06, kEps);
  EXPECT_EQ(s.pendingPoses(), 0u);
}

TEST(LockstepScheduler, GoesOnWithoutAPoseWhenNoneIsDueOrItIsLate) {
  Fresh fresh;
  {
    // No pose source: a step at its time goes on, with no pose.
    LockstepScheduler s(LockstepConfig{}, fresh.rule());
    s.start(0.0, 0.0);
    EXPECT_EQ(s.decide(at(0.019, 0.0)).action, Action::Wait);
    const LockstepDecision d = s.decide(at(0.02, 0.0));
    ASSERT_EQ(d.action, Action::Step);
    EXPECT_FALSE(d.pose);
  }
  {
    // A 10 Hz source: its next pose is not due by 0.22.
    LockstepScheduler s(LockstepConfig{}, fresh.rule());
    s.addPose(poseAt(0.1));
    s.addPose(poseAt(0.2));
    EXPECT_NEAR(s.start(0.2, 0.0), 0.22, kEps);
    // Both poses are older than the step: taken while it waits for its time.
    LockstepDecision d = s.decide(at(0.21, 0.0));
    EXPECT_EQ(d.action, Action::Wait);
    ASSERT_TRUE(d.pose);
    EXPECT_NEAR(d.pose->stamp, 0.2, kEps);
    d = s.decide(at(0.22, 0.0));
    ASSERT_EQ(d.action, Action::Step);
    EXPECT_FALSE(d.pose);  // nothing new
    EXPECT_NEAR(s.pose().stamp, 0.2, kEps);
  }
  {
    // A 50 Hz source whose pose of 0.04 is late: after late_pose of wall time, on without it.
    LockstepScheduler s(LockstepConfig{}, fresh.rule());
    s.start(0.0, 0.0);
    s.addPose(poseAt(0.0));
    s.addPose(poseAt(0.02));
    ASSERT_EQ(s.decide(at(0.02, 0.0)).action, Action::Step);
    EXPECT_EQ(s.decide(at(0.04, 0.1, 0.19)).action, Action::Wait);
    const LockstepDecision d = s.decide(at(0.04, 0.3, 0.21));
    ASSERT_EQ(d.action, Action::Step);
    EXPECT_NEAR(d.time, 0.04, kEps);
  }
}

TEST(LockstepScheduler, ACameraFrameBeforeTheNextStepGetsAStepOfItsOwn) {
  Fresh fresh;
  LockstepScheduler s(withCamera(), fresh.rule());
  s.addCameraSync(0.01);
  EXPECT_NEAR(s.start(0.0, 0.0), 0.01, kEps);
  // Held at the frame until the camera moves on and the frame's fix is in.
  EXPECT_EQ(s.decide(at(0.01, 0.0)).action, Action::Wait);
  s.addCameraSync(0.043);
  EXPECT_EQ(s.decide(at(0.01, 0.01)).action, Action::Wait);
  s.addPose(poseAt(0.01));
  LockstepDecision d = s.decide(at(0.01, 0.02));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.time, 0.01, kEps);
  ASSERT_TRUE(d.pose);
  EXPECT_NEAR(d.pose->stamp, 0.01, kEps);
  EXPECT_NEAR(d.until, 0.02, kEps);  // the next frame, 0.043, is after the next step
  s.addPose(poseAt(0.02));
  d = s.decide(at(0.02, 0.03));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.until, 0.04, kEps);
  s.addPose(poseAt(0.04));
  d = s.decide(at(0.04, 0.04));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.until, 0.043, kEps);
  EXPECT_NEAR(s.target(), 0.043, kEps);
}

TEST(LockstepScheduler, AFrameSyncedPastBeforeTheStepChoseStillGetsItsStep) {
  Fresh fresh;
  LockstepScheduler s(withCamera(), fresh.rule());
  s.addPose(poseAt(0.0));
  s.addCameraSync(0.03);
  EXPECT_NEAR(s.start(0.0, 0.0), 0.02, kEps);
  // The frame of 0.03 is published, and the camera syncs on to 0.063, before the step at 0.02.
  s.addCameraSync(0.063);
  s.addPose(poseAt(0.02));
  const LockstepDecision d = s.decide(at(0.02, 0.0));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.until, 0.03, kEps);
}

TEST(LockstepScheduler, AFrameWithNoFixIsASyncAloneAndFramesStopGettingStepsAfterMaxMissed) {
  Fresh fresh;
  LockstepConfig c = withCamera();
  c.max_missed = 3;
  c.first_fix_grace = c.fix_grace;
  LockstepScheduler s(c, fresh.rule());
  // The tracker sees no robot: no pose comes. Frames every 4 ms, four before the step at 0.02.
  double wall = 0.0, frame = 0.004;
  s.addCameraSync(frame);
  EXPECT_NEAR(s.start(0.0, wall), frame, kEps);
  for (int missed = 1; missed <= 3; ++missed) {
    ASSERT_NEAR(s.target(), frame, kEps) << missed;
    s.addCameraSync(frame + 0.004);  // the camera moved on: no fix came
    EXPECT_EQ(s.decide(at(frame, wall += 0.01)).action, Action::Wait);  // within fix_grace
    const LockstepDecision d = s.decide(at(frame, wall += 0.06));
    ASSERT_EQ(d.action, Action::Sync) << missed;  // no step: nothing to act on
    EXPECT_NEAR(d.time, frame, kEps);
    frame += 0.004;
  }
  // The fourth frame, at 0.016, gets no step of its own: the next target is the step at 0.02.
  EXPECT_NEAR(s.target(), 0.02, kEps);
  s.addCameraSync(0.024);
  LockstepDecision d = s.decide(at(0.02, wall += 0.01));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_FALSE(d.pose);
  EXPECT_NEAR(d.until, 0.04, kEps);  // nor does the frame at 0.024
  // A fresh pose again: frames get their steps again.
  s.addCameraSync(0.044);
  s.addPose(poseAt(0.04));
  d = s.decide(at(0.04, wall += 0.01));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.until, 0.044, kEps);
  s.addCameraSync(0.048);
  s.addPose(poseAt(0.044));
  d = s.decide(at(0.044, wall += 0.001));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_NEAR(d.time, 0.044, kEps);
  EXPECT_NEAR(d.until, 0.048, kEps);
}

TEST(LockstepScheduler, ACameraThatStopsAtItsFrameIsSteppedWithoutAfterItsSilence) {
  Fresh fresh;
  LockstepScheduler s(withCamera(), fresh.rule());
  s.addCameraSync(0.01);
  s.start(0.0, 0.0);
  // Before its first frame the bound is first_fix_grace (0.5 s).
  EXPECT_EQ(s.decide(at(0.0095, 0.0)).action, Action::Wait);
  EXPECT_EQ(s.decide(at(0.0095, 0.4)).action, Action::Wait);
  LockstepDecision d = s.decide(at(0.0095, 0.51));
  EXPECT_EQ(d.note, Note::CameraStuck);
  ASSERT_EQ(d.action, Action::Sync);
  EXPECT_NEAR(d.until, 0.02, kEps);
  // From now on the steps do not wait for the camera.
  d = s.decide(at(0.02, 0.52));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_EQ(d.note, Note::None);
}

TEST(LockstepScheduler, WaitsForTheCamerasFirstSyncAWhileThenGoesWithout) {
  Fresh fresh;
  LockstepScheduler s(withCamera(), fresh.rule());
  EXPECT_NEAR(s.start(0.0, 0.0), 0.02, kEps);
  EXPECT_EQ(s.decide(at(0.02, 0.1)).action, Action::Wait);
  LockstepDecision d = s.decide(at(0.02, 0.21));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_EQ(d.note, Note::CameraSilentYet);
  // When it does come, it counts at once.
  LockstepScheduler t(withCamera(), fresh.rule());
  t.start(0.0, 0.0);
  EXPECT_EQ(t.decide(at(0.02, 0.1)).action, Action::Wait);
  t.addCameraSync(0.05);
  d = t.decide(at(0.02, 0.11));
  ASSERT_EQ(d.action, Action::Step);
  EXPECT_EQ(d.note, Note::None);
  EXPECT_NEAR(d.until, 0.04, kEps);
}

TEST(LockstepScheduler, JoinsAgainWhenTheClockGoesBack) {
  Fresh fresh;
  LockstepScheduler s(withCamera(), fresh.rule());
  s.addCameraSync(0.5);
  s.start(0.0, 0.0);
  for (double t = 0.02; t < 0.1; t += 0.02) ASSERT_EQ(s.decide(at(t, 0.0)).action, Action::Step);
  s.addPose(poseAt(0.08));
  const LockstepDecision d = s.decide(at(0.004, 0.0));
  EXPECT_EQ(d.note, Note::ClockWentBack);
  EXPECT_NEAR(d.clock_was, 0.08, kEps);
  ASSERT_EQ(d.action, Action::Sync);
  EXPECT_NEAR(d.until, 0.02, kEps);
  EXPECT_EQ(s.pendingPoses(), 0u);
  EXPECT_LT(s.cameraUntil(), 0.0);  // the old run's syncs are gone
}

TEST(LockstepScheduler, AskedToResendASyncNotAnswered) {
  Fresh fresh;
  LockstepScheduler s(LockstepConfig{}, fresh.rule());
  s.start(0.0, 0.0);
  EXPECT_FALSE(s.decide(at(0.01, 0.0, 0.05)).resend);
  EXPECT_TRUE(s.decide(at(0.01, 0.0, 0.15)).resend);
}

TEST(LockstepScheduler, APoseOlderThanTheLastStartsTheHistoryAfresh) {
  Fresh fresh;
  LockstepScheduler s(LockstepConfig{}, fresh.rule());
  s.addPose(poseAt(1.0));
  s.addPose(poseAt(1.02));
  EXPECT_NEAR(s.posePeriod(), 0.02, kEps);
  s.addPose(poseAt(0.0));
  EXPECT_EQ(s.pendingPoses(), 1u);
  EXPECT_EQ(s.posePeriod(), 0.0);
}

TEST(LockstepScheduler, RefusesABadRate) {
  Fresh fresh;
  LockstepConfig c;
  c.rate = 0.0;
  EXPECT_THROW({ LockstepScheduler s(c, fresh.rule()); }, std::invalid_argument);
  EXPECT_THROW({ LockstepScheduler s(LockstepConfig{}, nullptr); }, std::invalid_argument);
}

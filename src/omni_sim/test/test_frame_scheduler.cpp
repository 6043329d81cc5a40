#include <gtest/gtest.h>

#include <stdexcept>

#include "omni_sim/frame_scheduler.hpp"

namespace {

using omni_sim::FrameScheduler;
using Action = FrameScheduler::Action;

FrameScheduler::Config config(double fps = 10.0, double latency = 0.0, double offset = 0.0) {
  FrameScheduler::Config c;
  c.fps = fps;
  c.latency = latency;
  c.clock_offset = offset;
  return c;
}

// The camera's view when the simulation is at `now` with ground truth up to `truth`.
FrameScheduler::Inputs at(double now, double truth, double wall = 0.0) {
  FrameScheduler::Inputs in;
  in.sim_now = now;
  in.clock = now;
  in.have_truth = truth >= 0.0;
  in.newest_truth = truth;
  in.truth_step = 0.01;
  in.wall_now = wall;
  return in;
}

TEST(FrameScheduler, WaitsForTimeThenStartsAtTheFrameAfterIt) {
  FrameScheduler s(config());
  FrameScheduler::Inputs none;
  EXPECT_EQ(s.next(none).action, Action::Wait);
  const auto d = s.next(at(0.25, 0.25));
  EXPECT_EQ(d.action, Action::Start);
  EXPECT_EQ(d.frame, 3u);  // 0.3 s is the first frame time after 0.25 s
  EXPECT_TRUE(d.sync);
  EXPECT_DOUBLE_EQ(d.sync_until, 0.3);
}

TEST(FrameScheduler, CapturesOnceTheTruthOfTheFrameTimeIsInThenPublishesAfterTheLatency) {
  FrameScheduler s(config(10.0, 0.05));
  ASSERT_EQ(s.next(at(0.0, 0.0)).action, Action::Start);  // frame 1 at 0.1 s
  auto d = s.next(at(0.09, 0.09));
  EXPECT_EQ(d.action, Action::Wait);
  EXPECT_NEAR(d.wake_at, 0.1, 1e-5);
  d = s.next(at(0.1, 0.1));
  EXPECT_EQ(d.action, Action::Capture);
  EXPECT_EQ(d.frame, 1u);
  EXPECT_EQ(s.pending(), 1u);
  d = s.next(at(0.12, 0.12));
  EXPECT_EQ(d.action, Action::Wait);
  EXPECT_NEAR(d.wake_at, 0.15, 1e-5);  // its publication comes before the next capture
  d = s.next(at(0.15, 0.15));
  EXPECT_EQ(d.action, Action::Publish);
  EXPECT_EQ(d.frame, 1u);
  EXPECT_TRUE(d.sync);
  EXPECT_DOUBLE_EQ(d.sync_until, 0.25);  // frame 2's publication
  EXPECT_EQ(s.pending(), 0u);
}

TEST(FrameScheduler, ALatencyAboveAFramePeriodKeepsSeveralFramesInFlightInOrder) {
  FrameScheduler s(config(10.0, 0.25));
  ASSERT_EQ(s.next(at(0.0, 0.0)).action, Action::Start);
  EXPECT_EQ(s.next(at(0.1, 0.1)).frame, 1u);
  EXPECT_EQ(s.next(at(0.2, 0.2)).frame, 2u);
  EXPECT_EQ(s.next(at(0.3, 0.3)).frame, 3u);
  EXPECT_EQ(s.pending(), 3u);
  const auto d = s.next(at(0.35, 0.35));
  EXPECT_EQ(d.action, Action::Publish);
  EXPECT_EQ(d.frame, 1u);
  EXPECT_DOUBLE_EQ(d.sync_until, 0.45);  // frame 2, still in flight
}

TEST(FrameScheduler, PastTheFrameTimeWithoutItsTruthItWaitsForASampleThatIsDue) {
  FrameScheduler s(config());
  ASSERT_EQ(s.next(at(0.0, 0.0)).action, Action::Start);
  // The clock is at 0.1 s but the newest sample is of 0.08 s, and one is due at 0.09 s.
  EXPECT_EQ(s.next(at(0.1, 0.08, 5.0)).action, Action::Wait);
  // None is due after 0.095 s + 0.01 s: take the newest.
  EXPECT_EQ(s.next(at(0.1, 0.095, 5.01)).action, Action::Capture);
}

TEST(FrameScheduler, ASampleThatNeverComesIsGivenUpAfterTheGracePeriod) {
  FrameScheduler s(config());
  ASSERT_EQ(s.next(at(0.0, 0.0)).action, Action::Start);
  EXPECT_EQ(s.next(at(0.1, 0.05, 10.0)).action, Action::Wait);
  EXPECT_EQ(s.next(at(0.1, 0.05, 10.19)).action, Action::Wait);
  EXPECT_EQ(s.next(at(0.1, 0.05, 10.21)).action, Action::Capture);
}

TEST(FrameScheduler, WithNoGroundTruthAtAllFramesAreSkippedAndTheSimulatorToldToGoOn) {
  FrameScheduler s(config());
  ASSERT_EQ(s.next(at(0.0, -1.0)).action, Action::Start);
  auto d = s.next(at(0.1, -1.0, 0.0));
  EXPECT_EQ(d.action, Action::Wait);
  d = s.next(at(0.1, -1.0, 0.3));
  EXPECT_EQ(d.action, Action::Skip);
  EXPECT_EQ(d.frame, 1u);
  EXPECT_TRUE(d.sync);
  EXPECT_DOUBLE_EQ(d.sync_until, 0.2);
}

TEST(FrameScheduler, ACameraClockBehindStartsAtTheFirstFrameWithAPositiveStamp) {
  FrameScheduler s(config(10.0, 0.0, -0.35));
  const auto d = s.next(at(0.0, 0.0));
  EXPECT_EQ(d.frame, 4u);
  EXPECT_GT(s.stampOf(d.frame), 0.0);
  FrameScheduler ahead(config(10.0, 0.0, 0.02));
  EXPECT_NEAR(ahead.stampOf(3), 0.32, 1e-12);
}

TEST(FrameScheduler, RestartDropsWhatIsPendingAndStartsAgainFromTheNewTime) {
  FrameScheduler s(config(10.0, 0.5));
  ASSERT_EQ(s.next(at(1.0, 1.0)).action, Action::Start);
  ASSERT_EQ(s.next(at(1.1, 1.1)).action, Action::Capture);
  s.restart();
  EXPECT_EQ(s.pending(), 0u);
  EXPECT_FALSE(s.started());
  const auto d = s.next(at(0.05, 0.05));
  EXPECT_EQ(d.action, Action::Start);
  EXPECT_EQ(d.frame, 1u);
}

TEST(FrameScheduler, RefusesAConfigurationThatCannotSchedule) {
  EXPECT_THROW(FrameScheduler(config(0.0)), std::invalid_argument);
  EXPECT_THROW(FrameScheduler(config(10.0, -0.1)), std::invalid_argument);
  FrameScheduler::Config c = config();
  c.grace = -1.0;
  EXPECT_THROW(FrameScheduler{c}, std::invalid_argument);
}

}  // namespace

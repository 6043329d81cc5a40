// The single-wheel test's state machine: bounds and refusals, a healthy wheel, a wheel that
// does not move, a runaway, an abort, the timeout, and which drives are on.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/wheel_test.hpp"

using namespace omni_control;
using Outcome = WheelTestResult::Outcome;

namespace {
constexpr double kDt = 0.002;

// Runs a test to its end on an ideal wheel that turns at `gain` times its command.
WheelTestResult run(WheelTest& test, double gain, double seconds = 20.0, bool runaway_at_start = false) {
  std::vector<double> pos(4, 0.0), vel(4, 0.0);
  double t = 0.0;
  const unsigned before = test.finished();
  for (; t < seconds && test.finished() == before; t += kDt) {
    const auto cmd = test.update(t, pos, vel, runaway_at_start && t > 0.01);
    for (std::size_t i = 0; i < 4; ++i) {
      vel[i] = gain * cmd[i];
      pos[i] += vel[i] * kDt;
    }
  }
  return test.result();
}
}  // namespace

TEST(WheelTest, RefusesOutOfBoundsAndBusy) {
  WheelTest test(4, WheelTestLimits{});
  const std::vector<double> pos(4, 0.0);
  WheelTestRequest r;
  EXPECT_NE(test.start(r, 0.0, true, false, pos).find("cmd_vel"), std::string::npos);
  EXPECT_NE(test.start(r, 0.0, false, true, pos).find("goal"), std::string::npos);
  r.speed = 1.5;
  EXPECT_NE(test.start(r, 0.0, false, false, pos).find("speed"), std::string::npos);
  r = WheelTestRequest{};
  r.angle = 4.0;  // more than half a turn
  EXPECT_NE(test.start(r, 0.0, false, false, pos).find("angle"), std::string::npos);
  r = WheelTestRequest{};
  r.timeout = 100.0;
  EXPECT_NE(test.start(r, 0.0, false, false, pos).find("timeout"), std::string::npos);
  r = WheelTestRequest{};
  r.wheel = 4;
  EXPECT_NE(test.start(r, 0.0, false, false, pos).find("no wheel"), std::string::npos);
  r = WheelTestRequest{};
  EXPECT_EQ(test.start(r, 0.0, false, false, pos), "");
  EXPECT_NE(test.start(r, 0.0, false, false, pos).find("running"), std::string::npos);
  WheelTestLimits bad;
  bad.max_speed = -1.0;
  EXPECT_THROW(WheelTest(4, bad), std::invalid_argument);
}

TEST(WheelTest, AHealthyWheelTurnsTheAngleAtTheSpeedThenStops) {
  WheelTest test(4, WheelTestLimits{});
  WheelTestRequest r;
  r.wheel = 2;
  r.speed = 1.0;
  r.angle = -3.0;
  ASSERT_EQ(test.start(r, 0.0, false, false, std::vector<double>(4, 0.0)), "");
  const auto res = run(test, 1.0);
  EXPECT_EQ(res.outcome, Outcome::Ok) << res.message;
  EXPECT_NEAR(res.turned, -3.0, 2 * kDt);  // stops within a cycle of the angle
  EXPECT_NEAR(res.peak_speed, 1.0, 1e-12);
  EXPECT_NEAR(res.duration, 3.0 + 0.3 + 0.05, 3 * kDt);  // turning, settling, then released
  EXPECT_FALSE(test.running());
}

TEST(WheelTest, AWheelThatDoesNotMoveTimesOut) {
  WheelTest test(4, WheelTestLimits{});
  WheelTestRequest r;
  r.timeout = 2.0;
  ASSERT_EQ(test.start(r, 0.0, false, false, std::vector<double>(4, 0.0)), "");
  const auto res = run(test, 0.0);
  EXPECT_EQ(res.outcome, Outcome::NotMoving) << res.message;
  EXPECT_NEAR(res.duration, 2.0 + 0.3 + 0.05, 3 * kDt);
  // One turning at a third of its command is short of the angle.
  ASSERT_EQ(test.start(r, 0.0, false, false, std::vector<double>(4, 0.0)), "");
  EXPECT_EQ(run(test, 1.0 / 3.0).outcome, Outcome::Slow);
}

TEST(WheelTest, ARunawayEndsTheTestAtOnceAndAnAbortToo) {
  WheelTest test(4, WheelTestLimits{});
  WheelTestRequest r;
  ASSERT_EQ(test.start(r, 0.0, false, false, std::vector<double>(4, 0.0)), "");
  const auto res = run(test, 1.0, 20.0, true);
  EXPECT_EQ(res.outcome, Outcome::Runaway);
  EXPECT_LT(res.duration, 0.02);
  EXPECT_EQ(std::string(toString(res.outcome)), "runaway");
  ASSERT_EQ(test.start(r, 1.0, false, false, std::vector<double>(4, 0.0)), "");
  test.abort(1.5, "a cmd_vel arrived");
  EXPECT_EQ(test.result().outcome, Outcome::Aborted);
  EXPECT_EQ(test.result().message, "a cmd_vel arrived");
  EXPECT_EQ(test.finished(), 2u);
  // Commands outside a test are zero.
  for (double c : test.update(2.0, std::vector<double>(4, 0.0), std::vector<double>(4, 0.0), false)) EXPECT_EQ(c, 0.0);
}

TEST(WheelTest, OnlyTheTestedDriveIsOnAndItIsCutBeforeTheResult) {
  WheelTestLimits limits;
  WheelTest test(4, limits);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(test.driveEnabled(i));  // no test: normal driving
  WheelTestRequest r;
  r.wheel = 1;
  r.timeout = 1.0;
  ASSERT_EQ(test.start(r, 0.0, false, false, std::vector<double>(4, 0.0)), "");
  // A blocked wheel: it never turns, so its driver's integral holds a push at the end.
  const std::vector<double> still(4, 0.0);
  double t = 0.0;
  double cut_from = -1.0, cut_until = -1.0;
  for (; test.running() && t < 5.0; t += kDt) {
    test.update(t, still, still, false);
    if (!test.running()) break;
    for (std::size_t i : {0u, 2u, 3u}) EXPECT_FALSE(test.driveEnabled(i)) << "wheel " << i << " at " << t;
    if (!test.driveEnabled(1)) {
      if (cut_from < 0.0) cut_from = t;
      cut_until = t;
    } else {
      EXPECT_LT(cut_from, 0.0) << "the tested drive came back on before the result, at " << t;
    }
  }
  EXPECT_EQ(test.result().outcome, Outcome::NotMoving);
  // Cut after the timeout and the settling, for the release time, up to the result.
  EXPECT_NEAR(cut_from, 1.0 + limits.settle, 2 * kDt);
  EXPECT_NEAR(cut_until + kDt, 1.0 + limits.settle + limits.release, 2 * kDt);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(test.driveEnabled(i));  // every drive back on
  WheelTestLimits bad;
  bad.release = 0.0;
  EXPECT_THROW(WheelTest(4, bad), std::invalid_argument);
}

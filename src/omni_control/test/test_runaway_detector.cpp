// The runaway detector on synthetic wheel speeds: runaways against a command and from a
// held wheel are found within a few cycles; a healthy step, a reversal's lag, a stop's
// deceleration and a push are not runaways.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_control/runaway_detector.hpp"

using omni_control::RunawayDetector;
using omni_control::RunawayParams;

namespace {
constexpr double kDt = 0.002;  // the control loop's 500 Hz

// Cycles until the detector trips on wheel 1 (the others held at zero), -1 if it never does.
template <class Speed, class Command>
int cyclesToTrip(Speed speed, Command command, int max_cycles = 500) {
  RunawayDetector d(4, RunawayParams{});
  for (int k = 0; k < max_cycles; ++k) {
    const double t = k * kDt;
    if (d.update({0.0, command(t), 0.0, 0.0}, {0.0, speed(t), 0.0, 0.0})) {
      EXPECT_EQ(d.wheel(), 1u);
      return k;
    }
  }
  return -1;
}
}  // namespace

TEST(RunawayDetector, ParametersAreValidated) {
  RunawayParams p;
  p.cycles = 0;
  EXPECT_NE(validate(p).find("runaway/cycles"), std::string::npos);
  p = RunawayParams{};
  p.against_speed = -1.0;
  EXPECT_NE(validate(p).find("runaway/against_speed"), std::string::npos);
  EXPECT_THROW(RunawayDetector(4, p), std::invalid_argument);
  RunawayDetector d(4, RunawayParams{});
  EXPECT_THROW(d.update({0, 0, 0}, {0, 0, 0, 0}), std::invalid_argument);
}

TEST(RunawayDetector, AWheelRunningAgainstItsCommandIsFoundInAFewCycles) {
  // The bench-current runaway: 185 rad/s² against a 1 rad/s command, read 5 ms late.
  const int k = cyclesToTrip([](double t) { return t < 0.005 ? 0.0 : -185.0 * (t - 0.005); },
                             [](double) { return 1.0; });
  ASSERT_GE(k, 0);
  // Past 0.3 rad/s after 1.6 ms of motion, then two cycles getting worse.
  EXPECT_LE(k * kDt, 0.005 + 0.0016 + 3 * kDt + 1e-9);
}

TEST(RunawayDetector, AHeldWheelSpeedingUpOnItsOwnIsFound) {
  const int k = cyclesToTrip([](double t) { return 1e-3 * std::exp(t / 0.003); }, [](double) { return 0.0; });
  ASSERT_GE(k, 0);
  // Past 2 rad/s at 3 ms × ln(2000) = 23 ms, then two cycles.
  EXPECT_NEAR(k * kDt, 0.0228, 3 * kDt);
}

TEST(RunawayDetector, HealthyMotionIsNotARunaway) {
  // A step to 1 rad/s with a 20 % overshoot.
  EXPECT_EQ(cyclesToTrip([](double t) { return 1.0 - std::exp(-t / 0.01) * std::cos(t / 0.01); },
                         [](double) { return 1.0; }),
            -1);
  // A reversal from +8 to -8 rad/s with the command ramped at 40 rad/s² and the wheel 20 ms behind.
  auto ramp = [](double t) { return std::clamp(8.0 - 40.0 * t, -8.0, 8.0); };
  EXPECT_EQ(cyclesToTrip([&](double t) { return ramp(t - 0.02 > 0 ? t - 0.02 : 0.0); }, ramp), -1);
  // A halt from 12 rad/s: the command drops to zero, the wheel decelerates at 60 rad/s².
  EXPECT_EQ(cyclesToTrip([](double t) { return std::max(0.0, 12.0 - 60.0 * t); }, [](double) { return 0.0; }), -1);
  // A wheel slowing from 10 rad/s at 100 rad/s² behind a command falling at 400 rad/s² to 4:
  // ever further beyond its command, but by the command's doing.
  EXPECT_EQ(cyclesToTrip([](double t) { return -std::max(4.0, 10.0 - 100.0 * t); },
                         [](double t) { return -std::max(4.0, 10.0 - 400.0 * t); }),
            -1);
  // A held robot pushed: the wheel jumps to 4 rad/s in 2 ms, then stays (the push's speed).
  EXPECT_EQ(cyclesToTrip([](double t) { return std::min(4.0, 2000.0 * t); }, [](double) { return 0.0; }), -1);
}

TEST(RunawayDetector, LatchesTheFirstWheelUntilRearmedAndDistrustsNonFiniteSpeeds) {
  RunawayDetector d(4, RunawayParams{});
  EXPECT_FALSE(d.update({1, 1, 1, 1}, {1, 1, 1, 1}));
  EXPECT_TRUE(d.update({1, 1, 1, 1}, {1, 1, std::numeric_limits<double>::quiet_NaN(), 1}));
  EXPECT_TRUE(d.tripped());
  EXPECT_EQ(d.wheel(), 2u);
  EXPECT_FALSE(d.update({1, 1, 1, 1}, {1, 1, 1, 1}));  // found once, latched
  EXPECT_TRUE(d.tripped());
  d.rearm();
  EXPECT_FALSE(d.tripped());
  EXPECT_FALSE(d.update({1, 1, 1, 1}, {1, 1, 1, 1}));
  // The command and speed of the wheel found are kept for the report.
  // Past 0.3 rad/s against its command and worse for two cycles in a row.
  EXPECT_FALSE(d.update({0, 0, 0, 1.0}, {0, 0, 0, -0.2}));
  EXPECT_FALSE(d.update({0, 0, 0, 1.0}, {0, 0, 0, -0.5}));
  EXPECT_TRUE(d.update({0, 0, 0, 1.0}, {0, 0, 0, -0.6}));
  EXPECT_EQ(d.wheel(), 3u);
  EXPECT_DOUBLE_EQ(d.command(), 1.0);
  EXPECT_DOUBLE_EQ(d.speed(), -0.6);
}

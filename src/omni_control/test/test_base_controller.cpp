#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_control/base_controller.hpp"
#include "test_helpers.hpp"

using namespace omni_control;
using omni_control::test::paperWheels;

namespace {
constexpr double kDt = 0.002;  // 500 Hz

// Runs the controller from t0 to t1 and returns the limited twist at the end.
Twist2D runUntil(BaseController& c, double& t, double t_end) {
  while (t < t_end - 1e-9) {
    t += kDt;
    c.update(t, kDt);
  }
  return c.limitedTwist();
}
}  // namespace

TEST(BaseControllerConfig, ValidationNamesParameterValueAndRange) {
  BaseControllerConfig c;
  EXPECT_EQ(validate(c), "");
  c.linear.max_acceleration = -1.0;
  const std::string e = validate(c);
  EXPECT_NE(e.find("linear/max_acceleration"), std::string::npos) << e;
  EXPECT_NE(e.find("-1"), std::string::npos) << e;
  EXPECT_NE(e.find("> 0"), std::string::npos) << e;
  c = BaseControllerConfig{};
  c.cmd_timeout = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(c).find("cmd_vel_timeout"), std::string::npos);
  c = BaseControllerConfig{};
  c.sanity_factor = 0.5;
  EXPECT_NE(validate(c).find("sanity_factor"), std::string::npos);
  EXPECT_THROW(BaseController(OmniKinematics(paperWheels()), c), std::invalid_argument);
  // A stop gentler than a slow-down is refused, naming both parameters.
  c = BaseControllerConfig{};
  c.linear_stop_deceleration = 1.0;
  const std::string stop = validate(c);
  EXPECT_NE(stop.find("linear/stop_deceleration is 1"), std::string::npos) << stop;
  EXPECT_NE(stop.find(">= linear/max_deceleration (1.2)"), std::string::npos) << stop;
  c = BaseControllerConfig{};
  c.angular_stop_deceleration = std::numeric_limits<double>::infinity();
  EXPECT_NE(validate(c).find("angular/stop_deceleration"), std::string::npos);
  c.angular_stop_deceleration = c.angular.max_deceleration;  // equal is allowed
  EXPECT_EQ(validate(c), "");
}

TEST(BaseController, OverLimitIsClampedPerAxis) {
  BaseController c(OmniKinematics(paperWheels()), {});
  EXPECT_EQ(c.setCommand({1.0, -0.2, -3.0}, 0.0), CommandResult::Clamped);
  EXPECT_DOUBLE_EQ(c.target().vx, 0.4);
  EXPECT_DOUBLE_EQ(c.target().vy, -0.2);
  EXPECT_DOUBLE_EQ(c.target().wz, -1.5);
  EXPECT_EQ(c.clampedCount(), 1u);
}

TEST(BaseController, NonFiniteAndInsaneCommandsNeverReachTheWheels) {
  BaseController c(OmniKinematics(paperWheels()), {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  double t = 0.0;
  EXPECT_EQ(c.setCommand({nan, 0, 0}, t), CommandResult::RejectedNonFinite);
  EXPECT_EQ(c.setCommand({0, inf, 0}, t), CommandResult::RejectedNonFinite);
  EXPECT_EQ(c.setCommand({0, 0, -inf}, t), CommandResult::RejectedNonFinite);
  // 10 × 0.4 m/s is the sanity bound: 4.01 m/s is a bug, not a wish to go fast.
  EXPECT_EQ(c.setCommand({4.01, 0, 0}, t), CommandResult::RejectedOutOfBounds);
  EXPECT_EQ(c.setCommand({0, 0, 15.1}, t), CommandResult::RejectedOutOfBounds);
  EXPECT_EQ(c.refusedCount(), 5u);
  const Eigen::VectorXd wheels = c.update(t + kDt, kDt);
  EXPECT_TRUE(wheels.allFinite());
  EXPECT_EQ(wheels.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_FALSE(c.commandFresh(t));
  // A refused command leaves a good earlier one in force.
  EXPECT_EQ(c.setCommand({0.1, 0, 0}, t), CommandResult::Accepted);
  EXPECT_EQ(c.setCommand({nan, 0, 0}, t), CommandResult::RejectedNonFinite);
  EXPECT_DOUBLE_EQ(c.target().vx, 0.1);
}

TEST(BaseController, AccelerationAndSeparateDecelerationLimits) {
  BaseController c(OmniKinematics(paperWheels()), {});
  double t = 0.0;
  // A command stream (as at 500 Hz), so that the timeout never interferes.
  auto drive = [&](const Twist2D& cmd, double t_end) {
    while (t < t_end - 1e-9) {
      c.setCommand(cmd, t);
      t += kDt;
      c.update(t, kDt);
    }
    return c.limitedTwist();
  };
  // 0.8 m/s²: half speed after 0.25 s, full speed after 0.5 s.
  EXPECT_NEAR(drive({0.4, 0, 0}, 0.25).vx, 0.2, 1e-9);
  EXPECT_NEAR(drive({0.4, 0, 0}, 0.5).vx, 0.4, 1e-9);
  // 1.2 m/s²: 0.1 s after asking for 0.1 m/s, 0.12 m/s slower; at 0.1 m/s by 0.25 s.
  EXPECT_NEAR(drive({0.1, 0, 0}, 0.6).vx, 0.4 - 1.2 * 0.1, 1e-9);
  EXPECT_NEAR(drive({0.1, 0, 0}, 0.75).vx, 0.1, 1e-9);
  // Angular: 3 rad/s² up.
  EXPECT_NEAR(drive({0.1, 0, 1.5}, 0.85).wz, 0.3, 1e-9);
}

TEST(BaseController, ReversalDeceleratesThroughZeroThenAccelerates) {
  BaseController c(OmniKinematics(paperWheels()), {});
  double t = 0.0;
  for (int i = 0; i < 300; ++i) {
    c.setCommand({0, 0.4, 0}, t);
    t += kDt;
    c.update(t, kDt);
  }
  ASSERT_NEAR(c.limitedTwist().vy, 0.4, 1e-9);
  // 0.4 -> 0 at 1.2 m/s² (1/3 s), then 0 -> −0.4 at 0.8 m/s² (0.5 s).
  const double t0 = t;
  double zero_at = -1.0;
  while (t < t0 + 1.0) {
    c.setCommand({0, -0.4, 0}, t);
    t += kDt;
    c.update(t, kDt);
    if (zero_at < 0 && c.limitedTwist().vy <= 0.0) zero_at = t - t0;
  }
  EXPECT_NEAR(zero_at, 1.0 / 3.0, 2 * kDt);
  EXPECT_NEAR(c.limitedTwist().vy, -0.4, 1e-9);
}

TEST(BaseController, TimeoutStopsTheWheels) {
  BaseController c(OmniKinematics(paperWheels()), {});
  double t = 0.0;
  for (int i = 0; i < 300; ++i) {
    c.setCommand({0.4, 0, 0}, t);
    t += kDt;
    c.update(t, kDt);
  }
  const double last_command = t;
  // Fresh up to 0.25 s after the last command: still full speed.
  EXPECT_NEAR(runUntil(c, t, last_command + 0.24).vx, 0.4, 1e-9);
  EXPECT_TRUE(c.commandFresh(t));
  // Then the target drops to zero: a stop, braked at 2.5 m/s² (0.16 s).
  runUntil(c, t, last_command + 0.26);
  EXPECT_FALSE(c.commandFresh(t));
  EXPECT_TRUE(c.stopping());
  EXPECT_LT(c.limitedTwist().vx, 0.4);
  runUntil(c, t, last_command + 0.25 + 0.1);
  EXPECT_NEAR(c.limitedTwist().vx, 0.4 - 2.5 * 0.1, 2.5 * 3 * kDt);  // the stale edge within steps
  runUntil(c, t, last_command + 0.25 + 0.17);
  EXPECT_EQ(c.limitedTwist().vx, 0.0);
  EXPECT_EQ(c.update(t + kDt, kDt).cwiseAbs().maxCoeff(), 0.0);
}

TEST(BaseController, AZeroCommandIsAStopAndBrakesHarderThanASlowDown) {
  // Cruise on two axes and turning, then either slow to a crawl or stop.
  auto cruise = [](BaseController& c, double& t) {
    for (int i = 0; i < 400; ++i) {
      c.setCommand({0.2, 0.4, 1.0}, t);
      t += kDt;
      c.update(t, kDt);
    }
  };
  auto after = [](BaseController& c, double& t, const Twist2D& cmd, double duration) {
    const double end = t + duration;
    while (t < end - 1e-9) {
      c.setCommand(cmd, t);
      t += kDt;
      c.update(t, kDt);
    }
    return c.limitedTwist();
  };
  BaseController slow(OmniKinematics(paperWheels()), {});
  double t = 0.0;
  cruise(slow, t);
  // To 1 mm/s: max_deceleration, 1.2 m/s² and 4.5 rad/s².
  Twist2D v = after(slow, t, {0.001, 0.001, 0.001}, 0.1);
  EXPECT_FALSE(slow.stopping());
  EXPECT_NEAR(v.vy, 0.4 - 1.2 * 0.1, 1e-9);
  EXPECT_NEAR(v.vx, 0.2 - 1.2 * 0.1, 1e-9);
  EXPECT_NEAR(v.wz, 1.0 - 4.5 * 0.1, 1e-9);

  BaseController stop(OmniKinematics(paperWheels()), {});
  t = 0.0;
  cruise(stop, t);
  // To zero: stop decelerations, 2.5 m/s² and 9 rad/s², each axis to rest without reversing.
  v = after(stop, t, {0, 0, 0}, 0.1);
  EXPECT_TRUE(stop.stopping());
  EXPECT_NEAR(v.vy, 0.4 - 2.5 * 0.1, 1e-9);
  EXPECT_EQ(v.vx, 0.0);  // 0.2 m/s is gone in 80 ms
  EXPECT_NEAR(v.wz, 1.0 - 9.0 * 0.1, 1e-9);
  v = after(stop, t, {0, 0, 0}, 0.07);
  EXPECT_EQ(v.vy, 0.0);
  EXPECT_EQ(v.wz, 0.0);
  // A new command after the stop speeds up at max_acceleration again.
  v = after(stop, t, {0, 0.4, 0}, 0.1);
  EXPECT_FALSE(stop.stopping());
  EXPECT_NEAR(v.vy, 0.8 * 0.1, 1e-9);
}

TEST(BaseController, ClockJumpingBackMakesCommandStale) {
  BaseController c(OmniKinematics(paperWheels()), {});
  c.setCommand({0.2, 0, 0}, 100.0);
  EXPECT_TRUE(c.commandFresh(100.1));
  EXPECT_FALSE(c.commandFresh(5.0));
}

TEST(BaseController, WheelCommandsAreInverseKinematicsOfLimitedTwist) {
  const OmniKinematics kin(paperWheels());
  BaseController c(kin, {});
  double t = 0.0;
  c.setCommand({0.1, 0.2, 0.3}, t);
  const Eigen::VectorXd w = c.update(t + kDt, kDt);
  EXPECT_TRUE(w.isApprox(kin.jointVelocities(c.limitedTwist()), 1e-12));
}

TEST(BaseController, WheelSaturationScalesAllWheels) {
  BaseControllerConfig cfg;
  cfg.max_wheel_speed = 4.0;  // rad/s: 0.2 m/s at the rim
  const OmniKinematics kin(paperWheels());
  BaseController c(kin, cfg);
  double t = 0.0;
  for (int i = 0; i < 1000; ++i) {
    c.setCommand({0.4, 0.1, 0.0}, t);
    t += kDt;
    c.update(t, kDt);
  }
  const Eigen::VectorXd w = c.update(t, kDt);
  EXPECT_NEAR(w.cwiseAbs().maxCoeff(), 4.0, 1e-9);
  const Twist2D fk = kin.forwardFromJointVelocities(w).twist;
  EXPECT_NEAR(fk.vy / fk.vx, 0.25, 1e-9);  // direction kept
  EXPECT_NEAR(c.lastSaturationScale(), 0.5, 1e-9);
}

TEST(BaseController, HaltStopsAtOnce) {
  BaseController c(OmniKinematics(paperWheels()), {});
  double t = 0.0;
  c.setCommand({0.4, 0, 0}, t);
  runUntil(c, t, 0.2);
  c.halt();
  EXPECT_EQ(c.update(t + kDt, kDt).cwiseAbs().maxCoeff(), 0.0);
}

TEST(WheelOdometry, StraightLineAndCircle) {
  const OmniKinematics kin(paperWheels());
  WheelOdometry odom(kin);
  odom.reset(0.0, 1.2, 0.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  // Diagonal 0.2 m/s at 45° for 2 s.
  const Twist2D diag{0.2 / std::sqrt(2.0), 0.2 / std::sqrt(2.0), 0.0};
  const Eigen::VectorXd rate = kin.jointVelocities(diag);
  odom.update(q, rate);
  for (int i = 0; i < 1000; ++i) {
    q += rate * kDt;
    ASSERT_TRUE(odom.update(q, rate));
  }
  EXPECT_NEAR(odom.x(), 0.4 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(odom.y(), 1.2 + 0.4 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(odom.twist().vx, diag.vx, 1e-12);

  // A full circle of radius 0.2 m: vx = 0.1 m/s, wz = 0.5 rad/s for 4π s.
  odom.reset();
  const Twist2D circle{0.1, 0.0, 0.5};
  const Eigen::VectorXd crate = kin.jointVelocities(circle);
  odom.update(q, crate);  // the first reading after a reset only sets the reference
  const int steps = static_cast<int>(std::lround(4.0 * M_PI / kDt));
  double max_y = 0.0;
  for (int i = 0; i < steps; ++i) {
    q += crate * kDt;
    odom.update(q, crate);
    max_y = std::max(max_y, odom.y());
  }
  // Midpoint integration of a constant twist is exact up to the step's remainder.
  const double leftover = 4.0 * M_PI - steps * kDt;
  EXPECT_NEAR(odom.x(), 0.0, 0.1 * leftover + 1e-6);
  EXPECT_NEAR(odom.y(), 0.0, 1e-6);
  EXPECT_NEAR(max_y, 0.4, 1e-4);  // diameter
}

TEST(WheelOdometry, FlagsOneSlippingWheelAndSkipsBadInput) {
  const OmniKinematics kin(paperWheels());
  WheelOdometry odom(kin);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd rate = kin.jointVelocities({0.2, 0, 0});
  rate(0) *= 0.5;  // wheel 0 turns at half the speed the others imply
  odom.update(q, rate);
  EXPECT_GT(odom.inconsistency(), 0.02);
  Eigen::VectorXd bad = q;
  bad(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(odom.update(bad, rate));
  EXPECT_TRUE(std::isfinite(odom.x()));
}

// A calibrated geometry taken at run time: the wheel commands and the odometry use it from
// then on, the pose integrated so far stays, and another number of wheels is refused.
TEST(BaseController, NewKinematicsAreUsedFromThenOn) {
  BaseController c(OmniKinematics(paperWheels()), {});
  WheelOdometry odometry{OmniKinematics(paperWheels())};
  std::vector<WheelGeometry> larger = paperWheels();
  for (auto& w : larger) w.radius *= 1.04;
  odometry.update(Eigen::Vector4d(0, 0, 0, 0), Eigen::Vector4d::Zero());
  odometry.update(Eigen::Vector4d(2, -2, 0, 0), Eigen::Vector4d::Zero());  // 0.1 m along x
  EXPECT_NEAR(odometry.x(), 0.1, 1e-12);
  c.setKinematics(OmniKinematics(larger));
  odometry.setKinematics(OmniKinematics(larger));
  EXPECT_NEAR(odometry.x(), 0.1, 1e-12);
  odometry.update(Eigen::Vector4d(4, -4, 0, 0), Eigen::Vector4d::Zero());
  EXPECT_NEAR(odometry.x(), 0.1 + 0.104, 1e-12);
  c.setCommand({0.1, 0.0, 0.0}, 0.0);
  Eigen::VectorXd joints;
  for (int k = 1; k <= 100; ++k) joints = c.update(k * 0.002, 0.002);  // past the 0.8 m/s² ramp, within the timeout
  EXPECT_NEAR(joints(0), 0.1 / (1.04 * 0.05), 1e-9);
  std::vector<WheelGeometry> three = paperWheels();
  three.pop_back();
  EXPECT_THROW(c.setKinematics(OmniKinematics(three)), std::invalid_argument);
  EXPECT_THROW(odometry.setKinematics(OmniKinematics(three)), std::invalid_argument);
}

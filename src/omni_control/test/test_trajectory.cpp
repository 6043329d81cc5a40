#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/trajectory.hpp"

using namespace omni_control;

namespace {
constexpr double kEps = 1e-9;

// Finite-difference acceleration of the profile's velocity; checks every limit.
void expectWithinLimits(const TrapezoidProfile& p, const AxisLimits& l) {
  const double dt = 1e-4;
  double last_v = 0.0, last_x = 0.0;
  for (double t = dt; t <= p.duration() + dt; t += dt) {
    const auto s = p.at(t);
    EXPECT_LE(s.velocity, l.max_velocity + kEps) << "t=" << t;
    EXPECT_GE(s.velocity, -kEps);
    const double a = (s.velocity - last_v) / dt;
    EXPECT_LE(a, l.max_acceleration + 1e-6) << "t=" << t;
    EXPECT_GE(a, -l.max_deceleration - 1e-6) << "t=" << t;
    // Position is the integral of the velocity (trapezoid rule), so the two agree.
    EXPECT_NEAR(s.position - last_x, 0.5 * (s.velocity + last_v) * dt, 1e-7) << "t=" << t;
    last_v = s.velocity;
    last_x = s.position;
  }
}
}  // namespace

TEST(TrapezoidProfile, CruisesWhenLongEnough) {
  const AxisLimits l{0.4, 0.8, 1.2};
  TrapezoidProfile p(1.0, l);
  // 0.5 s up (0.1 m), 1/3 s down (0.0667 m), the rest at 0.4 m/s.
  EXPECT_NEAR(p.peakVelocity(), 0.4, kEps);
  EXPECT_NEAR(p.duration(), 0.5 + 1.0 / 3.0 + (1.0 - 0.1 - 0.4 / 6.0) / 0.4, 1e-12);
  EXPECT_NEAR(p.at(p.duration()).position, 1.0, 1e-12);
  EXPECT_EQ(p.at(p.duration()).velocity, 0.0);
  EXPECT_EQ(p.at(-1.0).position, 0.0);
  EXPECT_NEAR(p.at(100.0).position, 1.0, 1e-12);
  expectWithinLimits(p, l);
}

TEST(TrapezoidProfile, TriangleWhenShort) {
  const AxisLimits l{0.4, 0.8, 1.2};
  TrapezoidProfile p(0.05, l);
  EXPECT_LT(p.peakVelocity(), 0.4);
  // v²/2a + v²/2d = s
  const double v = p.peakVelocity();
  EXPECT_NEAR(v * v / 1.6 + v * v / 2.4, 0.05, 1e-12);
  EXPECT_NEAR(p.at(p.duration()).position, 0.05, 1e-12);
  expectWithinLimits(p, l);
}

TEST(TrapezoidProfile, StretchedStaysInsideLimitsAndEndsLater) {
  const AxisLimits l{0.4, 0.8, 1.2};
  TrapezoidProfile p(0.3, l);
  const double own = p.duration();
  p.stretchTo(2.0 * own);
  EXPECT_NEAR(p.duration(), 2.0 * own, 1e-12);
  EXPECT_NEAR(p.peakVelocity(), 0.2, 1e-12);
  EXPECT_NEAR(p.at(p.duration()).position, 0.3, 1e-12);
  expectWithinLimits(p, l);
  p.stretchTo(0.5 * own);  // never faster
  EXPECT_NEAR(p.duration(), 2.0 * own, 1e-12);
}

TEST(TrapezoidProfile, RefusesBadInput) {
  EXPECT_THROW(TrapezoidProfile(-1.0, {0.4, 0.8, 1.2}), std::invalid_argument);
  EXPECT_THROW(TrapezoidProfile(NAN, {0.4, 0.8, 1.2}), std::invalid_argument);
  EXPECT_THROW(TrapezoidProfile(1.0, {0.0, 0.8, 1.2}), std::invalid_argument);
  EXPECT_THROW(TrapezoidProfile(1.0, {0.4, -0.8, 1.2}), std::invalid_argument);
  TrapezoidProfile zero(0.0, {0.4, 0.8, 1.2});
  EXPECT_EQ(zero.duration(), 0.0);
  EXPECT_EQ(zero.at(1.0).position, 0.0);
}

TEST(LineTrajectory, SeedRunRespectsEveryAxisLimit) {
  TrajectoryLimits limits;  // 0.36 m/s, 0.7 / 1.0 m/s² per axis
  LineTrajectory traj({0.0, 1.2, 0.0}, {0.4, 2.0, 0.0}, limits);
  // The line is 2:1 in y: y is the binding axis, at its full limit; x runs at half of it.
  EXPECT_NEAR(traj.lineSpeedLimit(), 0.36 * std::sqrt(1.25), 1e-12);
  double peak_vx = 0.0, peak_vy = 0.0;
  double last_vx = 0.0, last_vy = 0.0;
  const double dt = 1e-3;
  for (double t = 0.0; t <= traj.duration() + dt; t += dt) {
    const auto s = traj.at(t);
    EXPECT_LT(traj.distanceFromLine(s.pose.x, s.pose.y), 1e-12);
    peak_vx = std::max(peak_vx, std::abs(s.velocity.vx));
    peak_vy = std::max(peak_vy, std::abs(s.velocity.vy));
    EXPECT_LE(std::abs(s.velocity.vy - last_vy) / dt, limits.linear.max_deceleration + 1e-6);
    EXPECT_LE(std::abs(s.velocity.vx - last_vx) / dt, limits.linear.max_deceleration + 1e-6);
    last_vx = s.velocity.vx;
    last_vy = s.velocity.vy;
  }
  EXPECT_NEAR(peak_vy, 0.36, 1e-9);
  EXPECT_NEAR(peak_vx, 0.18, 1e-9);
  const auto end = traj.at(traj.duration());
  EXPECT_NEAR(end.pose.x, 0.4, 1e-12);
  EXPECT_NEAR(end.pose.y, 2.0, 1e-12);
  // 0.894 m: 0.4 s up at 0.7·√1.25, 0.286 s down, 2.13 s cruise.
  const double v = 0.36 * std::sqrt(1.25), a = 0.7 * std::sqrt(1.25), d = 1.0 * std::sqrt(1.25);
  const double length = std::sqrt(0.8);
  EXPECT_NEAR(traj.duration(), v / a + v / d + (length - v * v / (2 * a) - v * v / (2 * d)) / v, 1e-9);
}

TEST(LineTrajectory, TurnsTheShortWayAndBodyAxesStayInsideLimits) {
  TrajectoryLimits limits;
  // 3.0 rad to −3.0 rad: 0.283 rad through ±π, not 6 rad back.
  LineTrajectory traj({0.0, 1.5, 3.0}, {0.3, 1.8, -3.0}, limits);
  double max_dev = 0.0;
  double yaw_prev = 3.0;
  for (double t = 0.0; t <= traj.duration(); t += 1e-3) {
    const auto s = traj.at(t);
    const double step = wrapAngle(s.pose.yaw - yaw_prev);
    EXPECT_GE(step, -1e-12);  // monotone, increasing through π
    yaw_prev = s.pose.yaw;
    max_dev = std::max(max_dev, std::abs(wrapAngle(s.pose.yaw - 3.0)));
    // In the body frame, at the heading of the moment, each axis stays within its limit.
    const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
    EXPECT_LE(std::abs(c * s.velocity.vx + sn * s.velocity.vy), limits.linear.max_velocity + 1e-9);
    EXPECT_LE(std::abs(-sn * s.velocity.vx + c * s.velocity.vy), limits.linear.max_velocity + 1e-9);
    EXPECT_LE(std::abs(s.velocity.wz), limits.angular.max_velocity + 1e-9);
  }
  EXPECT_NEAR(max_dev, 2 * M_PI - 6.0, 1e-6);
  EXPECT_NEAR(wrapAngle(traj.at(traj.duration()).pose.yaw - (-3.0)), 0.0, 1e-12);
}

TEST(LineTrajectory, TurnOnTheSpotAndSynchronisedEnds) {
  TrajectoryLimits limits;
  LineTrajectory turn({0.1, 2.0, 0.0}, {0.1, 2.0, M_PI / 2}, limits);
  EXPECT_EQ(turn.length(), 0.0);
  EXPECT_GT(turn.duration(), 0.0);
  EXPECT_NEAR(turn.at(turn.duration()).pose.yaw, M_PI / 2, 1e-12);
  // A long turn over a short move: both axes still end together, at rest.
  LineTrajectory both({0.0, 2.0, 0.0}, {0.02, 2.0, 3.0}, limits);
  const auto half = both.at(0.5 * both.duration());
  EXPECT_GT(half.pose.x, 0.0);
  EXPECT_LT(half.pose.x, 0.02);
  const auto end = both.at(both.duration());
  EXPECT_EQ(end.velocity.vx, 0.0);
  EXPECT_EQ(end.velocity.wz, 0.0);
  EXPECT_NEAR(end.pose.x, 0.02, 1e-12);
}

TEST(LineTrajectory, RefusesBadLimitsAndPoses) {
  TrajectoryLimits bad;
  bad.angular.max_acceleration = 0.0;
  EXPECT_NE(validate(bad).find("trajectory/angular/max_acceleration"), std::string::npos);
  EXPECT_THROW(LineTrajectory({0, 0, 0}, {1, 1, 0}, bad), std::invalid_argument);
  EXPECT_THROW(LineTrajectory({0, 0, 0}, {NAN, 1, 0}, TrajectoryLimits{}), std::invalid_argument);
  EXPECT_THROW(LineTrajectory({0, 0, 0}, {1, 1, INFINITY}, TrajectoryLimits{}), std::invalid_argument);
}

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_sim/motor_driver.hpp"

using namespace omni_sim;
using omni_hw::motorWheelTorque;
using omni_hw::reflectedInertia;
using omni_hw::noLoadWheelSpeed;

TEST(MotorDriver, ValidationNamesParameter) {
  MotorParams m;
  m.resistance = -1.0;
  DriverParams d;
  d.rate = 0.0;
  EXPECT_NE(validate(d).find("driver/rate"), std::string::npos);
  EXPECT_THROW(MotorDriver(m, DriverParams{}), std::invalid_argument);
}

namespace {
// A wheel with inertia J driven by the motor, no load: integrates at 1 kHz.
struct Bench {
  MotorDriver driver{MotorParams{}, DriverParams{}};
  double angle = 0.0, speed = 0.0, inertia = 3e-4 + reflectedInertia(MotorParams{});
  void run(double seconds, double dt = 0.001) {
    for (double t = 0; t < seconds - 1e-9; t += dt) {
      const double v = driver.update(dt, angle);
      speed += dt * motorWheelTorque(driver.motor(), v, speed) / inertia;
      angle += speed * dt;
    }
  }
};
}  // namespace

TEST(MotorDriver, PiLoopTracksAStepWithLag) {
  Bench b;
  b.driver.setTarget(10.0);
  b.run(0.002);
  EXPECT_LT(b.speed, 5.0);  // commanded and actual differ at first
  b.run(0.5);
  EXPECT_NEAR(b.speed, 10.0, 0.1);
  EXPECT_NEAR(b.driver.measuredSpeed(), 10.0, 0.2);
  // Encoder counts follow the angle (4096 × 5 counts per wheel turn), read at the start
  // of the last 1 ms step: 10 mrad behind at 10 rad/s, plus one count.
  EXPECT_NEAR(b.driver.encoderCount() / b.driver.countsPerWheelRadian(), b.angle - 0.01, 1e-3);
}

TEST(MotorDriver, SaturatesAtNoLoadSpeedAndRefusesNaN) {
  Bench b;
  b.driver.setTarget(1e6);
  b.run(1.0);
  EXPECT_LE(b.speed, noLoadWheelSpeed(MotorParams{}) + 1e-6);
  EXPECT_GT(b.speed, 0.9 * noLoadWheelSpeed(MotorParams{}));
  EXPECT_EQ(b.driver.voltage(), 12.0);
  // Anti-windup: after a long saturation the wheel comes down without a long overshoot.
  b.driver.setTarget(5.0);
  b.run(0.3);
  EXPECT_NEAR(b.speed, 5.0, 0.3);
  b.driver.setTarget(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(b.driver.target(), 0.0);
  b.run(0.5);
  EXPECT_TRUE(std::isfinite(b.speed));
  EXPECT_NEAR(b.speed, 0.0, 0.1);
}

TEST(MotorDriver, DisabledDriverDeliversNoVoltage) {
  Bench b;
  b.driver.setTarget(10.0);
  b.run(0.2);
  b.driver.setEnabled(false);
  b.run(0.01);
  EXPECT_EQ(b.driver.voltage(), 0.0);
}

TEST(MotorDriver, RunsAtItsOwnRate) {
  DriverParams slow;
  slow.rate = 250.0;  // a tick every 4 ms of 1 ms updates
  MotorDriver d(MotorParams{}, slow);
  d.setTarget(5.0);
  d.update(0.001, 0.0);
  const double first = d.voltage();
  EXPECT_EQ(first, 0.0);  // no tick yet
  for (int i = 0; i < 3; ++i) d.update(0.001, 0.0);
  EXPECT_GT(d.voltage(), 0.0);  // the fourth update is the first tick
}

TEST(MotorDriver, EncoderGlitchShowsInCount) {
  MotorDriver d(MotorParams{}, DriverParams{});
  d.update(0.001, 0.0);
  d.injectEncoderGlitch(500);
  d.update(0.001, 0.0);
  EXPECT_EQ(d.encoderCount(), 500);
}

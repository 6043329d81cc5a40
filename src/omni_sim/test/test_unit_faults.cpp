// The wiring faults of a motor-and-encoder unit in the shared driver model, and the station
// wiring of the swap fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "omni_sim/motor_driver.hpp"
#include "omni_sim/station_wiring.hpp"
#include "omni_sim/unit_faults.hpp"

using namespace omni_sim;
using omni_hw::reflectedInertia;

namespace {
// A wheel lifted off the floor: its axle inertia (the URDF's 3.1e-4 kg m²) plus the motor's.
struct Bench {
  MotorDriver driver{MotorParams{}, DriverParams{}};
  double angle = 0.0, speed = 0.0, inertia = 3.125e-4 + reflectedInertia(MotorParams{});
  double peak = 0.0;
  void run(double seconds, double dt = 0.001) {
    for (double t = 0; t < seconds - 1e-9; t += dt) {
      const double v = driver.update(dt, angle);
      speed += dt * driver.wheelTorque(v, speed) / inertia;
      angle += speed * dt;
      peak = std::max(peak, std::fabs(speed));
    }
  }
  double sensedSpeed() const { return driver.sensedSpeed(speed); }
};
}  // namespace

TEST(UnitFaults, AHealthyUnitSensesTheTrueWheel) {
  Bench b;
  b.driver.setTarget(1.0);
  b.run(0.5);
  EXPECT_NEAR(b.speed, 1.0, 0.05);
  EXPECT_EQ(b.driver.sensedAngle(b.angle), b.angle);
  EXPECT_EQ(b.sensedSpeed(), b.speed);
  EXPECT_EQ(describe(b.driver), "healthy");
}

TEST(UnitFaults, AReversedEncoderTurnsTheSpeedLoopIntoARunaway) {
  Bench b;
  b.driver.setEncoderReversed(true);
  b.driver.setTarget(1.0);
  b.run(0.1);
  // Positive feedback: the driver pushes harder the faster the wheel turns, until the
  // supply's no-load speed (24 rad/s at the wheel), and reads it as turning backwards.
  EXPECT_GT(b.speed, 20.0);
  EXPECT_LT(b.sensedSpeed(), -20.0);
  EXPECT_NEAR(std::fabs(b.driver.voltage()), 12.0, 1e-9);
  // Even a zero target does not stop it: only cutting the output does.
  b.driver.setTarget(0.0);
  b.run(0.1);
  EXPECT_GT(std::fabs(b.speed), 20.0);
  b.driver.setEnabled(false);
  b.run(0.2);
  EXPECT_LT(std::fabs(b.speed), 0.5);
}

TEST(UnitFaults, AMotorReversedAloneRunsAwayTheOtherWay) {
  // Mirrored (motor and encoder) plus the encoder reversed back: the motor alone is reversed.
  Bench b;
  b.driver.setMirrored(true);
  b.driver.setEncoderReversed(true);
  b.driver.setTarget(1.0);
  b.run(0.1);
  EXPECT_LT(b.speed, -20.0);
  EXPECT_LT(b.sensedSpeed(), -20.0);  // the encoder sees the truth, against the command
}

TEST(UnitFaults, AMirroredUnitIsHealthyToItsDriverButTurnsBackwards) {
  Bench b;
  b.driver.setMirrored(true);
  b.driver.setTarget(1.0);
  b.run(0.5);
  EXPECT_NEAR(b.speed, -1.0, 0.05);
  EXPECT_NEAR(b.sensedSpeed(), 1.0, 0.05);
  EXPECT_NEAR(b.driver.measuredSpeed(), 1.0, 0.3);
  EXPECT_NEAR(b.driver.sensedAngle(b.angle), -b.angle, 1e-12);
  Bench healthy;
  healthy.driver.setTarget(1.0);
  healthy.run(0.5);
  EXPECT_NEAR(b.peak, healthy.peak, 1e-9);  // the healthy step's overshoot, no runaway
}

TEST(UnitFaults, CprScaleShowsAsAWheelThatTurnsSlowerThanReported) {
  Bench b;
  b.driver.setCprScale(1.04);  // 4 % more counts per turn than configured
  b.driver.setTarget(2.0);
  b.run(0.5);
  // The driver regulates the counted speed: the wheel truly turns 4 % slower.
  EXPECT_NEAR(b.speed, 2.0 / 1.04, 0.02);
  EXPECT_NEAR(b.sensedSpeed(), 2.0, 0.02);
  EXPECT_NEAR(b.driver.encoderCount() / b.driver.countsPerWheelRadian(), 1.04 * b.angle, 0.02);
  EXPECT_THROW(b.driver.setCprScale(0.0), std::invalid_argument);
  EXPECT_THROW(b.driver.setCprScale(std::nan("")), std::invalid_argument);
}

TEST(UnitFaults, AFaultChangeKeepsTheCountContinuous) {
  Bench b;
  b.driver.setTarget(5.0);
  b.run(0.5);
  const double before = b.driver.sensedAngle(b.angle);
  const auto count = b.driver.encoderCount();
  b.driver.setMirrored(true);
  // Continuous at the angle the encoder last saw, one 1 ms step (about 5 mrad) behind the wheel's.
  EXPECT_NEAR(b.driver.sensedAngle(b.angle), before, 2 * 0.006);
  b.driver.setEnabled(false);
  b.run(0.001);
  // One step of a wheel still turning at 5 rad/s: about 16 counts, not a jump of the whole angle.
  EXPECT_LT(std::llabs(b.driver.encoderCount() - count), 40);
}

TEST(UnitFaults, ApplySetsEveryFaultAndRefusesABadScale) {
  MotorDriver d{MotorParams{}, DriverParams{}};
  UnitFaults f;
  f.reverse_encoder = true;
  f.stalled = true;
  f.cpr_scale = 0.97;
  apply(f, d);
  EXPECT_TRUE(d.encoderReversed());
  EXPECT_TRUE(d.stalled());
  EXPECT_DOUBLE_EQ(d.cprScale(), 0.97);
  EXPECT_NE(describe(d).find("encoder reversed"), std::string::npos);
  f = UnitFaults{};  // cpr_scale 0: unchanged; the rest cleared
  apply(f, d);
  EXPECT_FALSE(d.encoderReversed());
  EXPECT_FALSE(d.stalled());
  EXPECT_DOUBLE_EQ(d.cprScale(), 0.97);
  f.cpr_scale = -1.0;
  EXPECT_NE(validate(f).find("cpr_scale"), std::string::npos);
  EXPECT_THROW(apply(f, d), std::invalid_argument);
}

TEST(StationWiring, SwapsPairsAndUndoesThem) {
  StationWiring w(4);
  EXPECT_TRUE(w.identity());
  auto ex = w.swap(0, 2);
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(w.unitOf(0), 2u);
  EXPECT_EQ(w.unitOf(2), 0u);
  EXPECT_EQ(w.stationOf(2), 0u);
  // Swapping 2 with 3 first puts 0 back on its own unit.
  ex = w.swap(2, 3);
  EXPECT_EQ(ex.size(), 2u);
  EXPECT_EQ(w.unitOf(0), 0u);
  EXPECT_EQ(w.unitOf(2), 3u);
  EXPECT_EQ(w.unitOf(3), 2u);
  ex = w.swap(3, 3);  // none for 3: its partner back too
  EXPECT_EQ(ex.size(), 1u);
  EXPECT_TRUE(w.identity());
  EXPECT_TRUE(w.swap(1, 1).empty());
  EXPECT_THROW(w.swap(0, 4), std::out_of_range);
}

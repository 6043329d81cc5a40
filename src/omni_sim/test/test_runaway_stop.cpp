// The runaway stop in closed loop, on both simulated plants of a lifted wheel: the control
// loop's detector (omni_control) against the shared driver model, through the CUnet
// interface and the driver stations, and through the Bullet fake hardware on blocks. The
// wheel is turned at 1 rad/s with the drivers' bench current, as the wheel test turns it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cunet_test_bus.hpp"
#include "cunet_test_rig.hpp"
#include "omni_control/runaway_detector.hpp"
#include "omni_sim/sim_robot_hw.hpp"
#include "omni_sim/unit_faults.hpp"
#include "sim_test_model.hpp"

using namespace omni_sim;
using omni_control::RunawayDetector;
using omni_control::RunawayParams;

namespace {

// What the stop must achieve: found within 20 ms of the start, never faster than 3 rad/s.
constexpr double kDetectWithin = 0.020;
constexpr double kMaxSpeed = 3.0;

struct Outcome {
  double tripped_after = -1.0;  // s from the start, -1: never
  double peak = 0.0;            // rad/s, the wheel's true speed
};

// A lifted wheel's lumped inertia at the driver station: its axle (the URDF's) alone.
DriverStationParams lifted() {
  DriverStationParams p;
  p.load_inertia = 3.125e-4;
  return p;
}

Outcome overCunet(const UnitFaults& faults, double seconds = 0.5) {
  test::CunetRig rig(test::fourDriverBus(), {}, lifted());
  rig.run(0.05, {0, 0, 0, 0});
  apply(faults, rig.sim->station(1).driver());
  RunawayDetector detector(4, RunawayParams{});
  Outcome o;
  std::vector<double> sent(4, 0.0);
  const double start = rig.t;
  rig.pc->setBenchCurrent(true);
  for (int k = 0; k < static_cast<int>(seconds / 0.002); ++k) {
    rig.run(0.002, {0.0, 1.0, 0.0, 0.0}, true, [&] {
      std::vector<double> speeds;
      for (const auto& h : rig.handles) speeds.push_back(h.velocity());
      if (detector.update(sent, speeds)) o.tripped_after = rig.t - start;
      rig.pc->setDrivesEnabled(!detector.tripped());
      for (std::size_t i = 0; i < 4; ++i) sent[i] = detector.tripped() ? 0.0 : rig.handles[i].command();
    });
    o.peak = std::max(o.peak, std::fabs(rig.sim->station(1).wheelSpeed()));
  }
  return o;
}

Outcome onBlocks(const UnitFaults& faults, double seconds = 0.5) {
  auto physics = std::make_unique<OmniPhysics>(test::defaultModel(), floorByName("carpet"), PhysicsParams{},
                                               MotorParams{}, DriverParams{});
  physics->holdLifted(0.05);
  SimRobotHW hw({"wheel_0_joint", "wheel_1_joint", "wheel_2_joint", "wheel_3_joint"}, std::move(physics));
  apply(faults, hw.physics().driver(1));
  std::vector<omni_hw::VelocityJointHandle> joints;
  for (const auto& n : hw.jointNames()) joints.push_back(hw.velocityHandle(n));
  RunawayDetector detector(4, RunawayParams{});
  Outcome o;
  hw.setBenchCurrent(true);
  double t = 0.0;
  for (int k = 0; k < static_cast<int>(seconds / 0.002); ++k) {
    t += 0.002;
    hw.read(t, 0.002);
    std::vector<double> speeds, sent;
    for (const auto& j : joints) {
      speeds.push_back(j.velocity());
      sent.push_back(j.command());
    }
    if (detector.update(sent, speeds)) o.tripped_after = t;
    hw.setDrivesEnabled(!detector.tripped());
    for (std::size_t i = 0; i < 4; ++i) joints[i].setCommand(!detector.tripped() && i == 1 ? 1.0 : 0.0);
    hw.write(t, 0.002);
    o.peak = std::max(o.peak, std::fabs(hw.physics().wheel(1).speed));
  }
  return o;
}

UnitFaults encoderReversed() {
  UnitFaults f;
  f.reverse_encoder = true;
  return f;
}

UnitFaults motorReversed() {  // mirrored, with the encoder turned back: the motor alone
  UnitFaults f;
  f.mirrored = true;
  f.reverse_encoder = true;
  return f;
}

}  // namespace

TEST(RunawayStop, AReversedEncoderOrMotorOverCunetIsStoppedInTimeAndBelowTheSpeedBound) {
  for (const auto& [name, f] : {std::pair{"encoder", encoderReversed()}, std::pair{"motor", motorReversed()}}) {
    const Outcome o = overCunet(f);
    ASSERT_GE(o.tripped_after, 0.0) << name;
    EXPECT_LE(o.tripped_after, kDetectWithin) << name;
    EXPECT_LT(o.peak, kMaxSpeed) << name;
    std::printf("CUnet, %s reversed: found after %.1f ms, peak %.2f rad/s\n", name, o.tripped_after * 1e3, o.peak);
  }
}

TEST(RunawayStop, OnBlocksInTheBulletWorldTooAndAHealthyWheelIsNeverStopped) {
  for (const UnitFaults& f : {encoderReversed(), motorReversed()}) {
    const Outcome o = onBlocks(f);
    ASSERT_GE(o.tripped_after, 0.0);
    EXPECT_LE(o.tripped_after, kDetectWithin);
    EXPECT_LT(o.peak, kMaxSpeed);
    std::printf("Bullet on blocks: found after %.1f ms, peak %.2f rad/s\n", o.tripped_after * 1e3, o.peak);
  }
  // A healthy or a mirrored wheel (healthy to its driver) turns for 2 s untouched.
  UnitFaults mirrored;
  mirrored.mirrored = true;
  for (const UnitFaults& f : {UnitFaults{}, mirrored}) {
    EXPECT_LT(onBlocks(f, 2.0).tripped_after, 0.0);
    EXPECT_LT(overCunet(f, 2.0).tripped_after, 0.0);
  }
}

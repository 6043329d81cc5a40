// The CUnet hardware interface against the simulated driver stations, in one process over
// the in-process bus: tracking, loss and recovery, the driver watchdog, stalls, encoder
// glitches, wrap-around and lossy links. The PC cycles at 500 Hz, the drivers at 1 kHz.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_hw/cunet_robot_hw.hpp"
#include "omni_sim/driver_station.hpp"
#include "omni_hw/in_process_bus.hpp"
#include "cunet_test_bus.hpp"
#include "cunet_test_rig.hpp"

using namespace omni_hw;
using namespace omni_sim;

namespace {

using test::key;

CunetBusConfig bus() { return test::fourDriverBus(3); }  // one motor mounted reversed

struct Rig : test::CunetRig {
  explicit Rig(CunetBusConfig config = bus(), cunet::SecureSession::Options auth = {}) : CunetRig(config, auth) {}
};

const std::vector<double> kZero{0, 0, 0, 0};
const std::vector<double> kDrive{5.0, -5.0, 8.0, -3.0};

}  // namespace

TEST(CunetRobotHW, StartsInErrorUntilEveryDriverIsHeard) {
  Rig r;
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Error);
  EXPECT_NE(r.pc->health().message.find("station 2 (wheel_0_joint) never heard"), std::string::npos);
  r.run(0.02, kZero);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Ok) << r.pc->health().message;
}

TEST(CunetRobotHW, WheelsFollowTheCommandsReadBackFromTheDrivers) {
  Rig r;
  r.run(0.05, kZero);
  r.run(1.0, kDrive);
  for (std::size_t i = 0; i < 4; ++i) {
    // The driver's PI settles in ~50 ms; after 1 s the measured speed is the target within
    // its quantisation (1/4096 of a motor turn per ms is 0.3 rad/s raw, filtered over 5 ms).
    EXPECT_NEAR(r.handles[i].velocity(), kDrive[i], 0.02 * std::fabs(kDrive[i])) << i;
    // The reversed motor (joint 3) turns the other way at the driver.
    const double at_driver = r.sim->station(i).wheelSpeed() * r.config.drivers[i].direction;
    EXPECT_NEAR(at_driver, kDrive[i], 0.02 * std::fabs(kDrive[i])) << i;
  }
  // Positions integrate the encoder counts: over one more second, speed x time.
  std::vector<double> p0;
  for (auto& h : r.handles) p0.push_back(h.position());
  r.run(1.0, kDrive);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.handles[i].position() - p0[i], kDrive[i], 0.02) << i;
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Ok);
  EXPECT_EQ(r.pc->endpoint().rejected(), 0u);
  EXPECT_GE(r.pc->echoLatencyCycles(0), 1);
  EXPECT_LE(r.pc->echoLatencyCycles(0), 2);
}

TEST(CunetRobotHW, ALostDriverStopsEveryWheelAndNothingMovesUntilAFreshCommand) {
  Rig r;
  r.run(0.05, kZero);
  r.run(0.5, kDrive);
  r.sim->setDropped(1, true);  // station 3 unplugged
  const double t_drop = r.t;
  r.run(0.5, kDrive);
  ASSERT_EQ(r.pc->health().level, HardwareHealth::Level::Error);
  EXPECT_NE(r.pc->health().message.find("station 3 (wheel_1_joint) lost"), std::string::npos) << r.pc->health().message;
  // Declared lost after 25 silent PC cycles (50 ms) plus one.
  EXPECT_LT(r.first_error - t_drop, 0.055);
  // The other three were commanded to zero and have stopped; the unplugged one stopped on
  // its own watchdog (it no longer sees... it still sees the PC: it was told zero too).
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.sim->station(i).driver().target(), 0.0, 1e-12) << i;
    EXPECT_NEAR(r.sim->station(i).wheelSpeed(), 0.0, 0.05) << i;
  }
  // Back: healthy again, but the wheels stay still while the old command is repeated...
  r.sim->setDropped(1, false);
  r.run(0.5, kDrive);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Ok) << r.pc->health().message;
  EXPECT_TRUE(r.pc->holdingZero());
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.sim->station(i).wheelSpeed(), 0.0, 0.05) << i;
  // ...until the commands have been zero once; then a fresh command drives.
  r.run(0.01, kZero);
  EXPECT_FALSE(r.pc->holdingZero());
  r.run(0.5, kDrive);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.handles[i].velocity(), kDrive[i], 0.03 * std::fabs(kDrive[i])) << i;
}

TEST(CunetRobotHW, DriverWatchdogStopsTheMotorWhenThePcGoesQuiet) {
  Rig r;
  r.run(0.05, kZero);
  r.run(0.5, kDrive);
  ASSERT_NEAR(r.sim->station(2).wheelSpeed(), 8.0, 0.2);
  // The PC stops cycling (crashed): drivers run on alone.
  for (int k = 0; k < 300; ++k) {
    r.t += 0.001;
    r.sim->cycle(r.t, 0.001);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(r.sim->station(i).faults() & motor_protocol::kFaultWatchdog) << i;
    // 50 ms of watchdog, then braking at the current limit: stopped well within 300 ms.
    EXPECT_NEAR(r.sim->station(i).wheelSpeed(), 0.0, 0.05) << i;
  }
}

TEST(CunetRobotHW, AStalledMotorIsAnErrorAndClearsAfterTheStop) {
  Rig r;
  r.run(0.05, kZero);
  r.sim->station(2).driver().setStalled(true);
  r.run(0.6, kDrive);  // 0.3 s of stall time, then the fault
  ASSERT_EQ(r.pc->health().level, HardwareHealth::Level::Error);
  EXPECT_NE(r.pc->health().message.find("station 4 (wheel_2_joint) motor stalled"), std::string::npos);
  EXPECT_NEAR(r.sim->station(0).wheelSpeed(), 0.0, 0.05);  // everything stopped
  r.sim->station(2).driver().setStalled(false);
  r.run(0.5, kZero);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Error);  // held for 1 s after the report
  r.run(0.6, kZero);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Ok) << r.pc->health().message;
  r.run(0.5, kDrive);
  EXPECT_NEAR(r.handles[2].velocity(), kDrive[2], 0.03 * kDrive[2]);
}

TEST(CunetRobotHW, EncoderGlitchIsIgnoredAndWarned) {
  Rig r;
  r.run(0.05, kZero);
  const double before = r.handles[0].position();
  r.sim->station(0).driver().injectEncoderGlitch(1 << 24);  // 16 M counts: 800 wheel turns
  r.run(0.01, kZero);
  // The driver's own speed estimate sees the jump and its PI kicks the wheel a little
  // (20 mrad in 10 ms). The PC drops the cycle that carried the jump whole, so it follows
  // the wheel but for that one cycle's motion (< 5 mrad), not the 800 turns.
  EXPECT_GT(std::fabs(r.sim->station(0).wheelAngle()), 1e-3);
  EXPECT_NEAR(r.handles[0].position() - before, r.sim->station(0).wheelAngle(), 5e-3);
  EXPECT_EQ(r.pc->encoderGlitches(0), 1u);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Warn);
  EXPECT_NE(r.pc->health().message.find("encoder glitch"), std::string::npos);
  r.run(1.1, kZero);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Ok);
}

TEST(CunetRobotHW, PositionIsContinuousAcrossTheCounterWrap) {
  Rig r;
  r.run(0.05, kZero);
  // Move the driver's count to just below the 32-bit wrap while the PC is not tracking it
  // (a restart looks the same), then drive across the wrap.
  r.sim->setDropped(0, true);
  r.run(0.05, kZero);
  r.sim->station(0).driver().injectEncoderGlitch(2147483647LL - 20000);
  r.sim->setDropped(0, false);
  r.run(0.05, kZero);
  const double p0 = r.handles[0].position();
  const auto& driver = r.sim->station(0).driver();
  const std::int64_t c0 = driver.encoderCount();
  r.run(0.02, kZero);  // release the hold
  r.run(1.0, {10.0, 0, 0, 0});  // 10 rad/s is 32600 counts/s: the count wraps after ~0.6 s
  EXPECT_LT(static_cast<std::int32_t>(static_cast<std::uint32_t>(r.sim->station(0).driver().encoderCount())), 0);
  // The PC integrates exactly the counts the driver counted (64-bit there, 32 on the wire).
  const double counted = static_cast<double>(driver.encoderCount() - c0) / driver.countsPerWheelRadian();
  EXPECT_GT(counted, 7.0);  // ~8 rad: 1 s at 10 rad/s less the spin-up
  EXPECT_NEAR(r.handles[0].position() - p0, counted, 1e-9);
  EXPECT_EQ(r.pc->encoderGlitches(0), 0u);
}

TEST(CunetRobotHW, TenPercentOfFramesDroppedEachWayStillDrives) {
  Rig r;
  r.sim->faults().setDropFraction(0.1);
  r.run(0.05, kZero);
  r.run(1.0, kDrive);
  std::vector<double> p0;
  for (auto& h : r.handles) p0.push_back(h.position());
  r.first_error = -1.0;
  r.run(2.0, kDrive);
  EXPECT_LT(r.first_error, 0.0) << "an error appeared: " << r.pc->health().message;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.handles[i].velocity(), kDrive[i], 0.03 * std::fabs(kDrive[i])) << i;
    EXPECT_NEAR((r.handles[i].position() - p0[i]) / 2.0, kDrive[i], 0.02 * std::fabs(kDrive[i])) << i;
  }
  EXPECT_GT(r.sim->faults().dropped(), 0u);
}

TEST(CunetRobotHW, CorruptFramesAreRejectedAndCounted) {
  Rig r;
  r.sim->faults().setCorruptFraction(0.2);
  r.run(0.05, kZero);
  r.run(1.0, kDrive);
  EXPECT_GT(r.pc->endpoint().count(cunet::Verdict::BadChecksum), 100u);
  EXPECT_GT(r.sim->endpoint().count(cunet::Verdict::BadChecksum), 50u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.handles[i].velocity(), kDrive[i], 0.03 * std::fabs(kDrive[i]));
}

TEST(CunetRobotHW, NonFiniteCommandsNeverReachTheDrivers) {
  Rig r;
  r.run(0.05, kZero);
  r.run(0.3, {NAN, INFINITY, 2.0, 2.0});
  EXPECT_NEAR(r.sim->station(0).driver().target(), 0.0, 1e-12);
  EXPECT_NEAR(r.sim->station(1).driver().target(), 0.0, 1e-12);
  EXPECT_NEAR(r.sim->station(2).driver().target(), 2.0, 1e-4);
}

TEST(CunetRobotHW, RejectsABadMap) {
  auto b = bus();
  b.drivers[1].first_block = 9;  // overlaps station 2's second block
  auto shared = std::make_shared<cunet::InProcessBus>();
  try {
    CunetRobotHW hw(b, MotorParams{}, shared->attach(), key());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("both own block 9"), std::string::npos) << e.what();
  }
  b = bus();
  b.drivers[0].direction = 0;
  EXPECT_THROW(CunetRobotHW(b, MotorParams{}, shared->attach(), key()), std::invalid_argument);
  b = bus();
  b.drivers[0].encoder_cpr = -1;
  EXPECT_THROW(CunetRobotHW(b, MotorParams{}, shared->attach(), key()), std::invalid_argument);
  b = bus();
  b.heartbeat_timeout = 0.0;
  EXPECT_THROW(CunetRobotHW(b, MotorParams{}, shared->attach(), key()), std::invalid_argument);
}

TEST(CunetRobotHW, HeartbeatTimeoutIsAtMostHalfASecond) {
  auto b = bus();
  b.heartbeat_timeout = 0.6;
  const std::string e = validate(b);
  EXPECT_NE(e.find("cunet heartbeat_timeout is 0.6; allowed: a number in (0, 0.5]"), std::string::npos) << e;
  b.heartbeat_timeout = 0.5;
  EXPECT_EQ(validate(b), "");
}

namespace {

// A station on the bus without the key: records what goes by, sends what it likes.
struct Intruder {
  explicit Intruder(cunet::InProcessBus& bus) : link(bus.attach()) {}
  // Every frame of `address` seen since the last call.
  std::vector<cunet::Frame> sniff(std::uint8_t address) {
    std::vector<cunet::Frame> got;
    link->receive([&](const std::uint8_t* d, std::size_t n) {
      cunet::Frame f;
      if (cunet::decodeFrame(d, n, f) == cunet::Verdict::Accepted && f.address == address) got.push_back(f);
    });
    return got;
  }
  void send(const cunet::Frame& f) {
    cunet::FrameBuffer b;
    const std::size_t n = cunet::encodeFrame(f, b);
    link->send(f.address, b.data(), n);
  }
  std::unique_ptr<cunet::Link> link;
};

bool anyTargetAbove(Rig& r, double limit) {
  for (std::size_t i = 0; i < 4; ++i)
    if (std::fabs(r.sim->station(i).driver().target()) > limit) return true;
  return false;
}

// After a stop for a fault that has cleared: healthy, yet nothing moves while the old
// command repeats; once zero has been commanded, a fresh command drives again.
void expectHeldUntilZeroThenDrives(Rig& r) {
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Ok) << r.pc->health().message;
  EXPECT_TRUE(r.pc->holdingZero());
  EXPECT_FALSE(anyTargetAbove(r, 1e-9));
  r.run(0.01, kZero);
  r.run(0.5, kDrive);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.handles[i].velocity(), kDrive[i], 0.03 * std::fabs(kDrive[i])) << i;
}

}  // namespace

TEST(CunetRobotHW, OneDeafDriverReportingAStalePcHeartbeatStopsEveryWheel) {
  Rig r;
  r.run(0.05, kZero);
  r.run(0.5, kDrive);
  ASSERT_EQ(r.pc->health().level, HardwareHealth::Level::Ok) << r.pc->health().message;
  r.sim->setDeaf(1, true);  // station 3 no longer takes in the PC's blocks
  r.first_error = -1.0;
  const double t_deaf = r.t;
  r.run(0.3, kDrive);
  ASSERT_EQ(r.pc->health().level, HardwareHealth::Level::Error);
  EXPECT_NE(r.pc->health().message.find("station 3 (wheel_1_joint) reports fault 0x02"), std::string::npos)
      << r.pc->health().message;
  EXPECT_LT(r.first_error - t_deaf, 0.06);  // its 50 ms watchdog, then the next status
  EXPECT_EQ(r.pc->link(1), CunetRobotHW::DriverLink::Ok);  // heard, just not following
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.sim->station(i).driver().target(), 0.0, 1e-12) << i;
    EXPECT_NEAR(r.sim->station(i).wheelSpeed(), 0.0, 0.05) << i;
  }
  EXPECT_EQ(r.sim->station(1).session().renewals(), 1u);  // it declared the PC lost
  // It hears again: healthy, but nothing moves until zero and then a fresh command.
  r.sim->setDeaf(1, false);
  r.run(0.3, kDrive);
  expectHeldUntilZeroThenDrives(r);
}

TEST(CunetRobotHW, ForgedCommandsAreRefusedAsBadCommandsAndStopEveryWheel) {
  Rig r;
  Intruder x(*r.shared);
  r.run(0.05, kZero);
  r.run(0.5, kDrive);
  // The PC's last update taken off the bus and changed to every wheel at 20 rad/s, with
  // good CRCs, its trailer kept (no key: the tag cannot be redone). Sent with the PC's next
  // cycle counter, so the endpoint takes it into memory.
  const auto seen = x.sniff(r.config.pc_address);
  ASSERT_FALSE(seen.empty());
  cunet::Frame f = seen.back();
  f.cycle = r.pc->endpoint().cycle();
  for (std::size_t i = 0; i < 4; ++i) {
    const cunet::Block b = motor_protocol::encodeCommand({20.0, true, static_cast<std::uint8_t>(100 + i)});
    std::copy(b.begin(), b.end(), f.data.begin() + static_cast<long>(8 * i));
  }
  x.send(f);
  r.first_error = -1.0;
  bool forged_reached = false;
  for (int k = 0; k < 20; ++k) {
    r.run(0.001, kDrive);
    forged_reached |= anyTargetAbove(r, 10.0);
  }
  EXPECT_FALSE(forged_reached);
  EXPECT_GT(r.sim->commandCount(0, cunet::SecureSession::Result::BadTag), 0u);
  EXPECT_GE(r.first_error, 0.0);
  EXPECT_NE(r.first_error_message.find("station 2 (wheel_0_joint) reports fault 0x04"), std::string::npos)
      << r.first_error_message;
  r.run(0.2, kDrive);
  expectHeldUntilZeroThenDrives(r);
}

TEST(CunetRobotHW, ForgedStatusIsNotHeard) {
  Rig r;
  Intruder x(*r.shared);
  r.run(0.05, kZero);
  r.run(0.2, kDrive);
  // Driver 2 goes silent and someone sends its blocks instead, claiming a stall and a huge
  // encoder jump, with good CRCs and cycle counters, but no key.
  r.sim->setDropped(0, true);
  motor_protocol::Status s;
  s.encoder_count = 123456789;
  s.faults = motor_protocol::kFaultStall;
  cunet::Frame f;
  f.address = r.config.drivers[0].address;
  f.cycle = r.sim->endpoint().cycle() + 100000;
  f.first_block = r.config.drivers[0].first_block;
  f.block_count = static_cast<std::uint8_t>(CunetBusConfig::driverBlocks());
  const double before = r.handles[0].position();
  for (int k = 0; k < 150; ++k) {
    s.heartbeat = static_cast<std::uint8_t>(k);
    const auto bytes = motor_protocol::encodeStatus(s);
    std::copy(bytes.begin(), bytes.end(), f.data.begin());
    ++f.cycle;
    x.send(f);
    r.run(0.001, kDrive);
  }
  EXPECT_GT(r.pc->statusCount(0, cunet::SecureSession::Result::BadTag), 50u);
  EXPECT_NEAR(r.handles[0].position(), before, 0.2);  // no jump: the last trusted state stays
  EXPECT_EQ(r.pc->encoderGlitches(0), 0u);
  // Not heard for longer than the heartbeat timeout: lost, everything stopped.
  EXPECT_EQ(r.pc->link(0), CunetRobotHW::DriverLink::Lost);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Error);
  EXPECT_NE(r.pc->health().message.find("status refused: bad tag"), std::string::npos) << r.pc->health().message;
  EXPECT_EQ(r.pc->health().message.find("stalled"), std::string::npos) << r.pc->health().message;
  EXPECT_FALSE(anyTargetAbove(r, 1e-9));
  bool shown = false;
  for (const auto& [k, v] : r.pc->diagnosticValues())
    if (k == "station 2 (wheel_0_joint) status refused: bad tag" && v != "0") shown = true;
  EXPECT_TRUE(shown);
}

TEST(CunetRobotHW, ReplayedStatusCannotHideADeadDriver) {
  Rig r;
  Intruder x(*r.shared);
  r.run(0.05, kZero);
  r.run(0.2, kDrive);
  x.sniff(3);
  r.run(0.2, kDrive);
  const std::vector<cunet::Frame> recorded = x.sniff(3);  // 200 of station 3's frames
  ASSERT_GT(recorded.size(), 150u);
  r.sim->setDropped(1, true);  // station 3 dies...
  r.run(0.1, kDrive);
  ASSERT_EQ(r.pc->link(1), CunetRobotHW::DriverLink::Lost);
  const auto renewals = r.pc->session().renewals();
  EXPECT_GE(renewals, 1u);  // the PC took a new nonce when it declared it lost
  // ...and someone replays its recorded frames, in order, one per driver cycle.
  bool back = false;
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    x.send(recorded[k]);
    r.run(0.001, kDrive);
    back |= r.pc->link(1) == CunetRobotHW::DriverLink::Ok;
  }
  EXPECT_FALSE(back);
  EXPECT_EQ(r.pc->health().level, HardwareHealth::Level::Error);
  EXPECT_GT(r.pc->statusCount(1, cunet::SecureSession::Result::OldNonce) +
                r.pc->statusCount(1, cunet::SecureSession::Result::BadTag),
            50u);
  EXPECT_FALSE(anyTargetAbove(r, 1e-9));
}

TEST(CunetRobotHW, TheCountersRenewBeforeTheyWrapWithoutStoppingTheRobot) {
  cunet::SecureSession::Options o;
  o.counter_limit = 100;  // 2^31 in service; here every 0.1 s (drivers) and 0.2 s (PC)
  Rig r(bus(), o);
  r.run(0.05, kZero);
  r.run(0.3, kDrive);
  r.first_error = -1.0;
  r.run(1.0, kDrive);
  EXPECT_LT(r.first_error, 0.0) << r.first_error_message;
  EXPECT_GE(r.pc->session().renewals(), 5u);
  EXPECT_GE(r.sim->station(0).session().renewals(), 10u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.handles[i].velocity(), kDrive[i], 0.03 * std::fabs(kDrive[i])) << i;
}

TEST(CunetRobotHW, SwappedCablesDriveTheOtherWheelAndItsFaultsFollowTheWheel) {
  Rig r(test::fourDriverBus());
  r.run(0.05, kZero);
  r.sim->swapUnits(0, 2);
  EXPECT_EQ(r.sim->wiring().unitOf(0), 2u);
  r.run(0.5, {3.0, 0.0, 0.0, 0.0});
  // Joint 0's command turns the wheel at joint 2, and joint 0 reads that wheel's encoder.
  EXPECT_NEAR(r.sim->stationOfUnit(2).wheelSpeed(), 3.0, 0.1);
  EXPECT_NEAR(r.sim->stationOfUnit(0).wheelSpeed(), 0.0, 0.05);
  EXPECT_NEAR(r.handles[0].velocity(), 3.0, 0.1);
  // A wheel stalled at joint 2 is what joint 0's station drives.
  r.sim->stationOfUnit(2).driver().setStalled(true);
  r.run(0.6, {3.0, 0.0, 0.0, 0.0});
  EXPECT_NE(r.pc->health().message.find("station 2 (wheel_0_joint) motor stalled"), std::string::npos)
      << r.pc->health().message;
  r.sim->stationOfUnit(2).driver().setStalled(false);
  r.sim->swapUnits(2, 2);  // back as wired
  EXPECT_EQ(r.sim->wiring().unitOf(0), 0u);
  EXPECT_FALSE(r.sim->station(2).driver().stalled());
}

TEST(CunetRobotHW, AReversedEncoderRunsAwayAndCuttingTheDrivesStopsIt) {
  Rig r(test::fourDriverBus());
  r.run(0.05, kZero);
  r.sim->station(1).driver().setEncoderReversed(true);
  r.run(0.3, {0.0, 1.0, 0.0, 0.0});
  // The PC reads the runaway against its command; a zero command would not stop it.
  EXPECT_LT(r.handles[1].velocity(), -10.0);
  r.pc->setDrivesEnabled(false);
  r.run(0.3, {0.0, 1.0, 0.0, 0.0});
  EXPECT_NEAR(r.sim->station(1).wheelSpeed(), 0.0, 0.2);
  EXPECT_FALSE(r.sim->station(1).lastCommand().enable);
}

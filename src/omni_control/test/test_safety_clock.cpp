#include <gtest/gtest.h>

#include "omni_control/base_controller.hpp"
#include "omni_control/safety_clock.hpp"
#include "test_helpers.hpp"

using namespace omni_control;
using omni_control::test::paperWheels;

namespace {
constexpr double kDt = 0.002;  // 500 Hz

// The clocks of a real robot, for a test to move: the monotonic one, and a wall clock that
// ROS time follows (ROS time is wall time on the robot) and that a test may freeze or step.
struct Clocks {
  double monotonic = 100.0;
  double wall = 1.7e9;
  bool wall_frozen = false;
  void advance(double dt) {
    monotonic += dt;
    if (!wall_frozen) wall += dt;
  }
};

// Drives the controller the way the control loop does on real hardware: commands stamped and
// ages judged on the safety clock, dt from the monotonic pacer.
struct RealLoop {
  Clocks clocks;
  SafetyClock safety{false, [this] { return clocks.monotonic; }};
  BaseController controller{OmniKinematics(paperWheels()), BaseControllerConfig{}};
  RealLoop() { safety.step(clocks.monotonic); }

  void command(double vx) { controller.setCommand({vx, 0.0, 0.0}, safety.cycleTime()); }
  double runFor(double seconds) {
    for (double t = 0.0; t < seconds - 1e-9; t += kDt) {
      clocks.advance(kDt);
      safety.step(clocks.monotonic);
      controller.update(safety.cycleTime(), kDt);
    }
    return controller.limitedTwist().vx;
  }
};
}  // namespace

TEST(SafetyClock, CommandTimesOutWithTheRosClockFrozen) {
  RealLoop loop;
  loop.command(0.3);
  EXPECT_GT(loop.runFor(0.2), 0.1);
  // /clock stops (a paused bag, a dead simulator): ROS time stands still, the pacer goes on.
  loop.clocks.wall_frozen = true;
  const double frozen_at = loop.clocks.wall;
  // The 0.25 s timeout counts from the command; then the stop brakes at 2.5 m/s^2 (0.3 m/s in
  // 0.12 s). 0.5 s after the command the base is at rest.
  EXPECT_EQ(loop.runFor(0.3), 0.0);
  EXPECT_FALSE(loop.controller.commandFresh(loop.safety.now()));
  EXPECT_EQ(loop.clocks.wall, frozen_at);
}

TEST(SafetyClock, WallClockStepNeitherBlindsTheTimeoutNorStalesAFreshCommand) {
  RealLoop loop;
  loop.command(0.3);
  loop.runFor(0.05);
  // NTP or `date` steps the wall clock an hour back, then two forward: ROS time jumps, the
  // safety clock does not.
  loop.clocks.wall -= 3600.0;
  EXPECT_TRUE(loop.controller.commandFresh(loop.safety.now()));
  loop.clocks.wall += 7200.0;
  EXPECT_TRUE(loop.controller.commandFresh(loop.safety.now()));
  EXPECT_GT(loop.runFor(0.1), 0.1);  // still driving on the fresh command
  // And the timeout still fires on time after the steps.
  EXPECT_EQ(loop.runFor(0.4), 0.0);
}

TEST(SafetyClock, SimulationUsesTheSteppedTime) {
  SafetyClock clock(true, nullptr);
  EXPECT_TRUE(clock.isSimulated());
  clock.step(12.5);
  EXPECT_DOUBLE_EQ(clock.now(), 12.5);
  double mono = 3.0;
  SafetyClock real(false, [&] { return mono; });
  real.step(3.0);  // the loop's cycle at 3 s
  mono = 3.0015;     // a command arrives within that cycle
  EXPECT_DOUBLE_EQ(real.now(), 3.0015);
  EXPECT_DOUBLE_EQ(real.cycleTime(), 3.0);
  mono = 4.0;
  EXPECT_DOUBLE_EQ(real.now(), 4.0);
}

TEST(SafetyClock, RealHardwareRefusesSimulatedTime) {
  EXPECT_EQ(checkClockSetting("cunet", false, false, "/use_sim_time"), "");
  EXPECT_EQ(checkClockSetting("bullet", true, true, "/use_sim_time"), "");
  EXPECT_EQ(checkClockSetting("loopback", false, false, "/use_sim_time"), "");
  const std::string e = checkClockSetting("cunet", false, true, "/use_sim_time");
  EXPECT_NE(e.find("'/use_sim_time'"), std::string::npos) << e;
  EXPECT_NE(e.find("cunet"), std::string::npos) << e;
  EXPECT_NE(checkClockSetting("loopback", false, true, "/use_sim_time"), "");
}

TEST(BaseControllerConfig, CommandTimeoutAboveOneSecondIsRefused) {
  BaseControllerConfig c;
  c.cmd_timeout = 1.0;
  EXPECT_EQ(validate(c), "");
  c.cmd_timeout = 1.5;
  const std::string e = validate(c);
  EXPECT_NE(e.find("cmd_vel_timeout"), std::string::npos) << e;
  EXPECT_NE(e.find("1.5"), std::string::npos) << e;
}

TEST(SafetyClock, ACommandArrivingDuringACycleIsFreshForThatCycle) {
  // The loop reads its time at the start of a cycle; a command can arrive on another thread
  // before the controller runs. Stamped with a later reading it would have a negative age,
  // which the controller takes for a clock that jumped back: stale, and the base would stop.
  RealLoop loop;
  loop.clocks.advance(kDt);
  loop.safety.step(loop.clocks.monotonic);  // the cycle starts
  loop.clocks.monotonic += 0.0005;          // the command arrives 0.5 ms into it
  loop.command(0.3);
  EXPECT_TRUE(loop.controller.commandFresh(loop.safety.cycleTime()));
  loop.controller.update(loop.safety.cycleTime(), kDt);
  EXPECT_GT(loop.controller.limitedTwist().vx, 0.0);
  // A stamp taken from the clock itself would have been refused.
  BaseController other(OmniKinematics(paperWheels()), BaseControllerConfig{});
  other.setCommand({0.3, 0.0, 0.0}, loop.safety.now());
  EXPECT_FALSE(other.commandFresh(loop.safety.cycleTime()));
}

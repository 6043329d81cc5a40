#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_hw/robot_hw.hpp"

using omni_hw::LoopbackRobotHW;

namespace {
const std::vector<std::string> kJoints{"wheel_0_joint", "wheel_1_joint", "wheel_2_joint",
                                       "wheel_3_joint"};
}

TEST(RobotHW, RejectsEmptyAndDuplicateJoints) {
  EXPECT_THROW(LoopbackRobotHW(std::vector<std::string>{}), std::invalid_argument);
  EXPECT_THROW(LoopbackRobotHW(std::vector<std::string>{"a", "a"}), std::invalid_argument);
}

TEST(RobotHW, UnknownJointHandleThrows) {
  LoopbackRobotHW hw(kJoints);
  EXPECT_THROW(hw.stateHandle("wheel_9_joint"), std::out_of_range);
  EXPECT_THROW(hw.velocityHandle("nope"), std::out_of_range);
}

TEST(LoopbackRobotHW, StateFollowsCommandOneCycleLater) {
  LoopbackRobotHW hw(kJoints);
  auto cmd = hw.velocityHandle("wheel_2_joint");
  const auto state = hw.stateHandle("wheel_2_joint");
  const double dt = 0.002;
  cmd.setCommand(3.0);
  hw.read(0.0, dt);  // nothing written yet
  EXPECT_DOUBLE_EQ(state.velocity(), 0.0);
  hw.write(0.0, dt);
  for (int i = 1; i <= 500; ++i) hw.read(i * dt, dt);
  EXPECT_DOUBLE_EQ(state.velocity(), 3.0);
  EXPECT_NEAR(state.position(), 3.0 * 500 * dt, 1e-9);
  // Other joints never moved.
  EXPECT_DOUBLE_EQ(hw.stateHandle("wheel_0_joint").position(), 0.0);
}

TEST(LoopbackRobotHW, NonFiniteCommandIsNotApplied) {
  LoopbackRobotHW hw(kJoints);
  auto cmd = hw.velocityHandle("wheel_1_joint");
  cmd.setCommand(std::numeric_limits<double>::quiet_NaN());
  hw.write(0.0, 0.002);
  hw.read(0.002, 0.002);
  EXPECT_DOUBLE_EQ(hw.stateHandle("wheel_1_joint").velocity(), 0.0);
  EXPECT_TRUE(std::isfinite(hw.stateHandle("wheel_1_joint").position()));
}

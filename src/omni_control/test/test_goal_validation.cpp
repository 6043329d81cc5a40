#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/command_mux.hpp"
#include "omni_control/goal_validation.hpp"

using namespace omni_control;

TEST(GoalValidation, DefaultWorkspaceAcceptsInsideRefusesOutside) {
  const Workspace ws = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0);
  EXPECT_EQ(checkGoal({0.4, 2.0, 0.0}, ws), "");
  EXPECT_EQ(checkGoal({0.7, 3.0, 1.0}, ws), "");  // the corner belongs to it
  const std::string far = checkGoal({1.0, 2.0, 0.0}, ws);
  EXPECT_NE(far.find("outside the workspace, 0.300 m beyond"), std::string::npos) << far;
  EXPECT_NE(checkGoal({0.0, 0.5, 0.0}, ws).find("outside"), std::string::npos);
  EXPECT_NE(checkGoal({NAN, 2.0, 0.0}, ws).find("non-finite"), std::string::npos);
  EXPECT_NE(checkGoal({0.0, 2.0, INFINITY}, ws).find("non-finite"), std::string::npos);
  EXPECT_NE(checkGoal({0.0, 2.0, 0.0}, Workspace{}).find("no workspace"), std::string::npos);
}

TEST(GoalValidation, MarginKeepsTheRobotAwayFromTheEdge) {
  const Workspace ws = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0, 0.1);
  EXPECT_EQ(checkGoal({0.59, 2.0, 0.0}, ws), "");
  const std::string near = checkGoal({0.65, 2.0, 0.0}, ws);
  EXPECT_NE(near.find("0.050 m from the workspace's edge; the margin is 0.100 m"), std::string::npos) << near;
  EXPECT_NEAR(ws.signedDistance({0.0, 2.0}), 0.7, 1e-12);
  EXPECT_NEAR(ws.signedDistance({0.0, 0.0}), -1.0, 1e-12);
}

TEST(GoalValidation, ConcavePolygon) {
  // An L shape: the notch is outside although inside the bounding box.
  const Workspace ws({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_TRUE(ws.contains({0.5, 1.5}));
  EXPECT_TRUE(ws.contains({1.5, 0.5}));
  EXPECT_FALSE(ws.contains({1.5, 1.5}));
  EXPECT_THROW(Workspace({{0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(Workspace({{0, 0}, {1, 1}, {2, 2}}), std::invalid_argument);  // no area
  EXPECT_THROW(Workspace({{0, 0}, {1, NAN}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(Workspace({{0, 0}, {1, 0}, {0, 1}}, -0.1), std::invalid_argument);
}

TEST(GoalValidation, QuaternionMustBeAUnitTurnAboutZ) {
  std::string why;
  auto pose = poseFromQuaternion(0.1, 2.0, 0.0, 0.0, 0.0, std::sin(0.4), std::cos(0.4), why);
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->yaw, 0.8, 1e-12);
  EXPECT_FALSE(poseFromQuaternion(0.1, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, why));  // rviz's "unset" quaternion
  EXPECT_NE(why.find("length 0.0000"), std::string::npos) << why;
  EXPECT_FALSE(poseFromQuaternion(0.1, NAN, 0.0, 0.0, 0.0, 0.0, 1.0, why));
  EXPECT_NE(why.find("non-finite"), std::string::npos);
  EXPECT_FALSE(poseFromQuaternion(0.1, 2.0, 0.0, std::sin(0.2), 0.0, 0.0, std::cos(0.2), why));
  EXPECT_NE(why.find("tilted 22.9 deg"), std::string::npos) << why;
}

// ---- command mux ----

TEST(CommandMux, TeleopOutranksTheFollowerAndEachTimesOut) {
  CommandMux mux({{"follower", 10, 0.25}, {"teleop", 100, 0.5}});
  const std::size_t follower = *mux.indexOf("follower"), teleop = *mux.indexOf("teleop");
  EXPECT_FALSE(mux.update(0.0));  // idle: silent
  mux.command(follower, {0.1, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(mux.update(0.0)->vx, 0.1, 0.0);
  mux.command(teleop, {0.0, 0.3, 0.0}, 0.01);
  mux.command(follower, {0.1, 0.0, 0.0}, 0.02);
  EXPECT_NEAR(mux.update(0.02)->vy, 0.3, 0.0);  // teleop wins though older
  EXPECT_FALSE(mux.update(0.04));               // and is passed on once, not repeated
  EXPECT_EQ(*mux.active(0.02), teleop);
  // Teleop silent for longer than its 0.5 s: the follower (still fresh) takes over.
  mux.command(follower, {0.1, 0.0, 0.0}, 0.5);
  EXPECT_EQ(*mux.active(0.5), teleop);
  EXPECT_EQ(*mux.active(0.52), follower);
  EXPECT_NEAR(mux.update(0.52)->vx, 0.1, 0.0);
  // Both quiet: exactly one zero, then nothing.
  const auto zero = mux.update(0.8);
  ASSERT_TRUE(zero);
  EXPECT_EQ(zero->vx, 0.0);
  EXPECT_EQ(zero->vy, 0.0);
  EXPECT_EQ(zero->wz, 0.0);
  EXPECT_FALSE(mux.update(0.82));
  EXPECT_FALSE(mux.update(5.0));
}

TEST(CommandMux, ReleaseAndBadCommands) {
  CommandMux mux({{"follower", 10, 0.25}, {"teleop", 100, 0.5}});
  EXPECT_FALSE(mux.command(0, {NAN, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(mux.command(0, {0.0, 0.0, INFINITY}, 0.0));
  EXPECT_FALSE(mux.command(7, {0.1, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(mux.update(0.0));  // nothing reached the output
  mux.command(0, {0.2, 0.0, 0.0}, 1.0);
  EXPECT_TRUE(mux.update(1.0));
  mux.release(0);
  const auto zero = mux.update(1.01);
  ASSERT_TRUE(zero);
  EXPECT_EQ(zero->vx, 0.0);
  EXPECT_FALSE(mux.update(1.02));
  // A stamp from the future (clock went back) does not count.
  mux.command(0, {0.2, 0.0, 0.0}, 9.0);
  EXPECT_FALSE(mux.active(2.0));
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}, {"a", 2, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"", 1, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"a", 1, 0.0}}), std::invalid_argument);
}

#include <stdexcept>

#include <gtest/gtest.h>

#include "omni_control/latency_matcher.hpp"

using omni_control::LatencyMatcher;

TEST(LatencyMatcher, PairsEachFrameWithTheCommandAfterItsFusedPose) {
  LatencyMatcher m;
  m.command(0.000);  // commanding
  m.frame(100, 0.010);
  m.fix(100, 0.0102);
  m.command(0.0105);  // an older step's command: before the fused pose, not this frame's
  m.fused(0.0108);
  m.command(0.0110);
  ASSERT_EQ(m.samples().size(), 1u);
  EXPECT_NEAR(m.samples()[0].total, 0.0010, 1e-9);
  EXPECT_NEAR(m.samples()[0].frame_to_fix, 0.0002, 1e-9);
  EXPECT_NEAR(m.samples()[0].fix_to_fused, 0.0006, 1e-9);
  EXPECT_NEAR(m.samples()[0].fused_to_command, 0.0002, 1e-9);
  // A fused pose from odometry before the next fix answers nothing.
  m.fused(0.020);
  m.command(0.0201);
  EXPECT_EQ(m.samples().size(), 1u);
}

TEST(LatencyMatcher, CountsOnlyWhileCommandingAndDropsFramesWithNoFix) {
  LatencyMatcher m(0.05, 0.5);
  m.frame(1, 0.0);  // no command yet: not counted
  m.fix(1, 0.001);
  m.fused(0.002);
  m.command(0.003);
  EXPECT_TRUE(m.samples().empty());
  m.frame(2, 0.03);   // the tracker drops it
  m.command(0.043);   // the 50 Hz steps go on
  m.frame(3, 0.063);
  m.fix(3, 0.064);
  m.fused(0.065);
  m.command(0.066);
  ASSERT_EQ(m.samples().size(), 1u);
  EXPECT_NEAR(m.samples()[0].total, 0.003, 1e-9);
  m.fix(2, 0.07);  // too late: its frame is gone
  m.fused(0.071);
  m.command(0.072);
  EXPECT_EQ(m.samples().size(), 1u);
  // A frame no command answers within the window is forgotten, not paired a goal later.
  m.frame(4, 0.09);
  m.fix(4, 0.091);
  m.fused(0.092);
  m.command(5.0);
  EXPECT_EQ(m.samples().size(), 1u);
  EXPECT_THROW(LatencyMatcher(0.0, 1.0), std::invalid_argument);
}

TEST(LatencyMatcher, Summary) {
  EXPECT_EQ(LatencyMatcher::summary({}), "no samples");
  EXPECT_EQ(LatencyMatcher::summary({0.004, 0.001, 0.002, 0.003}), "median 2.50, p90 4.00, p99 4.00, max 4.00 ms");
}

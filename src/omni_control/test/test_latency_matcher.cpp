#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "omni_control/latency_matcher.hpp"

using omni_control::LatencyMatcher;

TEST(LatencyMatcher, PairsEachFrameWithTheCommandAfterItsFusedPose) {
  LatencyMatcher m;
  m.command(0.000);  // commanding
  m.fused(90, 0.009);  // on the odometry stamped 90
  m.frame(100, 0.010);
  m.fix(100, 0.0102);
  m.command(0.0105);  // an older step's command: before the fused pose, not this frame's
  m.fused(90, 0.0108);  // the fix's, after the odometry stamped 90 had one of its own
  m.command(0.0110);
  ASSERT_EQ(m.samples().size(), 1u);
  EXPECT_NEAR(m.samples()[0].total, 0.0010, 1e-9);
  EXPECT_NEAR(m.samples()[0].frame_to_fix, 0.0002, 1e-9);
  EXPECT_NEAR(m.samples()[0].frame_to_fused, 0.0008, 1e-9);
  EXPECT_NEAR(m.samples()[0].fused_to_command, 0.0002, 1e-9);
  // A fused pose from odometry before the next fix answers nothing.
  m.fused(110, 0.020);
  m.command(0.0201);
  EXPECT_EQ(m.samples().size(), 1u);
}

TEST(LatencyMatcher, CountsOnlyWhileCommandingAndDropsFramesWithNoFix) {
  LatencyMatcher m(0.05, 0.5);
  m.fused(0, 0.0);
  m.frame(1, 0.0);  // no command yet: not counted
  m.fix(1, 0.001);
  m.fused(0, 0.002);
  m.command(0.003);
  EXPECT_TRUE(m.samples().empty());
  m.frame(2, 0.03);   // the tracker drops it
  m.command(0.043);   // the 50 Hz steps go on
  m.fused(2, 0.061);
  m.frame(3, 0.063);
  m.fix(3, 0.064);
  m.fused(2, 0.065);
  m.command(0.066);
  ASSERT_EQ(m.samples().size(), 1u);
  EXPECT_NEAR(m.samples()[0].total, 0.003, 1e-9);
  m.fix(2, 0.07);  // too late: its frame is gone
  m.fused(2, 0.071);
  m.command(0.072);
  EXPECT_EQ(m.samples().size(), 1u);
  // A frame no command answers within the window is forgotten, not paired a goal later.
  m.fused(3, 0.089);
  m.frame(4, 0.09);
  m.fix(4, 0.091);
  m.fused(3, 0.092);
  m.command(5.0);
  EXPECT_EQ(m.samples().size(), 1u);
  EXPECT_EQ(m.unanswered(), 1u);
  EXPECT_THROW(LatencyMatcher(0.0, 1.0), std::invalid_argument);
}

TEST(LatencyMatcher, AFusedPoseThatOvertakesItsFixStillAnswersIt) {
  LatencyMatcher m;
  m.command(0.000);
  m.fused(80, 0.005);   // on the odometry stamped 80
  m.frame(100, 0.010);
  m.fused(80, 0.0104);  // on the fix stamped 100: here before the fix itself
  m.fix(100, 0.0106);
  m.command(0.0108);
  ASSERT_EQ(m.samples().size(), 1u);
  EXPECT_NEAR(m.samples()[0].total, 0.0008, 1e-9);
  EXPECT_NEAR(m.samples()[0].frame_to_fused, 0.0004, 1e-9);
  EXPECT_NEAR(m.samples()[0].fused_to_command, 0.0004, 1e-9);
  // The next odometry's fused pose (stamp 120) answers no fix; a fix whose frame was not
  // followed (stamp 133) takes its own early fused pose, which then answers nothing later.
  m.fused(120, 0.025);
  m.fused(120, 0.0333);
  m.fix(133, 0.0334);
  m.frame(166, 0.043);
  m.fix(166, 0.0432);
  m.fused(160, 0.0435);  // on the odometry stamped 160
  m.fused(160, 0.0437);  // on the fix stamped 166
  m.command(0.0440);
  ASSERT_EQ(m.samples().size(), 2u);
  EXPECT_NEAR(m.samples()[1].frame_to_fused, 0.0007, 1e-9);
}

TEST(LatencyMatcher, MessagesHandedOverInAnyOrderPairTheSame) {
  // The same frame, its parts arriving in three orders: the frame's time is the earliest
  // arrival, and the command is the first after the fused pose, even one seen before the fix.
  struct Order {
    double info, fix, fused, command;
  };
  for (const Order o : {Order{0.0100, 0.0102, 0.0104, 0.0106}, Order{0.0103, 0.0100, 0.0101, 0.0102},
                        Order{0.0100, 0.0105, 0.0102, 0.0103}}) {
    LatencyMatcher m;
    m.command(0.000);
    m.fused(80, 0.005);  // on the odometry stamped 80
    m.command(0.0099);   // that odometry's step
    // Deliver the four in the order of their times.
    std::vector<std::pair<double, int>> events{{o.info, 0}, {o.fix, 1}, {o.fused, 2}, {o.command, 3}};
    std::sort(events.begin(), events.end());
    for (const auto& [t, what] : events) {
      if (what == 0) m.frame(100, t);
      if (what == 1) m.fix(100, t);
      if (what == 2) m.fused(80, t);  // on the fix stamped 100: the odometry's stamp again
      if (what == 3) m.command(t);
    }
    m.command(0.030);  // the next step's: not the answer
    ASSERT_EQ(m.samples().size(), 1u) << o.info << " " << o.fix;
    const auto& s = m.samples()[0];
    const double t0 = std::min({o.info, o.fix, o.fused});
    EXPECT_NEAR(s.total, o.command - t0, 1e-9);
    EXPECT_NEAR(s.frame_to_fix, o.fix - t0, 1e-9);
    EXPECT_NEAR(s.fused_to_command, o.command - o.fused, 1e-9);
    EXPECT_EQ(s.stamp_ns, 100);
    EXPECT_EQ(m.unanswered(), 0u);
  }
}

TEST(LatencyMatcher, Summary) {
  EXPECT_EQ(LatencyMatcher::summary({}), "no samples");
  EXPECT_EQ(LatencyMatcher::summary({0.004, 0.001, 0.002, 0.003}), "median 2.50, p90 4.00, p99 4.00, max 4.00 ms");
}

#include <gtest/gtest.h>

#include "omni_hw/loop_timing.hpp"

using omni_hw::LoopTimingStats;
using omni_hw::MonotonicRate;

TEST(LoopTimingStats, QuantilesOfKnownSamples) {
  LoopTimingStats stats(0.002, 100);
  // Periods 1.0 ms ... 3.0 ms in even steps: jitter spans 0 ... 1 ms.
  for (int i = 0; i <= 20; ++i) stats.addCycle(0.001 + i * 0.0001, 0.0001);
  EXPECT_EQ(stats.samples(), 21u);
  EXPECT_NEAR(stats.periodQuantile(0.5), 0.002, 1e-12);
  EXPECT_NEAR(stats.periodQuantile(1.0), 0.003, 1e-12);
  EXPECT_NEAR(stats.jitterQuantile(0.0), 0.0, 1e-12);
  EXPECT_NEAR(stats.jitterQuantile(1.0), 0.001, 1e-12);
  EXPECT_EQ(stats.overruns(), 0u);
}

TEST(LoopTimingStats, CountsOverrunsAndSlidesWindow) {
  LoopTimingStats stats(0.002, 10);
  stats.addCycle(0.002, 0.0025);  // work longer than the period
  stats.addCycle(0.0045, 0.0001);  // woke more than a period late
  EXPECT_EQ(stats.overruns(), 2u);
  for (int i = 0; i < 10; ++i) stats.addCycle(0.002, 0.0001);
  // The window only holds the last ten, all nominal.
  EXPECT_EQ(stats.samples(), 10u);
  EXPECT_NEAR(stats.jitterQuantile(1.0), 0.0, 1e-12);
  EXPECT_EQ(stats.cycles(), 12u);
}

TEST(LoopTimingStats, EmptyIsZeroAndBadPeriodThrows) {
  LoopTimingStats stats(0.002);
  EXPECT_EQ(stats.periodQuantile(0.99), 0.0);
  EXPECT_THROW(LoopTimingStats(0.0), std::invalid_argument);
}

TEST(MonotonicRate, RejectsBadFrequency) {
  EXPECT_THROW(MonotonicRate(0.0), std::invalid_argument);
  EXPECT_THROW(MonotonicRate(-5.0), std::invalid_argument);
}

TEST(MonotonicRate, AverageRateHoldsOverManyCycles) {
  // Absolute deadlines: the mean period stays at nominal even on a loaded machine,
  // because one late wake-up shortens the next sleep instead of shifting the schedule.
  MonotonicRate rate(500.0);
  const double start = omni_hw::monotonicNow();
  const int cycles = 250;
  for (int i = 0; i < cycles; ++i) rate.sleep();
  const double mean = (omni_hw::monotonicNow() - start) / cycles;
  EXPECT_NEAR(mean, 0.002, 0.0004);
}

TEST(MonotonicRate, RestartsScheduleAfterLongStall) {
  MonotonicRate rate(1000.0);
  rate.sleep();
  const double stall_until = omni_hw::monotonicNow() + 0.02;
  while (omni_hw::monotonicNow() < stall_until) {
  }
  rate.sleep();
  EXPECT_EQ(rate.overruns(), 1u);
  // No burst of zero-length periods to catch up: the next period is a normal one.
  const double next = rate.sleep();
  EXPECT_GT(next, 0.0005);
}

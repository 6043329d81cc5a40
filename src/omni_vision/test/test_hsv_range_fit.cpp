// HSV ranges from a ball's pixels: they hold the pixels with their margins, stop half-way to
// another ball's hue, wrap through 0, stay above the floor's saturation, and refuse a ball the
// floor or another ball cannot be told from.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "omni_vision/hsv_range_fit.hpp"

using namespace omni_vision;

namespace {

// Pixels of hue `hue` +- `spread` (uniform), saturation sat +- 10, value from val_lo to 255.
std::vector<HsvPixel> ballPixels(double hue, double spread, double sat, double val_lo, int n = 2000) {
  cv::RNG rng(7);
  std::vector<HsvPixel> out;
  for (int i = 0; i < n; ++i) {
    double h = hue + rng.uniform(-spread, spread);
    h = h < 0 ? h + 360 : (h >= 360 ? h - 360 : h);
    out.push_back({static_cast<float>(h), static_cast<float>(std::min(255.0, sat + rng.uniform(-10.0, 10.0))),
                   static_cast<float>(rng.uniform(val_lo, 255.0))});
  }
  return out;
}

FloorColours floorOf(double hue, double sat, int frames = 10, int per_frame = 5000) {
  FloorColours f;
  cv::RNG rng(3);
  for (int k = 0; k < frames; ++k) {
    for (int i = 0; i < per_frame; ++i)
      f.add({static_cast<float>(hue + rng.uniform(-5.0, 5.0)), static_cast<float>(rng.uniform(sat - 20, sat)),
             static_cast<float>(rng.uniform(100.0, 200.0))});
    f.addFrame();
  }
  return f;
}

}  // namespace

TEST(HsvRangeFit, StatisticsOfTheBallsPixels) {
  const BallColourStats s = ballColourStats(ballPixels(200.0, 4.0, 230.0, 90.0));
  EXPECT_EQ(s.samples, 2000u);
  EXPECT_NEAR(s.hue_mean, 200.0, 0.3);
  EXPECT_NEAR(s.hue_sigma, 4.0 / std::sqrt(3.0), 0.1);  // uniform
  EXPECT_NEAR(s.hue_extent, 4.0, 0.1);
  EXPECT_NEAR(s.sat_low, 220.0, 0.5);
  EXPECT_NEAR(s.val_low, 90.0, 2.0);
  // Round 0: a red ball's mean is not 180.
  EXPECT_NEAR(std::abs(hueDifference(ballColourStats(ballPixels(358.0, 5.0, 200, 90)).hue_mean, 358.0)), 0.0, 0.5);
  EXPECT_THROW(ballColourStats({}), std::invalid_argument);
}

TEST(HsvRangeFit, TheRangeHoldsTheBallWithMargins) {
  const std::vector<HsvPixel> px = ballPixels(200.0, 4.0, 230.0, 90.0);
  const RangeFit f = fitHsvRange(ballColourStats(px), {}, floorOf(35.0, 60.0));
  ASSERT_TRUE(f.ok) << f.reason;
  // 4 deg extent + max(3 sigma = 6.9, 10) deg.
  EXPECT_NEAR(f.range.hue_min, 200.0 - 4.0 - 10.0, 0.5);
  EXPECT_NEAR(f.range.hue_max, 200.0 + 4.0 + 10.0, 0.5);
  EXPECT_NEAR(f.range.sat_min, 220 - 0.3 * 220, 1.0);  // the fraction is more than 3 sigma (17)
  EXPECT_EQ(f.range.val_min, 45);                      // half the darkest
  EXPECT_EQ(f.range.sat_max, 255);
  EXPECT_EQ(f.range.val_max, 255);
  for (const HsvPixel& p : px) EXPECT_TRUE(f.range.contains(p.hue, p.sat, p.val));
  EXPECT_DOUBLE_EQ(f.hue_gap, 360.0);
  EXPECT_EQ(f.floor_sat, 0);  // the floor's hue is far
}

TEST(HsvRangeFit, AnotherBallsHueStopsTheRangeHalfWay) {
  const BallColourStats s = ballColourStats(ballPixels(200.0, 4.0, 230.0, 90.0));
  const RangeFit f = fitHsvRange(s, {216.0, 100.0}, FloorColours{});
  ASSERT_TRUE(f.ok) << f.reason;
  // 14 deg each side alone; 8 with a ball at 16 deg.
  EXPECT_NEAR(f.range.hue_max, 200.0 + 8.0, 0.3);
  EXPECT_NEAR(f.range.hue_min, 200.0 - 8.0, 0.3);
  EXPECT_NEAR(f.hue_gap, 8.0, 0.3);
  EXPECT_EQ(f.same_hue_balls, 0);
  // Half-way to a ball of nearly this hue is inside the ball's own hues: it cannot be kept out,
  // and it does not narrow the range.
  const RangeFit near = fitHsvRange(s, {209.0}, FloorColours{});
  ASSERT_TRUE(near.ok);
  EXPECT_EQ(near.same_hue_balls, 1);
  EXPECT_NEAR(near.range.hue_max, 200.0 + 4.0 + 10.0, 0.5);
  EXPECT_DOUBLE_EQ(near.hue_gap, 360.0);
}

TEST(HsvRangeFit, RedWrapsThroughZero) {
  const RangeFit f = fitHsvRange(ballColourStats(ballPixels(2.0, 3.0, 230.0, 90.0)), {}, FloorColours{});
  ASSERT_TRUE(f.ok);
  EXPECT_GT(f.range.hue_min, f.range.hue_max);
  EXPECT_TRUE(f.range.contains(359.0, 230, 200));
  EXPECT_TRUE(f.range.contains(4.0, 230, 200));
  EXPECT_FALSE(f.range.contains(180.0, 230, 200));
}

TEST(HsvRangeFit, TheFloorsSaturationIsKeptOut) {
  // An orange ball on a floor of its hue, less saturated.
  const BallColourStats s = ballColourStats(ballPixels(35.0, 3.0, 200.0, 90.0));
  const RangeFit f = fitHsvRange(s, {}, floorOf(35.0, 150.0));
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.floor_sat, 152);  // the bin edge above 150
  EXPECT_EQ(f.range.sat_min, 160);
  EXPECT_LT(f.sat_from_ball, f.range.sat_min);
  // As saturated as the ball: refused.
  const RangeFit same = fitHsvRange(s, {}, floorOf(35.0, 205.0));
  EXPECT_FALSE(same.ok);
  EXPECT_NE(same.reason.find("the floor has this ball's colour"), std::string::npos) << same.reason;
}

TEST(HsvRangeFit, FloorSaturationCountsPixelsAFrame) {
  FloorColours f;
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 100; ++i) f.add({100.0f, 50.0f, 150.0f});
    f.add({100.0f, 120.0f, 150.0f});  // one pixel a frame this saturated
    f.addFrame();
  }
  EXPECT_EQ(f.frames(), 4u);
  EXPECT_EQ(f.saturationAbove(90.0, 110.0, 40, 0.5), 124);
  EXPECT_EQ(f.saturationAbove(90.0, 110.0, 40, 2.0), 52);
  EXPECT_EQ(f.saturationAbove(90.0, 110.0, 160, 0.5), 0);  // darker than val_min
  EXPECT_EQ(f.saturationAbove(200.0, 220.0, 40, 0.5), 0);  // another hue
}

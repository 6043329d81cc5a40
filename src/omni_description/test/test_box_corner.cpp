#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "omni_description/box_corner.hpp"

using omni_description::boxCorner;

TEST(BoxCorner, BitIPicksTheUpperBoundOnAxisI) {
  const Eigen::Vector3d lo(-1.0, 2.0, 0.5), hi(3.0, 4.0, 0.75);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c = boxCorner(lo, hi, k);
    EXPECT_EQ(c.x(), (k & 1) ? hi.x() : lo.x()) << k;
    EXPECT_EQ(c.y(), (k & 2) ? hi.y() : lo.y()) << k;
    EXPECT_EQ(c.z(), (k & 4) ? hi.z() : lo.z()) << k;
  }
  EXPECT_EQ(boxCorner(lo, hi, 0), lo);
  EXPECT_EQ(boxCorner(lo, hi, 7), hi);
}

TEST(BoxCorner, EveryCornerOnceInAnyDimensionAndScalar) {
  // Integer bins (the tracker's colour table): 8 distinct corners.
  std::set<std::tuple<int, int, int>> seen;
  const Eigen::Vector3i lo(248, 0, 8), hi(255, 7, 15);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3i c = boxCorner(lo, hi, k);
    seen.emplace(c[0], c[1], c[2]);
  }
  EXPECT_EQ(seen.size(), 8u);
  EXPECT_EQ(seen.count({255, 7, 8}), 1u);  // k = 0b011
  // An image rectangle: 4 corners, u on bit 0, v on bit 1.
  const Eigen::Vector2d a(0.0, 0.0), b(319.0, 239.0);
  EXPECT_EQ(boxCorner(a, b, 0b01), Eigen::Vector2d(319.0, 0.0));
  EXPECT_EQ(boxCorner(a, b, 0b10), Eigen::Vector2d(0.0, 239.0));
  EXPECT_EQ(boxCorner(a, b, 0b11), b);
}

// Corners of an axis-aligned box (ROS-free, header only): the tracker's colour bins, the
// camera's image outline and the simulated camera's bounding boxes all walk them. Here, below
// both the vision and the simulation packages, so that each can use it.
#pragma once

#include <Eigen/Core>

namespace omni_description {

// Corner `k` (0 .. 2^N - 1) of the box [lo, hi]: bit i of `k` takes hi on axis i, else lo.
// Bits rather than a fixed list, so that callers of any dimension share one order.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, N, 1> boxCorner(const Eigen::Matrix<Scalar, N, 1>& lo, const Eigen::Matrix<Scalar, N, 1>& hi,
                                      int k) {
  Eigen::Matrix<Scalar, N, 1> corner;
  for (int i = 0; i < N; ++i) corner[i] = ((k >> i) & 1) ? hi[i] : lo[i];
  return corner;
}

}  // namespace omni_description

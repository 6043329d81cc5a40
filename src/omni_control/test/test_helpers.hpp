// The default robot (omni.urdf's), built by hand for core tests (test_kinematics
// checks that the URDF gives the same).
#pragma once

#include <vector>

#include "omni_control/kinematics.hpp"

namespace omni_control::test {

constexpr double kL = 0.15;       // centre-to-wheel distance (m)
constexpr double kRadius = 0.05;  // wheel radius (m)

inline std::vector<WheelGeometry> paperWheels() {
  // Wheel i at p_i, driving counter-clockwise (d = ẑ × p̂): eq. 1 order and signs.
  return {{"wheel_0_joint", {0.0, -kL}, {1.0, 0.0}, kRadius},
          {"wheel_1_joint", {0.0, kL}, {-1.0, 0.0}, kRadius},
          {"wheel_2_joint", {-kL, 0.0}, {0.0, -1.0}, kRadius},
          {"wheel_3_joint", {kL, 0.0}, {0.0, 1.0}, kRadius}};
}

}  // namespace omni_control::test

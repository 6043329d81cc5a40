// The default robot (omni.urdf's) as the physics sees it, built by hand for core
// tests; omni_description's URDF test checks that the URDF gives the same model.
#pragma once

#include <cmath>

#include "omni_sim/omni_physics.hpp"

namespace omni_sim::test {

inline SimRobotModel defaultModel() {
  SimRobotModel m;
  m.mass = 4.0;
  m.com = {0.0, 0.0, 0.07};
  m.inertia = Eigen::Vector3d(0.035, 0.035, 0.06).asDiagonal();
  const double l = 0.15, r = 0.05;
  const double yaw[4] = {-M_PI / 2, M_PI / 2, M_PI, 0.0};
  for (int i = 0; i < 4; ++i) {
    SimWheel w;
    w.joint_name = "wheel_" + std::to_string(i) + "_joint";
    w.hub = {l * std::cos(yaw[i]), l * std::sin(yaw[i]), r};
    w.axle = {-std::cos(yaw[i]), -std::sin(yaw[i]), 0.0};  // radially inward
    w.radius = r;
    w.axle_inertia = 0.25 * r * r / 2.0;
    m.wheels.push_back(w);
  }
  return m;
}

// Joint speeds (rad/s) for a body twist, by the paper's eq. 1 written out.
inline std::vector<double> paperJointSpeeds(double vx, double vy, double wz) {
  const double l = 0.15, r = 0.05;
  return {(vx + l * wz) / r, (-vx + l * wz) / r, (-vy + l * wz) / r, (vy + l * wz) / r};
}

}  // namespace omni_sim::test

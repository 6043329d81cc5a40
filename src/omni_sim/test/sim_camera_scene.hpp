// The seed camera and the robot of omni.urdf as the simulated camera's tests and benchmarks
// draw them (built by hand: these tests read no URDF).
#pragma once

#include "omni_sim/sim_camera_renderer.hpp"

namespace omni_sim::test {

// The seed camera, scaled: 1 = 320×240, 2 = 640×480.
inline SimCameraIntrinsics seedCamera(int scale = 1) {
  SimCameraIntrinsics in;
  in.width = 320 * scale;
  in.height = 240 * scale;
  in.K = cv::Matx33d(343.0 * scale, 0.0, 160.0 * scale, 0.0, 343.0 * scale, 120.0 * scale, 0.0, 0.0, 1.0);
  return in;
}

// The two 40 mm balls 0.20 m up, the green 0.12 m ahead of the blue.
inline SimRobotScene omniRobot() {
  SimRobotScene robot;
  SimBall blue, green;
  blue.centre = Eigen::Vector3d(0.0, 0.0, 0.20);
  blue.rgb = Eigen::Vector3d(0.0, 0.2, 1.0);
  green.centre = Eigen::Vector3d(0.12, 0.0, 0.20);
  green.rgb = Eigen::Vector3d(0.0, 0.8, 0.1);
  robot.markers = {blue, green};
  return robot;
}

}  // namespace omni_sim::test

// The check of the camera's extrinsics against the wheel odometry (ROS-free): the robot drives a
// known shape under camera guidance, and the camera's track of it is compared with the
// odometry's.
//
// A camera that believes a wrong tilt maps the floor through the wrong plane: distances far
// from the camera stretch against near ones (at the seed camera, 1 deg of tilt stretches a
// 0.8 m square by about 4 % in depth against its width). Guided by that camera the robot drives
// the distorted shape, and the odometry, blind to the camera, records it. Re-casting the
// camera's track through the believed pixels with the tilt changed by d, and fitting it to the
// odometry's with a similarity (rotation, translation, one scale), the d that fits best is the
// tilt error. The scale is not judged: an error in the camera height and one in the mean wheel
// radius both scale a track uniformly, and cannot be told apart here.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "omni_vision/camera_model.hpp"

namespace omni_vision {

struct TiltCheck {
  double tilt_error_deg = 0.0;  // the true tilt minus the believed one, as the odometry sees it
  double shape_rms = 0.0;       // m: the camera's track against the odometry's, similarity-fitted, believed tilt
  double corrected_rms = 0.0;   // m: the same with the tilt corrected
  double scale = 1.0;           // odometry length over the corrected camera's (reported, not judged)
  std::size_t samples = 0;
};

// `camera_xy` (world, the tracked positions of a marker at `marker_height` above the floor, as
// the believed camera cast them) and `odom_xy` (odom frame) at the same instants. The tilt error
// is searched within +-search_deg. Throws std::invalid_argument for fewer than 10 pairs, unequal
// counts, non-finite values, a track narrower than 0.1 m across either of its principal axes,
// points the believed camera cannot see, or a bad search range.
TiltCheck checkTiltAgainstOdometry(const CameraModel& believed, double marker_height,
                                   const std::vector<Eigen::Vector2d>& camera_xy,
                                   const std::vector<Eigen::Vector2d>& odom_xy, double search_deg = 5.0);

// The camera's track as a camera whose tilt is the believed one plus `tilt_change` (rad) would
// have cast it: through the same pixels onto the plane at `marker_height`. A point whose ray
// misses the plane comes back NaN.
std::vector<Eigen::Vector2d> recastWithTilt(const CameraModel& believed, double marker_height,
                                            const std::vector<Eigen::Vector2d>& camera_xy, double tilt_change);

}  // namespace omni_vision

// Exact pinhole camera model with lens distortion (ROS-free): pixel rays meet the plane
// of a marker's centre, z = marker height, in the world frame.
//
// This replaces the paper's eq. 3-7, which has two errors (SEED_NOTES.md): it meets the
// floor instead of the marker's plane, and scales x by the horizontal distance instead of
// the depth along the optical axis. paperPixelToWorld() keeps the paper's formula, only
// to measure how wrong it is.
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace omni_vision {

struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  cv::Matx33d K = cv::Matx33d::eye();
  std::vector<double> D;  // OpenCV order (plumb_bob: k1 k2 p1 p2 k3), may be empty
};

// The stack's camera pose convention: the focal point at (0, 0, height)
// above the world origin, rotated about world x only, the optical axis `tilt` (rad) from
// the downward vertical. Returns the pose of camera_optical_frame in world.
Eigen::Isometry3d worldFromOptical(double height, double tilt);
// camera_link (x along the optical axis, y left, z up) relative to camera_optical_frame.
Eigen::Isometry3d opticalFromLink();

class CameraModel {
 public:
  // Throws std::invalid_argument for a bad size or focal length.
  CameraModel(CameraIntrinsics intrinsics, const Eigen::Isometry3d& world_from_optical);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const Eigen::Isometry3d& worldFromOptical() const { return world_from_optical_; }

  // Undistorted ray through an image pixel, in world (unit length).
  Eigen::Vector3d rayInWorld(const cv::Point2d& pixel) const;
  // Where the ray through `pixel` meets the plane z = plane_z in world; false when it
  // runs parallel to the plane or meets it behind the camera.
  bool pixelToPlane(const cv::Point2d& pixel, double plane_z, Eigen::Vector3d& world) const;
  // d(world x, y)/d(pixel u, v) on the plane z = plane_z, by central differences.
  Eigen::Matrix2d planeJacobian(const cv::Point2d& pixel, double plane_z) const;
  // Projection of a world point into the image (with distortion), via cv::projectPoints.
  cv::Point2d worldToPixel(const Eigen::Vector3d& world) const;
  // Image radius (px) of a sphere of `radius` centred at `world`, to first order.
  double sphereRadiusPx(const Eigen::Vector3d& world, double radius) const;

 private:
  CameraIntrinsics intrinsics_;
  Eigen::Isometry3d world_from_optical_;
  cv::Mat K_, D_;
  bool distorted_ = false;
};

// What the camera sees of a horizontal plane: the outline, on z = plane_z in world, of the
// image border inset by `inset_px`, sampled every `step_px` pixels along it (curved edges of a
// distorted lens are followed to that resolution) and cast onto the plane. A ray that misses
// the plane (the horizon is in view) or meets it further than `max_range` (m, horizontal, from
// the point below the focal point) stops at max_range along its azimuth. Returns world (x, y)
// vertices, counter-clockwise, without collinear ones. Throws std::invalid_argument for an
// inset that leaves no image, a plane not below the camera, or a non-positive range or step.
std::vector<Eigen::Vector2d> floorFootprint(const CameraModel& camera, double plane_z, double inset_px = 0.0,
                                            double max_range = 10.0, double step_px = 8.0);

// The paper's eq. 3-7 (image origin at the centre, X' right, Y' up, f in pixels, camera
// height h_c, tilt from the vertical): y = h_c tan(tilt + atan(Y'/f)), x = y tan(atan(X'/f)).
// Only for measuring its error; never used for the pose.
Eigen::Vector2d paperPixelToWorld(const cv::Point2d& pixel, double f, double cx, double cy,
                                  double camera_height, double tilt);

}  // namespace omni_vision

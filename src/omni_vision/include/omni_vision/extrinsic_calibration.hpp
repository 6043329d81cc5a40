// Extrinsic calibration of the fixed camera (ROS-free): the camera pose in world from floor
// points whose world coordinates were measured (z = 0) and whose pixels were picked in a frame.
//
// The stack models the camera so: the focal point at (0, 0, h), rotated
// about world x only, the optical axis `tilt` from the downward vertical. A real camera is never
// mounted exactly so; the estimate therefore reports the full pose and how far it is from that
// ideal (yaw of the optical axis about world z, roll about the optical axis, x/y offset of the
// focal point from the world origin), so that the user can decide whether the ideal model is good
// enough or the mount needs adjusting.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace omni_vision {

// The camera pose in world, decomposed for the stack's camera model.
//
// The rotation of camera_optical_frame in world is written exactly as
//   R = Rz(yaw) * R_ideal(tilt) * Rz(roll)
// where R_ideal(tilt) is the stack's ideal camera (columns x_opt = (1, 0, 0),
// y_opt = (0, -cos tilt, -sin tilt), z_opt = (0, sin tilt, -cos tilt)), Rz(yaw) turns about world
// z (positive: counter-clockwise seen from above, so the optical axis swings from +y towards -x)
// and Rz(roll) turns about the optical axis (positive: the camera's x axis turns towards its y
// axis, i.e. clockwise as seen from behind the camera; the scene then turns counter-clockwise in
// the image). The ideal camera has yaw = roll = 0 and camera_x = camera_y = 0.
struct ExtrinsicEstimate {
  cv::Vec3d position;          // focal point in world (m)
  cv::Matx33d world_R_optical;  // columns: the optical frame's axes in world
  double camera_height = 0.0;  // position z (m)
  double tilt_deg = 0.0;       // optical axis from the downward vertical
  double yaw_deg = 0.0;        // see above; 0 when the camera looks straight down (undefined)
  double roll_deg = 0.0;       // see above
  // Angle of the rotation between the estimate and the ideal camera at the same tilt: the single
  // number for "how far from rotating about world x only".
  double residual_rotation_deg = 0.0;
  double reprojection_rms_px = 0.0;
  double reprojection_max_px = 0.0;
  std::size_t num_points = 0;
  // solvePnP's world -> optical transform (x_optical = R(rvec) x_world + tvec).
  cv::Vec3d rvec, tvec;

  double cameraX() const { return position[0]; }
  double cameraY() const { return position[1]; }
};

// Estimates the camera pose from N >= 4 floor points (world x, y in metres; z = 0) and their
// pixels, for a camera with matrix K and distortion D (OpenCV order, may be empty). Uses
// cv::solvePnPGeneric with SOLVEPNP_IPPE (planar) and refines with Levenberg-Marquardt.
// Throws std::invalid_argument, with a message saying what is wrong, for: fewer than 4 points,
// different counts, non-finite values, a bad K or D, coincident or collinear world points (or
// pixels), world points that fit only when mirrored (x or y measured the wrong way, axes not
// right-handed, as the stack's world frame), and a best fit that puts the camera below the floor
// or the points behind it (points mismatched to pixels).
ExtrinsicEstimate estimateExtrinsics(const std::vector<cv::Point2d>& world_xy,
                                     const std::vector<cv::Point2d>& pixels, const cv::Matx33d& K,
                                     const std::vector<double>& D = {});

// The rotation of the ideal camera (rotated about world x only) at `tilt_rad`.
cv::Matx33d idealWorldROptical(double tilt_rad);

// The extrinsics YAML, readable by rosparam (plain YAML, no OpenCV header) and cv::FileStorage:
// camera_height, camera_tilt_deg (the keys the stack reads), then camera_yaw_deg,
// camera_roll_deg, camera_x, camera_y, reprojection_rms_px (information). `comment`, if not
// empty, is written as a leading comment (one '#' line per line). Throws std::runtime_error
// when the file cannot be written.
std::string extrinsicsYaml(const ExtrinsicEstimate& estimate, const std::string& comment = "");
void writeExtrinsicsYaml(const std::string& path, const ExtrinsicEstimate& estimate,
                         const std::string& comment = "");

// A human-readable multi-line summary of the estimate.
std::string describeExtrinsics(const ExtrinsicEstimate& estimate);

// One measured floor point: world (x, y) in metres (z = 0) and its pixel (u, v).
struct FloorPoint {
  cv::Point2d world;
  cv::Point2d pixel;
};

// Reads a points file:
//   points:
//     - {world: [x, y], pixel: [u, v]}
//     - ...
// (world may also be [x, y, 0]). Throws std::runtime_error naming the file and the entry when it
// cannot be read or an entry is malformed; the geometry is checked by estimateExtrinsics().
std::vector<FloorPoint> readFloorPoints(const std::string& path);

// Opens a plain YAML file with cv::FileStorage, which by itself only reads YAML that starts with
// OpenCV's "%YAML:1.0" header: the header is added in memory when missing. Throws
// std::runtime_error when the file cannot be read or parsed.
cv::FileStorage openYaml(const std::string& path);

}  // namespace omni_vision

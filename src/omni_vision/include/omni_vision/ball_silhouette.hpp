// Where a ball is, from its silhouette (ROS-free): the centre of the area the ball covers in
// the image, and the sphere's centre from it under perspective.
//
// A centroid weighted by colour strength leans toward the ball's lit side wherever the ball's
// edge is brighter there than the background. Here the ball's colour signal (its colour along
// what sets it apart from the local background, so that brighter or darker background and
// white highlights add nothing) is fitted by a model of the silhouette: the share of each pixel
// inside the ellipse the sphere makes in the image, times a smooth shading (a plane plus a dome,
// as a Lambertian sphere lit from any side has). The shading is solved for, not assumed, so the
// centre comes from where the edge is, whatever the light.
//
// The silhouette of a sphere seen by a pinhole camera is an ellipse whose centre lies farther
// from the image centre than the projection of the sphere's centre; sphereCentreOnPlane undoes
// that offset exactly, with the sphere's radius and the height of its centre.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"

namespace omni_vision {

// px beyond the thresholded pixels that may still hold part of the ball (its anti-aliased or
// blurred edge), and out to which the background is read.
constexpr int kSilhouetteEdgeReach = 2;
constexpr int kSilhouetteReach = 4;

struct SilhouetteCentroid {
  cv::Point2d centre;  // image coordinates (pixel centres at integers)
  double area = 0.0;   // px, the fitted ellipse's area
  double contrast = 0.0;  // the fitted shading at the centre, over the background
  double residual = 0.0;  // RMS of the fit's residual, in the same units
};

// The ellipse a sphere of `radius` centred at `world` makes in the image (pinhole, pixels of
// the focal length fx; a distorted lens bends it a little, which this ignores).
struct SilhouetteShape {
  double semi_major = 0.0, semi_minor = 0.0;   // px
  Eigen::Vector2d major_axis{1.0, 0.0};        // unit, along the line from the image centre
};
SilhouetteShape silhouetteShape(const CameraModel& camera, const Eigen::Vector3d& world, double radius);

// The centre of a ball's silhouette of known `shape`, fitted to the pixels from `start`.
// `member` (CV_8U, non-zero on the ball's thresholded pixels) is a patch of `bgr` at `origin`;
// it should reach kSilhouetteReach px beyond the ball on every side the image allows: the
// pixels up to kSilhouetteEdgeReach + 1 out are fitted, those beyond are the background. False
// when there is too little of a ball, a ball of the background's colour, a blurred image (its
// edge explained better by a Gaussian of 1 px than of 0.4 px: the model of the background
// behind the edge does not hold there), or no fit within 1.5 px of `start`.
bool fitSilhouette(const cv::Mat& bgr, const cv::Mat& member, const cv::Point& origin, const SilhouetteShape& shape,
                   const cv::Point2d& start, SilhouetteCentroid& out);

// Normalized image coordinates (x/z, y/z) of the centre of the silhouette of a sphere of
// `radius` centred at `centre` in the camera's optical frame (z along the optical axis).
// (0, 0) when the camera is inside the sphere or the sphere is not in front of it.
Eigen::Vector2d silhouetteCentreNormalized(const Eigen::Vector3d& centre, double radius);

// The centre, on the plane z = plane_z in world, of the sphere of `radius` whose silhouette
// is centred at `pixel`. False when the ray misses the plane or the camera is in the sphere.
bool sphereCentreOnPlane(const CameraModel& camera, const cv::Point2d& pixel, double radius, double plane_z,
                         Eigen::Vector3d& world);

}  // namespace omni_vision

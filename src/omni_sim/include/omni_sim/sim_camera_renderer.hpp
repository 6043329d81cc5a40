// The simulated camera's renderer (ROS-free): what the overhead camera sees of the robot on
// the floor, ray-cast through every (sub)pixel of the true camera, so that the images can
// check the tracker's pixel-to-world code. It has its own projection code on purpose: it
// uses none of the tracker's headers.
//
// Conventions (REP-103/105):
//   world: origin on the floor below the camera's focal point, z up, y along the horizontal
//          direction of the optical axis, x to the right as the camera sees it.
//   camera: at (0, 0, h), turned about world x only; the tilt θ is the angle between the
//          optical axis and the downward vertical: optical axis d = (0, sin θ, −cos θ).
//   camera_optical_frame: z along the optical axis, x right, y down; in world
//          x_opt = (1, 0, 0), y_opt = (0, −cos θ, −sin θ), z_opt = (0, sin θ, −cos θ).
//   Pixels: OpenCV's, the centre of pixel (u, v) is at (u, v); distortion in OpenCV's
//          order (plumb_bob: k1 k2 p1 p2 k3; rational: k1 k2 p1 p2 k3 k4 k5 k6).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "omni_sim/image_noise.hpp"
#include "omni_sim/obstacle.hpp"
#include "omni_sim/ray_shapes.hpp"

namespace omni_sim {

struct SimCameraIntrinsics {
  int width = 0;
  int height = 0;
  cv::Matx33d K = cv::Matx33d::eye();  // [fx 0 cx; 0 fy cy; 0 0 1]
  std::vector<double> D;               // OpenCV order; empty = no distortion
};

// The camera's true pose: height of the focal point above the floor (m) and tilt θ (rad,
// in (0, π/2)).
struct SimCameraPose {
  double height = 1.83;
  double tilt = 45.47 * 3.14159265358979323846 / 180.0;
};

// A ball: a Lambertian sphere of one colour (RGB in [0, 1]).
struct SimBall {
  Eigen::Vector3d centre{0.0, 0.0, 0.0};  // in base_link (markers) or world (distractors), m
  double radius = 0.02;                   // m
  Eigen::Vector3d rgb{1.0, 1.0, 1.0};
};

// What the camera sees of the robot, in base_link.
struct SimRobotScene {
  std::vector<SimBall> markers;
  // The chassis: a grey vertical cylinder.
  double chassis_radius = 0.13;
  double chassis_height = 0.06;
  double chassis_centre_z = 0.08;
  Eigen::Vector3d chassis_rgb{0.6, 0.6, 0.62};
  // Thin vertical masts from the chassis top to the bottom of each marker ball.
  bool masts = true;
  double mast_radius = 0.004;
  Eigen::Vector3d mast_rgb{0.8, 0.8, 0.8};
};

struct SimRenderSettings {
  double noise = 1.0;        // Gaussian pixel noise σ per channel, grey levels, in [0, 25]
                             // (1 = "clean")
  double blur = 0.0;         // Gaussian optical blur σ, pixels (0 = none)
  double light = 1.0;        // multiplies the whole image before the noise (setLight changes it)
  bool distractors = false;  // extra balls on the floor (see distractors())
  // Balls standing still in the world besides the distractors (world centres), e.g. a second
  // pair of marker balls with no robot under them, to make a scene ambiguous.
  std::vector<SimBall> extra_balls;
  std::uint64_t seed = 1;    // floor texture, distractor positions and noise
  // Where the robot starts (world x, y): distractors keep 0.35 m away from it.
  Eigen::Vector2d robot_start{0.0, 2.0};
};

class SimCameraRenderer {
 public:
  // Throws std::invalid_argument naming the bad value.
  SimCameraRenderer(const SimCameraIntrinsics& intrinsics, const SimCameraPose& pose,
                    const SimRobotScene& robot, const SimRenderSettings& settings = {});
  ~SimCameraRenderer();
  SimCameraRenderer(const SimCameraRenderer&) = delete;
  SimCameraRenderer& operator=(const SimCameraRenderer&) = delete;

  // The checks of the constructor alone (cheap): throws std::invalid_argument naming the
  // bad value.
  static void validate(const SimCameraIntrinsics& intrinsics, const SimCameraPose& pose,
                       const SimRobotScene& robot, const SimRenderSettings& settings);

  // The BGR8 image of the robot at `world_from_base`. The same pose, frame index and seed
  // give the same image; the noise changes with the frame index. Not thread-safe (scratch
  // buffers). The second form renders into `out` (reallocated only if it is not a
  // height × width CV_8UC3 matrix; it may wrap a message's buffer).
  cv::Mat render(const Eigen::Isometry3d& world_from_base, std::uint64_t frame_index);
  void render(const Eigen::Isometry3d& world_from_base, std::uint64_t frame_index, cv::Mat& out);

  // The obstacles standing in the world at `time` (the simulated time of the next frames),
  // drawn from the next render() on. Standing ones go into the background, which is redrawn
  // only when they change; moving ones are cast in every frame. Throws std::invalid_argument
  // for an obstacle that obstacle.hpp's validate() refuses.
  void setObstacles(const std::vector<Obstacle>& obstacles, double time);
  // The room's light factor from the next render() on (as settings.light; in [0, 10]).
  void setLight(double light);

  // The true camera: optical frame in world, and cv::projectPoints' rvec, tvec (world to
  // optical).
  const Eigen::Isometry3d& worldFromOptical() const { return world_from_optical_; }
  cv::Vec3d rvec() const;
  cv::Vec3d tvec() const;
  // Where a world point lands in the image (cv::projectPoints with K and D).
  cv::Point2d project(const Eigen::Vector3d& world_point) const;

  // The distractors on the floor (world), empty when disabled: six balls with hues near the
  // markers' but outside the tracker's ranges, and one ball of the centre marker's blue with
  // twice its radius, far from the robot's start.
  const std::vector<SimBall>& distractors() const { return distractors_; }
  const SimCameraIntrinsics& intrinsics() const { return intrinsics_; }
  const SimRenderSettings& settings() const { return settings_; }

  // The static background (floor with the distractors, lit, before blur and noise).
  const cv::Mat& background() const { return background_sharp_; }

 private:
  using Object = RayShape;
  struct Scratch;

  void buildRayMap();
  void buildFloor();
  void placeDistractors();
  void buildBackground();
  void addDistractorObjects(std::vector<Object>& objects) const;
  void addObstacleObjects(const std::vector<Object>& shapes, std::vector<Object>& objects,
                          std::vector<cv::Point3d>& corners) const;
  void boundObjects(std::vector<Object>& objects, const std::vector<cv::Point3d>& corners) const;
  void renderObjects(const std::vector<Object>& objects, const Eigen::Isometry3d& world_from_base,
                     cv::Mat& target, const cv::Point& origin);

  SimCameraIntrinsics intrinsics_;
  SimCameraPose pose_;
  SimRobotScene robot_;
  SimRenderSettings settings_;
  Eigen::Isometry3d world_from_optical_;
  std::vector<SimBall> distractors_;
  double max_r2_ = 0.0;  // largest squared normalized radius of a pixel's ray

  // Per pixel: normalized image coordinates (x/z, y/z) of its centre's ray and their
  // derivatives with respect to u and v (for rays through sub-pixel positions).
  std::vector<float> ray_map_;  // 6 floats per pixel: x, y, dx/du, dy/du, dx/dv, dy/dv
  std::vector<Object> standing_, moving_;  // obstacles in world; colours unlit (0..255)
  cv::Mat floor_albedo_;        // CV_32FC3 BGR 0..255 at light 1
  cv::Mat floor_;               // CV_32FC3 BGR 0..255, lit floor only (what a missed ray sees)
  cv::Mat background_sharp_;    // CV_8UC3 floor + distractors
  cv::Mat background_;          // the same, blurred when blur > 0
  std::unique_ptr<ImageNoise> noise_;  // none without noise
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace omni_sim

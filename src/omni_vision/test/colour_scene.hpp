// Synthetic frames for the colour calibration's tests: the seed camera over a beige floor,
// balls of any colour as Lambertian spheres lit from above and behind the camera (each pixel's
// share of the disc by 4x4 sub-samples), and Gaussian pixel noise. The accuracy of the whole
// chain is measured on the simulated camera (rostests); these check the logic.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "omni_vision/camera_model.hpp"
#include "omni_vision/marker_tracker.hpp"

namespace colour_scene {

inline omni_vision::CameraModel seedCamera() {
  omni_vision::CameraIntrinsics in;
  in.width = 320;
  in.height = 240;
  in.K = cv::Matx33d(343.0, 0, 160.0, 0, 343.0, 120.0, 0, 0, 1);
  return omni_vision::CameraModel(in, omni_vision::worldFromOptical(1.83, 45.47 * M_PI / 180.0));
}

// RGB in [0, 1].
struct Ball {
  Eigen::Vector3d centre;
  Eigen::Vector3d rgb;
  double radius = 0.02;
};

// The robot's two balls (centre, then heading) at (x, y, yaw).
inline std::vector<Ball> robot(double x, double y, double yaw, const Eigen::Vector3d& centre_rgb,
                               const Eigen::Vector3d& heading_rgb) {
  return {{Eigen::Vector3d(x, y, 0.20), centre_rgb},
          {Eigen::Vector3d(x + 0.12 * std::cos(yaw), y + 0.12 * std::sin(yaw), 0.20), heading_rgb}};
}

const Eigen::Vector3d kBlue(0.0, 0.2, 1.0), kGreen(0.0, 0.8, 0.1);
const cv::Vec3d kFloorBgr(143.0, 166.0, 184.0);  // beige, saturation 57

inline void drawBall(cv::Mat& img, const omni_vision::CameraModel& cam, const Ball& b, double light) {
  const cv::Point2d c = cam.worldToPixel(b.centre);
  const double r = cam.sphereRadiusPx(b.centre, b.radius);
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.0, -0.6, 1.0).normalized();
  // The light in the image: up (towards -v) and a little towards the camera.
  const int x0 = std::max(0, static_cast<int>(c.x - r - 2)), x1 = std::min(img.cols - 1, static_cast<int>(c.x + r + 2));
  const int y0 = std::max(0, static_cast<int>(c.y - r - 2)), y1 = std::min(img.rows - 1, static_cast<int>(c.y + r + 2));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      double cover = 0.0, shade = 0.0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const double dx = (x - 0.375 + 0.25 * i - c.x) / r, dy = (y - 0.375 + 0.25 * j - c.y) / r;
          const double rr = dx * dx + dy * dy;
          if (rr > 1.0) continue;
          // The sphere's normal as the camera sees it (x right, up = -image y, towards the camera).
          const Eigen::Vector3d n(dx, -dy, std::sqrt(1.0 - rr));
          cover += 1.0 / 16;
          shade += (0.35 + 0.65 * std::max(0.0, n.dot(to_light))) / 16;
        }
      if (cover <= 0.0) continue;
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) {
        const double ball = 255.0 * light * b.rgb[2 - k] * shade / cover;
        p[k] = cv::saturate_cast<std::uint8_t>(cover * ball + (1.0 - cover) * p[k]);
      }
    }
}

// A frame of the balls over the floor; noise sigma in grey levels (seeded by `seed`).
inline cv::Mat frame(const omni_vision::CameraModel& cam, const std::vector<Ball>& balls, double noise = 0.0,
                     int seed = 1, double light = 1.0) {
  cv::Mat img(cam.intrinsics().height, cam.intrinsics().width, CV_8UC3,
              cv::Scalar(kFloorBgr[0] * light, kFloorBgr[1] * light, kFloorBgr[2] * light));
  for (const Ball& b : balls) drawBall(img, cam, b, light);
  if (noise > 0.0) {
    cv::Mat n(img.size(), CV_32FC3), f;
    cv::RNG rng(static_cast<std::uint64_t>(seed));
    rng.fill(n, cv::RNG::NORMAL, 0.0, noise);
    img.convertTo(f, CV_32FC3);
    f += n;
    f.convertTo(img, CV_8UC3);
  }
  return img;
}

inline omni_vision::MarkerLayout layout() { return omni_vision::MarkerLayout{}; }

}  // namespace colour_scene

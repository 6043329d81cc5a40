// Ray-cast renderer of the simulated overhead camera (see the header for the conventions).
//
// Construction: a ray per pixel (normalized image coordinates from cv::undistortPoints, plus
// their derivatives for sub-pixel rays), the lit floor texture seen through every pixel
// (2×2 samples; floor_texture), the distractors drawn onto it, and the noise tables
// (image_noise).
// Per frame: the background is copied, and only inside the image boxes of the robot's parts
// (from cv::projectPoints of their bounding boxes) rays are cast: 4×4 per pixel in the boxes
// of the balls and masts, and in the chassis' box one ray per pixel corner, with 4×4 only
// where the corners disagree (its edges; ray_shapes). Then blur (redone only around the robot)
// and noise.
#include "omni_sim/sim_camera_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "omni_description/box_corner.hpp"
#include "omni_description/validation.hpp"
#include "omni_sim/floor_texture.hpp"
#include "omni_sim/seeded_hash.hpp"

namespace omni_sim {

using omni_description::formatNumber;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSuper = 4;  // sub-samples per pixel side where edges matter
constexpr double kAmbient = 0.35;
constexpr double kDiffuse = 0.65;

// Unit vector toward the light: above and behind the camera (the camera looks along +y).
const Eigen::Vector3d& lightDirection() {
  static const Eigen::Vector3d l = Eigen::Vector3d(0.0, -0.6, 1.0).normalized();
  return l;
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("SimCameraRenderer: " + what);
}

void checkRgb(const Eigen::Vector3d& rgb, const std::string& what) {
  for (int i = 0; i < 3; ++i)
    if (!(rgb[i] >= 0.0 && rgb[i] <= 1.0))
      fail(what + " colour (" + formatNumber(rgb[0]) + ", " + formatNumber(rgb[1]) + ", " + formatNumber(rgb[2]) +
           ") is not RGB in [0, 1]");
}

void checkBall(const SimBall& b, const std::string& name) {
  if (!b.centre.allFinite()) fail(name + " centre is not finite");
  if (!(std::isfinite(b.radius) && b.radius > 0.0)) fail(name + " radius " + formatNumber(b.radius) + " m is not positive");
  checkRgb(b.rgb, name);
}

Eigen::Vector3d hsvToRgb(double hue_deg, double s, double v) {
  const double h = std::fmod(hue_deg, 360.0) / 60.0;
  const double c = v * s, xx = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = v - c;
  Eigen::Vector3d rgb;
  if (h < 1) rgb << c, xx, 0;
  else if (h < 2) rgb << xx, c, 0;
  else if (h < 3) rgb << 0, c, xx;
  else if (h < 4) rgb << 0, xx, c;
  else if (h < 5) rgb << xx, 0, c;
  else rgb << c, 0, xx;
  return rgb + Eigen::Vector3d::Constant(m);
}

inline Eigen::Vector3d bgr255(const Eigen::Vector3d& rgb, double light) {
  return Eigen::Vector3d(rgb[2], rgb[1], rgb[0]) * (255.0 * light);
}

// The corners of a sphere's bounding box (world), for its image box.
void addSphereBox(const RayShape& o, std::vector<cv::Point3d>& corners) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(o.radius);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c = omni_description::boxCorner<double, 3>(o.centre - r, o.centre + r, k);
    corners.emplace_back(c.x(), c.y(), c.z());
  }
}

}  // namespace

struct SimCameraRenderer::Scratch {
  std::vector<Object> objects;
  std::vector<cv::Point3d> corners;
  std::vector<cv::Point2d> projected;
  std::vector<std::uint32_t> done;  // pixel rendered in this pass when == stamp
  std::uint32_t stamp = 0;
  std::vector<int> corner_ids;
  cv::Mat blur_in, blur_out;
};

void SimCameraRenderer::validate(const SimCameraIntrinsics& in, const SimCameraPose& pose,
                                 const SimRobotScene& robot, const SimRenderSettings& s) {
  if (in.width <= 0 || in.width > 20000)
    fail("image width " + std::to_string(in.width) + " is not in [1, 20000]");
  if (in.height <= 0 || in.height > 20000)
    fail("image height " + std::to_string(in.height) + " is not in [1, 20000]");
  const cv::Matx33d& K = in.K;
  if (!(std::isfinite(K(0, 0)) && K(0, 0) > 0.0))
    fail("focal length fx = " + formatNumber(K(0, 0)) + " is not positive");
  if (!(std::isfinite(K(1, 1)) && K(1, 1) > 0.0))
    fail("focal length fy = " + formatNumber(K(1, 1)) + " is not positive");
  if (!std::isfinite(K(0, 2)) || !std::isfinite(K(1, 2)))
    fail("principal point (" + formatNumber(K(0, 2)) + ", " + formatNumber(K(1, 2)) + ") is not finite");
  if (K(0, 1) != 0.0 || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
    fail("camera matrix is not [fx 0 cx; 0 fy cy; 0 0 1] (skew " + formatNumber(K(0, 1)) + ", last row " +
         formatNumber(K(2, 0)) + " " + formatNumber(K(2, 1)) + " " + formatNumber(K(2, 2)) + ")");
  const std::size_t n = in.D.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
    fail("distortion has " + std::to_string(n) + " coefficients; allowed: 0, 4, 5, 8, 12 or 14");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(in.D[i])) fail("distortion coefficient " + std::to_string(i) + " is " + formatNumber(in.D[i]));
  if (!(std::isfinite(pose.height) && pose.height > 0.0))
    fail("camera height h = " + formatNumber(pose.height) + " m is not positive");
  if (!(std::isfinite(pose.tilt) && pose.tilt > 0.0 && pose.tilt < 0.5 * kPi))
    fail("camera tilt θ = " + formatNumber(pose.tilt * 180.0 / kPi) + " deg is outside (0, 90) deg");
  for (std::size_t i = 0; i < robot.markers.size(); ++i) checkBall(robot.markers[i], "marker " + std::to_string(i));
  if (!(std::isfinite(robot.chassis_radius) && robot.chassis_radius > 0.0))
    fail("chassis radius " + formatNumber(robot.chassis_radius) + " m is not positive");
  if (!(std::isfinite(robot.chassis_height) && robot.chassis_height > 0.0))
    fail("chassis height " + formatNumber(robot.chassis_height) + " m is not positive");
  if (!std::isfinite(robot.chassis_centre_z)) fail("chassis centre z is not finite");
  checkRgb(robot.chassis_rgb, "chassis");
  if (robot.masts) {
    if (!(std::isfinite(robot.mast_radius) && robot.mast_radius > 0.0))
      fail("mast radius " + formatNumber(robot.mast_radius) + " m is not positive");
    checkRgb(robot.mast_rgb, "mast");
  }
  if (!(std::isfinite(s.noise) && s.noise >= 0.0 && s.noise <= 25.0))
    fail("noise σ " + formatNumber(s.noise) + " is not in [0, 25] grey levels");
  if (!(std::isfinite(s.blur) && s.blur >= 0.0 && s.blur <= 20.0))
    fail("blur σ " + formatNumber(s.blur) + " is not in [0, 20] px");
  if (!(std::isfinite(s.light) && s.light >= 0.0 && s.light <= 10.0))
    fail("light level " + formatNumber(s.light) + " is not in [0, 10]");
  if (!s.robot_start.allFinite()) fail("robot start is not finite");
  for (std::size_t i = 0; i < s.extra_balls.size(); ++i) checkBall(s.extra_balls[i], "extra ball " + std::to_string(i));
}

SimCameraRenderer::SimCameraRenderer(const SimCameraIntrinsics& intrinsics, const SimCameraPose& pose,
                                     const SimRobotScene& robot, const SimRenderSettings& settings)
    : intrinsics_(intrinsics), pose_(pose), robot_(robot), settings_(settings),
      scratch_(std::make_unique<Scratch>()) {
  validate(intrinsics, pose, robot, settings);
  const double s = std::sin(pose.tilt), c = std::cos(pose.tilt);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1.0, 0.0, 0.0);
  R.col(1) = Eigen::Vector3d(0.0, -c, -s);
  R.col(2) = Eigen::Vector3d(0.0, s, -c);
  world_from_optical_.setIdentity();
  world_from_optical_.linear() = R;
  world_from_optical_.translation() = Eigen::Vector3d(0.0, 0.0, pose.height);

  buildRayMap();
  buildFloor();
  if (settings_.distractors) placeDistractors();
  buildBackground();

  if (settings_.noise > 0.0)
    noise_ = std::make_unique<ImageNoise>(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height * 3,
                                          settings_.noise, settings_.seed);
}

SimCameraRenderer::~SimCameraRenderer() = default;

void SimCameraRenderer::buildRayMap() {
  const int W = intrinsics_.width, H = intrinsics_.height;
  // Normalized coordinates on the grid of pixel centres with a one-pixel border, so that
  // the derivatives are central differences everywhere.
  const int gw = W + 2, gh = H + 2;
  std::vector<cv::Point2d> pixels(static_cast<std::size_t>(gw) * gh), norm;
  for (int v = -1; v <= H; ++v)
    for (int u = -1; u <= W; ++u) pixels[(v + 1) * gw + (u + 1)] = cv::Point2d(u, v);
  const cv::Matx33d& K = intrinsics_.K;
  if (intrinsics_.D.empty() ||
      std::all_of(intrinsics_.D.begin(), intrinsics_.D.end(), [](double d) { return d == 0.0; })) {
    norm.resize(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i)
      norm[i] = cv::Point2d((pixels[i].x - K(0, 2)) / K(0, 0), (pixels[i].y - K(1, 2)) / K(1, 1));
  } else {
    cv::undistortPoints(pixels, norm, K, intrinsics_.D, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  }
  ray_map_.resize(static_cast<std::size_t>(W) * H * 6);
  max_r2_ = 0.0;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const cv::Point2d& p = norm[(v + 1) * gw + (u + 1)];
      const cv::Point2d du = 0.5 * (norm[(v + 1) * gw + (u + 2)] - norm[(v + 1) * gw + u]);
      const cv::Point2d dv = 0.5 * (norm[(v + 2) * gw + (u + 1)] - norm[v * gw + (u + 1)]);
      float* m = &ray_map_[(static_cast<std::size_t>(v) * W + u) * 6];
      m[0] = static_cast<float>(p.x);
      m[1] = static_cast<float>(p.y);
      m[2] = static_cast<float>(du.x);
      m[3] = static_cast<float>(du.y);
      m[4] = static_cast<float>(dv.x);
      m[5] = static_cast<float>(dv.y);
      max_r2_ = std::max(max_r2_, p.x * p.x + p.y * p.y);
    }
  }
}

namespace {

// The world direction of the ray through (u + du, v + dv).
inline Eigen::Vector3d rayDirection(const float* m, const Eigen::Matrix3d& R_wo, double du, double dv) {
  const double x = m[0] + du * m[2] + dv * m[4];
  const double y = m[1] + du * m[3] + dv * m[5];
  return R_wo.col(0) * x + R_wo.col(1) * y + R_wo.col(2);
}

}  // namespace

void SimCameraRenderer::buildFloor() {
  const int W = intrinsics_.width, H = intrinsics_.height;
  const Eigen::Matrix3d R_wo = world_from_optical_.linear();
  const double h = pose_.height;
  // The floor is lit by the same light as the robot.
  const double lit = (kAmbient + kDiffuse * std::max(0.0, lightDirection().z())) * 255.0;
  const Eigen::Vector3d wall(0.45, 0.45, 0.45);
  floor_albedo_.create(H, W, CV_32FC3);
  for (int v = 0; v < H; ++v) {
    cv::Vec3f* row = floor_albedo_.ptr<cv::Vec3f>(v);
    for (int u = 0; u < W; ++u) {
      const float* m = &ray_map_[(static_cast<std::size_t>(v) * W + u) * 6];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
          const Eigen::Vector3d d = rayDirection(m, R_wo, -0.25 + 0.5 * i, -0.25 + 0.5 * j);
          // Rays that do not meet the floor within 30 m see a grey far wall.
          if (d.z() < 0.0 && -h / d.z() * d.norm() < 30.0) {
            const double t = -h / d.z();
            sum += carpetAlbedo(settings_.seed, t * d.x(), t * d.y());
          } else {
            sum += wall;
          }
        }
      }
      const Eigen::Vector3d rgb = sum * (0.25 * lit);
      row[u] = cv::Vec3f(static_cast<float>(rgb[2]), static_cast<float>(rgb[1]), static_cast<float>(rgb[0]));
    }
  }
  floor_albedo_.convertTo(floor_, CV_32FC3, settings_.light);
}

void SimCameraRenderer::placeDistractors() {
  // Fixed per seed, inside the workspace (x in [-0.7, 0.7], y in [1.0, 3.0] m), at least
  // 0.35 m from the robot's start and from one another.
  cv::RNG rng(mix64(settings_.seed ^ 0xD157AC7ULL));
  const Eigen::Vector2d start = settings_.robot_start;
  auto random_point = [&]() {
    return Eigen::Vector2d(rng.uniform(-0.65, 0.65), rng.uniform(1.05, 2.95));
  };
  std::vector<Eigen::Vector2d> placed;
  // The big blue ball first: in view but just beyond the workspace's far edge, on the side
  // away from the start, like an object standing in the room rather than on the robot's way.
  const Eigen::Vector2d far(start.x() > 0.0 ? -0.85 : 0.85, 3.1);
  placed.push_back(far);
  const double hues[] = {185.0, 262.0, 160.0, 85.0, 75.0, 195.0};
  const double min_gap = 0.35;
  std::vector<Eigen::Vector2d> small;
  for (double hue : hues) {
    (void)hue;
    Eigen::Vector2d best = random_point();
    double best_gap = -1.0;
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Eigen::Vector2d p = random_point();
      double gap = (p - start).norm();
      for (const auto& q : placed) gap = std::min(gap, (p - q).norm());
      if (gap > best_gap) {
        best_gap = gap;
        best = p;
      }
      if (gap >= min_gap) break;
    }
    placed.push_back(best);
    small.push_back(best);
  }
  distractors_.clear();
  for (std::size_t i = 0; i < small.size(); ++i) {
    SimBall b;
    b.radius = 0.02;
    b.centre = Eigen::Vector3d(small[i].x(), small[i].y(), b.radius);
    b.rgb = hsvToRgb(hues[i], 0.95, i % 2 == 0 ? 0.9 : 0.85);
    distractors_.push_back(b);
  }
  // The centre marker's blue (or the markers' default blue), twice the size.
  SimBall big;
  big.radius = 0.04;
  big.centre = Eigen::Vector3d(far.x(), far.y(), big.radius);
  big.rgb = robot_.markers.empty() ? Eigen::Vector3d(0.0, 0.2, 1.0) : robot_.markers.front().rgb;
  distractors_.push_back(big);
}

void SimCameraRenderer::addDistractorObjects(std::vector<Object>& objects) const {
  std::vector<SimBall> balls = distractors_;
  balls.insert(balls.end(), settings_.extra_balls.begin(), settings_.extra_balls.end());
  for (const SimBall& b : balls) {
    Object o;
    o.shape = Object::Shape::Sphere;
    o.small = true;
    o.centre = b.centre;
    o.radius = b.radius;
    o.bgr = bgr255(b.rgb, settings_.light);
    objects.push_back(o);
  }
}

void SimCameraRenderer::boundObjects(std::vector<Object>& objects,
                                     const std::vector<cv::Point3d>& corners) const {
  // Eight world corners per object, in order.
  const int W = intrinsics_.width, H = intrinsics_.height;
  const cv::Rect image(0, 0, W, H);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(corners, rvec(), tvec(), intrinsics_.K, intrinsics_.D, projected);
  const Eigen::Isometry3d optical_from_world = world_from_optical_.inverse();
  const cv::Matx33d& K = intrinsics_.K;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;
    int behind = 0;
    for (std::size_t k = 8 * i; k < 8 * i + 8; ++k) {
      const Eigen::Vector3d p =
          optical_from_world * Eigen::Vector3d(corners[k].x, corners[k].y, corners[k].z);
      if (p.z() <= 1e-6) {
        ++behind;
        continue;
      }
      const double x = p.x() / p.z(), y = p.y() / p.z();
      cv::Point2d q = projected[k];
      // Far outside the field of view a distortion polynomial may fold back: there the
      // pinhole position (far outside too) bounds the object conservatively.
      if (x * x + y * y > 1.5 * max_r2_ + 1e-9) q = cv::Point2d(K(0, 0) * x + K(0, 2), K(1, 1) * y + K(1, 2));
      u0 = std::min(u0, q.x);
      u1 = std::max(u1, q.x);
      v0 = std::min(v0, q.y);
      v1 = std::max(v1, q.y);
    }
    if (behind == 8) {
      objects[i].box = cv::Rect();
    } else if (behind > 0) {
      objects[i].box = image;  // around the camera: cast everywhere (never in practice)
    } else {
      const double lo = -2.0, hi_u = W + 2.0, hi_v = H + 2.0;
      u0 = std::clamp(u0, lo, hi_u);
      u1 = std::clamp(u1, lo, hi_u);
      v0 = std::clamp(v0, lo, hi_v);
      v1 = std::clamp(v1, lo, hi_v);
      const int x0 = static_cast<int>(std::floor(u0)) - 1, x1 = static_cast<int>(std::ceil(u1)) + 1;
      const int y0 = static_cast<int>(std::floor(v0)) - 1, y1 = static_cast<int>(std::ceil(v1)) + 1;
      objects[i].box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & image;
    }
  }
}

void SimCameraRenderer::addObstacleObjects(const std::vector<Object>& shapes, std::vector<Object>& objects,
                                           std::vector<cv::Point3d>& corners) const {
  for (const Object& shape : shapes) {
    Object o = shape;
    o.bgr = shape.bgr * settings_.light;
    objects.push_back(o);
    // The eight corners of its footprint's bounding rectangle, at the floor and the top.
    const double hx = o.shape == Object::Shape::Box ? o.half_x : o.radius;
    const double hy = o.shape == Object::Shape::Box ? o.half_y : o.radius;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c = omni_description::boxCorner(Eigen::Vector3d(-hx, -hy, o.z0), Eigen::Vector3d(hx, hy, o.z1), k);
      corners.emplace_back(o.centre.x() + o.cos_yaw * c.x() - o.sin_yaw * c.y(),
                           o.centre.y() + o.sin_yaw * c.x() + o.cos_yaw * c.y(), c.z());
    }
  }
}

void SimCameraRenderer::setObstacles(const std::vector<Obstacle>& obstacles, double time) {
  std::vector<Object> standing, moving;
  for (const Obstacle& ob : obstacles) {
    if (const std::string e = omni_sim::validate(ob); !e.empty()) fail(e);
    Object o;
    o.small = false;
    const Eigen::Vector2d c = ob.centreAt(time);
    o.centre = Eigen::Vector3d(c.x(), c.y(), 0.0);
    o.z0 = 0.0;
    o.z1 = ob.height;
    if (ob.shape == Obstacle::Shape::Cylinder) {
      o.shape = Object::Shape::Cylinder;
      o.in_world = true;
      o.radius = 0.5 * ob.size_x;
    } else {
      o.shape = Object::Shape::Box;
      o.half_x = 0.5 * ob.size_x;
      o.half_y = 0.5 * ob.size_y;
      o.cos_yaw = std::cos(ob.yaw);
      o.sin_yaw = std::sin(ob.yaw);
    }
    o.bgr = bgr255(ob.rgb, 1.0);
    (ob.moving() ? moving : standing).push_back(o);
  }
  moving_ = std::move(moving);
  auto same = [](const Object& a, const Object& b) {
    return a.shape == b.shape && a.centre == b.centre && a.radius == b.radius && a.z1 == b.z1 &&
           a.half_x == b.half_x && a.half_y == b.half_y && a.cos_yaw == b.cos_yaw && a.sin_yaw == b.sin_yaw &&
           a.bgr == b.bgr;
  };
  const bool changed = standing.size() != standing_.size() ||
                       !std::equal(standing.begin(), standing.end(), standing_.begin(), same);
  if (!changed) return;
  standing_ = std::move(standing);
  buildBackground();
}

void SimCameraRenderer::setLight(double light) {
  if (!(std::isfinite(light) && light >= 0.0 && light <= 10.0))
    fail("light level " + formatNumber(light) + " is not in [0, 10]");
  if (light == settings_.light) return;
  settings_.light = light;
  floor_albedo_.convertTo(floor_, CV_32FC3, light);
  buildBackground();
}

void SimCameraRenderer::buildBackground() {
  floor_.convertTo(background_sharp_, CV_8UC3);  // rounds and saturates
  if (!distractors_.empty() || !settings_.extra_balls.empty() || !standing_.empty()) {
    std::vector<Object> objects;
    addDistractorObjects(objects);
    std::vector<cv::Point3d> corners;
    for (const Object& o : objects) addSphereBox(o, corners);
    addObstacleObjects(standing_, objects, corners);
    boundObjects(objects, corners);
    renderObjects(objects, Eigen::Isometry3d::Identity(), background_sharp_, cv::Point(0, 0));
  }
  if (settings_.blur > 0.0) {
    const int k = std::max(1, static_cast<int>(std::ceil(3.0 * settings_.blur)));
    cv::GaussianBlur(background_sharp_, background_, cv::Size(2 * k + 1, 2 * k + 1), settings_.blur,
                     settings_.blur, cv::BORDER_REFLECT_101);
  } else {
    background_ = background_sharp_;
  }
}

void SimCameraRenderer::renderObjects(const std::vector<Object>& objects,
                                      const Eigen::Isometry3d& world_from_base, cv::Mat& target,
                                      const cv::Point& origin) {
  const int W = intrinsics_.width, H = intrinsics_.height;
  Scratch& sc = *scratch_;
  if (sc.done.size() != static_cast<std::size_t>(W) * H) sc.done.assign(static_cast<std::size_t>(W) * H, 0);
  if (++sc.stamp == 0) {
    std::fill(sc.done.begin(), sc.done.end(), 0);
    sc.stamp = 1;
  }
  const std::uint32_t stamp = sc.stamp;

  RayFrame g;
  g.camera = world_from_optical_.translation();
  g.R_wo = world_from_optical_.linear();
  g.R_wb = world_from_base.linear();
  g.R_bw = g.R_wb.transpose();
  g.camera_base = g.R_bw * (g.camera - world_from_base.translation());
  const Eigen::Vector3d& light = lightDirection();
  const int n_objects = static_cast<int>(objects.size());
  std::vector<int> cand;
  cand.reserve(objects.size());

  auto shade = [&](const RayHit& hit) -> Eigen::Vector3d {
    return objects[hit.object].bgr * (kAmbient + kDiffuse * std::max(0.0, hit.normal.dot(light)));
  };
  auto cast = [&](const Eigen::Vector3d& d, RayHit& hit) {
    bool need_base = false;
    for (int i : cand) need_base |= objects[i].shape == Object::Shape::Cylinder && !objects[i].in_world;
    const Eigen::Vector3d d_base = need_base ? Eigen::Vector3d(g.R_bw * d) : Eigen::Vector3d::Zero();
    for (int i : cand) intersect(g, objects[i], i, d, d_base, hit);
  };
  auto write = [&](int u, int v, const Eigen::Vector3d& bgr) {
    cv::Vec3b& px = target.at<cv::Vec3b>(v - origin.y, u - origin.x);
    px = cv::Vec3b(cv::saturate_cast<uchar>(bgr[0]), cv::saturate_cast<uchar>(bgr[1]),
                   cv::saturate_cast<uchar>(bgr[2]));
  };
  // 4×4 rays through the pixel; misses see the floor.
  auto supersample = [&](int u, int v) {
    const float* m = &ray_map_[(static_cast<std::size_t>(v) * W + u) * 6];
    const cv::Vec3f& f = floor_.at<cv::Vec3f>(v, u);
    const Eigen::Vector3d floor_bgr(f[0], f[1], f[2]);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int j = 0; j < kSuper; ++j) {
      for (int i = 0; i < kSuper; ++i) {
        const double du = (i + 0.5) / kSuper - 0.5, dv = (j + 0.5) / kSuper - 0.5;
        RayHit hit;
        cast(rayDirection(m, g.R_wo, du, dv), hit);
        sum += hit.object >= 0 ? shade(hit) : floor_bgr;
      }
    }
    write(u, v, sum / (kSuper * kSuper));
  };
  auto candidates_at = [&](int u, int v, bool small_too) {
    cand.clear();
    for (int i = 0; i < n_objects; ++i)
      if ((small_too || !objects[i].small) && objects[i].box.contains(cv::Point(u, v))) cand.push_back(i);
  };

  // Balls and masts: 4×4 everywhere in their boxes, with whatever else may be in the pixel.
  for (int oi = 0; oi < n_objects; ++oi) {
    const Object& o = objects[oi];
    if (!o.small || o.box.empty()) continue;
    for (int v = o.box.y; v < o.box.y + o.box.height; ++v) {
      for (int u = o.box.x; u < o.box.x + o.box.width; ++u) {
        std::uint32_t& d = sc.done[static_cast<std::size_t>(v) * W + u];
        if (d == stamp) continue;
        d = stamp;
        candidates_at(u, v, true);
        supersample(u, v);
      }
    }
  }
  // Large shapes (the chassis): a ray per pixel corner; 4×4 only where the corners disagree.
  for (int oi = 0; oi < n_objects; ++oi) {
    const Object& o = objects[oi];
    if (o.small || o.box.empty()) continue;
    const cv::Rect& b = o.box;
    const int cw = b.width + 1;
    sc.corner_ids.assign(static_cast<std::size_t>(cw) * (b.height + 1), 0);
    for (int j = 0; j <= b.height; ++j) {
      for (int i = 0; i <= b.width; ++i) {
        // Corner (i, j) is the top-left one of pixel (b.x + i, b.y + j), or the far edge of
        // the last pixel of a row / column.
        const int u = std::min(b.x + i, b.x + b.width - 1), v = std::min(b.y + j, b.y + b.height - 1);
        const double du = (b.x + i == u) ? -0.5 : 0.5, dv = (b.y + j == v) ? -0.5 : 0.5;
        candidates_at(u, v, false);
        RayHit hit;
        cast(rayDirection(&ray_map_[(static_cast<std::size_t>(v) * W + u) * 6], g.R_wo, du, dv), hit);
        sc.corner_ids[j * cw + i] = hit.object >= 0 ? 1 + kRayFaces * hit.object + hit.face : 0;
      }
    }
    for (int j = 0; j < b.height; ++j) {
      for (int i = 0; i < b.width; ++i) {
        const int u = b.x + i, v = b.y + j;
        std::uint32_t& d = sc.done[static_cast<std::size_t>(v) * W + u];
        if (d == stamp) continue;
        d = stamp;
        const int id = sc.corner_ids[j * cw + i];
        const bool uniform = id == sc.corner_ids[j * cw + i + 1] && id == sc.corner_ids[(j + 1) * cw + i] &&
                             id == sc.corner_ids[(j + 1) * cw + i + 1];
        if (uniform && id == 0) continue;  // floor: the background is already there
        candidates_at(u, v, false);
        if (uniform) {
          RayHit hit;
          cast(rayDirection(&ray_map_[(static_cast<std::size_t>(v) * W + u) * 6], g.R_wo, 0.0, 0.0), hit);
          if (hit.object >= 0) {
            write(u, v, shade(hit));
            continue;
          }
        }
        supersample(u, v);
      }
    }
  }
}

cv::Mat SimCameraRenderer::render(const Eigen::Isometry3d& world_from_base, std::uint64_t frame_index) {
  cv::Mat out;
  render(world_from_base, frame_index, out);
  return out;
}

void SimCameraRenderer::render(const Eigen::Isometry3d& world_from_base, std::uint64_t frame_index,
                               cv::Mat& out) {
  const int W = intrinsics_.width, H = intrinsics_.height;
  out.create(H, W, CV_8UC3);
  Scratch& sc = *scratch_;

  // The robot's parts, then the distractors, each with the 8 world corners of its box.
  std::vector<Object>& objects = sc.objects;
  std::vector<cv::Point3d>& corners = sc.corners;
  objects.clear();
  corners.clear();
  auto add_base_box = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p =
          world_from_base * omni_description::boxCorner(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1), k);
      corners.emplace_back(p.x(), p.y(), p.z());
    }
  };
  const double top = robot_.chassis_centre_z + 0.5 * robot_.chassis_height;
  for (const SimBall& m : robot_.markers) {
    Object o;
    o.shape = Object::Shape::Sphere;
    o.small = true;
    o.centre = world_from_base * m.centre;
    o.radius = m.radius;
    o.bgr = bgr255(m.rgb, settings_.light);
    objects.push_back(o);
    addSphereBox(o, corners);
    const double mast_end = m.centre.z() - 0.5 * m.radius;
    if (robot_.masts && mast_end > top) {
      Object mast;
      mast.shape = Object::Shape::Cylinder;
      mast.small = true;
      mast.centre = Eigen::Vector3d(m.centre.x(), m.centre.y(), 0.0);
      mast.radius = robot_.mast_radius;
      mast.z0 = top;
      mast.z1 = mast_end;
      mast.bgr = bgr255(robot_.mast_rgb, settings_.light);
      objects.push_back(mast);
      const double r = robot_.mast_radius;
      add_base_box(m.centre.x() - r, m.centre.x() + r, m.centre.y() - r, m.centre.y() + r, top, mast_end);
    }
  }
  {
    Object chassis;
    chassis.shape = Object::Shape::Cylinder;
    chassis.small = false;
    chassis.radius = robot_.chassis_radius;
    chassis.z0 = robot_.chassis_centre_z - 0.5 * robot_.chassis_height;
    chassis.z1 = top;
    chassis.bgr = bgr255(robot_.chassis_rgb, settings_.light);
    objects.push_back(chassis);
    const double r = robot_.chassis_radius;
    add_base_box(-r, r, -r, r, chassis.z0, chassis.z1);
  }
  // Then what moves with it (the moving obstacles), then what the background holds already.
  addObstacleObjects(moving_, objects, corners);
  const std::size_t n_moving = objects.size();
  addDistractorObjects(objects);
  for (std::size_t i = n_moving; i < objects.size(); ++i) addSphereBox(objects[i], corners);
  addObstacleObjects(standing_, objects, corners);
  boundObjects(objects, corners);

  // Distractors and standing obstacles are in the background already; they are cast again
  // only where something moving may hide them or be hidden by them.
  for (std::size_t i = n_moving; i < objects.size(); ++i) {
    bool overlaps = false;
    for (std::size_t j = 0; j < n_moving; ++j) overlaps |= !(objects[i].box & objects[j].box).empty();
    if (!overlaps) objects[i].box = cv::Rect();
  }
  cv::Rect robot_box;  // every pixel cast this frame
  for (const Object& o : objects) robot_box |= o.box;

  if (settings_.blur <= 0.0) {
    background_.copyTo(out);
    if (!robot_box.empty()) renderObjects(objects, world_from_base, out, cv::Point(0, 0));
  } else {
    background_.copyTo(out);  // blurred already
    if (!robot_box.empty()) {
      // Blur is local: only pixels within a kernel radius of the robot change. Render the
      // sharp robot over the sharp background in a region one more radius larger, blur that,
      // and keep its inner part.
      const int k = std::max(1, static_cast<int>(std::ceil(3.0 * settings_.blur)));
      const cv::Rect image(0, 0, W, H);
      auto grow = [&](const cv::Rect& r) { return cv::Rect(r.x - k, r.y - k, r.width + 2 * k, r.height + 2 * k) & image; };
      const cv::Rect changed = grow(robot_box), source = grow(changed);
      background_sharp_(source).copyTo(sc.blur_in);
      renderObjects(objects, world_from_base, sc.blur_in, source.tl());
      cv::GaussianBlur(sc.blur_in, sc.blur_out, cv::Size(2 * k + 1, 2 * k + 1), settings_.blur,
                       settings_.blur, cv::BORDER_REFLECT_101);
      sc.blur_out(changed - source.tl()).copyTo(out(changed));
    }
  }
  if (noise_) noise_->add(out, frame_index);
}

cv::Vec3d SimCameraRenderer::rvec() const {
  const Eigen::Matrix3d R_ow = world_from_optical_.linear().transpose();
  cv::Matx33d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = R_ow(i, j);
  cv::Vec3d r;
  cv::Rodrigues(R, r);
  return r;
}

cv::Vec3d SimCameraRenderer::tvec() const {
  const Eigen::Vector3d t = -(world_from_optical_.linear().transpose() * world_from_optical_.translation());
  return cv::Vec3d(t.x(), t.y(), t.z());
}

cv::Point2d SimCameraRenderer::project(const Eigen::Vector3d& world_point) const {
  std::vector<cv::Point3d> p{cv::Point3d(world_point.x(), world_point.y(), world_point.z())};
  std::vector<cv::Point2d> q;
  cv::projectPoints(p, rvec(), tvec(), intrinsics_.K, intrinsics_.D, q);
  return q.front();
}

}  // namespace omni_sim

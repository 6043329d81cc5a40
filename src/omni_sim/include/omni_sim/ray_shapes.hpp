// What the simulated camera's rays hit (ROS-free): spheres (the marker balls, distractors) and
// vertical cylinders (the chassis, the masts), and the nearest hit along a ray.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace omni_sim {

// A shape the rays can hit. Spheres are in world; cylinders (vertical in base_link) in
// base_link.
struct RayShape {
  enum class Shape { Sphere, Cylinder };
  Shape shape = Shape::Sphere;
  bool small = true;                       // sampled 4×4 everywhere in its box
  Eigen::Vector3d centre{0.0, 0.0, 0.0};   // sphere centre (world) / axis x, y (base_link)
  double radius = 0.0;
  double z0 = 0.0, z1 = 0.0;               // cylinder ends (base_link)
  Eigen::Vector3d bgr{0.0, 0.0, 0.0};      // albedo × light, 0..255
  cv::Rect box;                            // pixels it may cover; empty when not seen
};

struct RayHit {
  double t = std::numeric_limits<double>::infinity();
  int object = -1;
  int face = 0;  // 0 sphere, 1 side, 2 top, 3 bottom
  Eigen::Vector3d normal{0.0, 0.0, 1.0};  // world
};

// The frame's rigid transform, for the shapes in base_link.
struct RayFrame {
  Eigen::Vector3d camera;       // camera centre in world
  Eigen::Matrix3d R_wo;         // world from optical
  Eigen::Matrix3d R_bw;         // base from world
  Eigen::Matrix3d R_wb;         // world from base
  Eigen::Vector3d camera_base;  // camera centre in base_link
};

// Keeps in `hit` the nearer of it and the ray's hit on `o` (the shape numbered `index`): the
// ray from the camera along `d` (world), `d_base` in base_link. Inline: it is the renderer's
// innermost loop.
inline void intersect(const RayFrame& g, const RayShape& o, int index, const Eigen::Vector3d& d,
                      const Eigen::Vector3d& d_base, RayHit& hit) {
  if (o.shape == RayShape::Shape::Sphere) {
    const Eigen::Vector3d oc = g.camera - o.centre;
    const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - o.radius * o.radius;
    const double disc = b * b - a * c;
    if (disc < 0.0) return;
    const double t = (-b - std::sqrt(disc)) / a;
    if (t <= 0.0 || t >= hit.t) return;
    hit.t = t;
    hit.object = index;
    hit.face = 0;
    hit.normal = (g.camera + t * d - o.centre) / o.radius;
    return;
  }
  const Eigen::Vector3d& p = g.camera_base;
  const double ox = p.x() - o.centre.x(), oy = p.y() - o.centre.y();
  const double r2 = o.radius * o.radius;
  const double a = d_base.x() * d_base.x() + d_base.y() * d_base.y();
  if (a > 0.0) {
    const double b = ox * d_base.x() + oy * d_base.y(), c = ox * ox + oy * oy - r2;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = p.z() + t * d_base.z();
      if (t > 0.0 && t < hit.t && z >= o.z0 && z <= o.z1) {
        hit.t = t;
        hit.object = index;
        hit.face = 1;
        hit.normal = g.R_wb * Eigen::Vector3d(ox + t * d_base.x(), oy + t * d_base.y(), 0.0) / o.radius;
      }
    }
  }
  if (d_base.z() != 0.0) {
    for (int end = 0; end < 2; ++end) {
      const double zc = end == 0 ? o.z1 : o.z0;
      const double t = (zc - p.z()) / d_base.z();
      if (t <= 0.0 || t >= hit.t) continue;
      const double x = ox + t * d_base.x(), y = oy + t * d_base.y();
      if (x * x + y * y > r2) continue;
      hit.t = t;
      hit.object = index;
      hit.face = end == 0 ? 2 : 3;
      hit.normal = g.R_wb.col(2) * (end == 0 ? 1.0 : -1.0);
    }
  }
}

}  // namespace omni_sim

// What the simulated camera's rays hit (ROS-free): spheres (the marker balls, distractors),
// vertical cylinders (the chassis and the masts in base_link, cylindrical obstacles in world)
// and vertical boxes (obstacles, in world), and the nearest hit along a ray.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace omni_sim {

// A shape the rays can hit. Spheres and boxes are in world; cylinders (vertical) in base_link,
// or in world when `in_world`.
struct RayShape {
  enum class Shape { Sphere, Cylinder, Box };
  Shape shape = Shape::Sphere;
  bool small = true;                       // sampled 4×4 everywhere in its box
  bool in_world = false;                   // a cylinder in world rather than base_link
  Eigen::Vector3d centre{0.0, 0.0, 0.0};   // sphere centre / axis or footprint centre x, y
  double radius = 0.0;
  double z0 = 0.0, z1 = 0.0;               // cylinder and box ends
  double half_x = 0.0, half_y = 0.0;       // box half sizes along its own x and y
  double cos_yaw = 1.0, sin_yaw = 0.0;     // box heading
  Eigen::Vector3d bgr{0.0, 0.0, 0.0};      // albedo × light, 0..255
  cv::Rect box;                            // pixels it may cover; empty when not seen
};

constexpr int kRayFaces = 8;

struct RayHit {
  double t = std::numeric_limits<double>::infinity();
  int object = -1;
  int face = 0;  // 0 sphere, 1 side, 2 top, 3 bottom; a box's sides 4 to 7 (kRayFaces in all)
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
  if (o.shape == RayShape::Shape::Box) {
    // Slabs in the box's own frame: the entry is the last of the three near-plane crossings.
    const double wx = g.camera.x() - o.centre.x(), wy = g.camera.y() - o.centre.y();
    const double p[3] = {o.cos_yaw * wx + o.sin_yaw * wy, -o.sin_yaw * wx + o.cos_yaw * wy, g.camera.z()};
    const double q[3] = {o.cos_yaw * d.x() + o.sin_yaw * d.y(), -o.sin_yaw * d.x() + o.cos_yaw * d.y(), d.z()};
    const double lo[3] = {-o.half_x, -o.half_y, o.z0}, hi[3] = {o.half_x, o.half_y, o.z1};
    double t_in = -std::numeric_limits<double>::infinity(), t_out = std::numeric_limits<double>::infinity();
    int axis = -1;
    double sign = 1.0;
    for (int k = 0; k < 3; ++k) {
      if (q[k] == 0.0) {
        if (p[k] < lo[k] || p[k] > hi[k]) return;
        continue;
      }
      double ta = (lo[k] - p[k]) / q[k], tb = (hi[k] - p[k]) / q[k];
      double s = -1.0;  // entering through the low face
      if (ta > tb) {
        std::swap(ta, tb);
        s = 1.0;
      }
      if (ta > t_in) {
        t_in = ta;
        axis = k;
        sign = s;
      }
      t_out = std::min(t_out, tb);
    }
    if (axis < 0 || t_in > t_out || t_in <= 0.0 || t_in >= hit.t) return;
    hit.t = t_in;
    hit.object = index;
    hit.face = axis == 2 ? (sign > 0.0 ? 2 : 3) : 4 + 2 * axis + (sign > 0.0 ? 1 : 0);
    if (axis == 2) {
      hit.normal = Eigen::Vector3d(0.0, 0.0, sign);
    } else {
      const double nx = axis == 0 ? sign : 0.0, ny = axis == 1 ? sign : 0.0;
      hit.normal = Eigen::Vector3d(o.cos_yaw * nx - o.sin_yaw * ny, o.sin_yaw * nx + o.cos_yaw * ny, 0.0);
    }
    return;
  }
  const Eigen::Vector3d& p = o.in_world ? g.camera : g.camera_base;
  const Eigen::Vector3d& db = o.in_world ? d : d_base;
  static const Eigen::Matrix3d kIdentity = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d& R_wb = o.in_world ? kIdentity : g.R_wb;
  const double ox = p.x() - o.centre.x(), oy = p.y() - o.centre.y();
  const double r2 = o.radius * o.radius;
  const double a = db.x() * db.x() + db.y() * db.y();
  if (a > 0.0) {
    const double b = ox * db.x() + oy * db.y(), c = ox * ox + oy * oy - r2;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = p.z() + t * db.z();
      if (t > 0.0 && t < hit.t && z >= o.z0 && z <= o.z1) {
        hit.t = t;
        hit.object = index;
        hit.face = 1;
        hit.normal = R_wb * Eigen::Vector3d(ox + t * db.x(), oy + t * db.y(), 0.0) / o.radius;
      }
    }
  }
  if (db.z() != 0.0) {
    for (int end = 0; end < 2; ++end) {
      const double zc = end == 0 ? o.z1 : o.z0;
      const double t = (zc - p.z()) / db.z();
      if (t <= 0.0 || t >= hit.t) continue;
      const double x = ox + t * db.x(), y = oy + t * db.y();
      if (x * x + y * y > r2) continue;
      hit.t = t;
      hit.object = index;
      hit.face = end == 0 ? 2 : 3;
      hit.normal = R_wb.col(2) * (end == 0 ? 1.0 : -1.0);
    }
  }
}

}  // namespace omni_sim

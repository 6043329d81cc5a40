#include "omni_description/urdf_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <urdf_parser/urdf_parser.h>

namespace omni_description {
namespace {

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << pose.position.x, pose.position.y, pose.position.z;
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z).normalized().toRotationMatrix();
  return t;
}

// A link's inertia tensor in its inertial frame.
Eigen::Matrix3d inertiaOf(const urdf::Inertial& in) {
  Eigen::Matrix3d m;
  m << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return m;
}

// Transform from `base_link` to the frame of `link`, through fixed joints only: geometry
// that moved with a joint would not be geometry of the base.
Eigen::Isometry3d linkInBase(const urdf::ModelInterface& model, std::string link,
                             const std::string& base_link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  while (link != base_link) {
    urdf::LinkConstSharedPtr l = model.getLink(link);
    if (!l || !l->parent_joint)
      throw std::runtime_error("link '" + link + "' is not below link '" + base_link + "'");
    if (l->parent_joint->type != urdf::Joint::FIXED)
      throw std::runtime_error("link '" + link + "' hangs from the moving joint '" +
                               l->parent_joint->name + "'");
    t = toEigen(l->parent_joint->parent_to_joint_origin_transform) * t;
    link = l->parent_joint->parent_link_name;
  }
  return t;
}

// Transform from `base_link` to the frame of `joint` (its origin, before motion).
Eigen::Isometry3d jointInBase(const urdf::ModelInterface& model, const urdf::Joint& joint,
                              const std::string& base_link) {
  return linkInBase(model, joint.parent_link_name, base_link) *
         toEigen(joint.parent_to_joint_origin_transform);
}

// The link's first collision cylinder and its origin.
std::pair<const urdf::Cylinder*, urdf::Pose> collisionCylinder(const urdf::Link& link) {
  std::vector<urdf::CollisionSharedPtr> all = link.collision_array;
  if (all.empty() && link.collision) all.push_back(link.collision);
  for (const auto& collision : all) {
    if (collision && collision->geometry && collision->geometry->type == urdf::Geometry::CYLINDER)
      return {static_cast<const urdf::Cylinder*>(collision->geometry.get()), collision->origin};
  }
  throw std::runtime_error("link '" + link.name + "' has no collision cylinder");
}

double collisionCylinderRadius(const urdf::Link& link) {
  return collisionCylinder(link).first->radius;
}

urdf::ModelInterfaceSharedPtr parse(const std::string& urdf_xml, const std::string& base_link) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("robot_description is not a valid URDF");
  if (!model->getLink(base_link))
    throw std::runtime_error("URDF has no link '" + base_link + "'");
  return model;
}

}  // namespace

std::vector<std::string> defaultWheelJoints() {
  return {"wheel_0_joint", "wheel_1_joint", "wheel_2_joint", "wheel_3_joint"};
}

namespace {

std::vector<WheelGeometry> wheelGeometry(const urdf::ModelInterface& model,
                                         const std::vector<std::string>& joint_names,
                                         const std::string& base_link) {
  std::vector<WheelGeometry> wheels;
  for (const std::string& name : joint_names) {
    urdf::JointConstSharedPtr joint = model.getJoint(name);
    if (!joint) throw std::runtime_error("URDF has no joint '" + name + "'");
    if (joint->type != urdf::Joint::CONTINUOUS && joint->type != urdf::Joint::REVOLUTE)
      throw std::runtime_error("joint '" + name + "' must be continuous or revolute");
    urdf::LinkConstSharedPtr child = model.getLink(joint->child_link_name);
    if (!child) throw std::runtime_error("joint '" + name + "' has no child link");

    const Eigen::Isometry3d pose = jointInBase(model, *joint, base_link);
    const Eigen::Vector3d axle =
        pose.linear() * Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
    const Eigen::Vector3d drive = axle.cross(Eigen::Vector3d::UnitZ());
    if (drive.head<2>().norm() < 1e-6)
      throw std::runtime_error("joint '" + name + "' has a vertical axle; it cannot drive");

    WheelGeometry w;
    w.joint_name = name;
    w.position = pose.translation().head<2>();
    w.drive_direction = drive.head<2>().normalized();
    w.radius = collisionCylinderRadius(*child);
    wheels.push_back(w);
  }
  return wheels;
}

}  // namespace

std::vector<WheelGeometry> wheelGeometryFromUrdf(const std::string& urdf_xml,
                                                 const std::vector<std::string>& joint_names,
                                                 const std::string& base_link) {
  return wheelGeometry(*parse(urdf_xml, base_link), joint_names, base_link);
}

SimRobotModel simModelFromUrdf(const std::string& urdf_xml, const std::vector<std::string>& joint_names,
                               const std::string& base_link, const std::string& chassis_link) {
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_xml, base_link);
  SimRobotModel out;

  // Mass, COM and inertia of all links, composed in base_link (parallel-axis theorem).
  struct Part { double mass; Eigen::Vector3d com; Eigen::Matrix3d inertia; };
  std::vector<Part> parts;
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  for (const auto& link : links) {
    if (!link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    // A wheel's mass is where its joint is: compose through that joint at zero angle.
    const Eigen::Isometry3d link_pose =
        link->name == base_link ? Eigen::Isometry3d::Identity()
        : link->parent_joint && link->parent_joint->type != urdf::Joint::FIXED
            ? jointInBase(*model, *link->parent_joint, base_link)
            : linkInBase(*model, link->name, base_link);
    const Eigen::Isometry3d frame = link_pose * toEigen(in.origin);
    parts.push_back({in.mass, frame.translation(), frame.linear() * inertiaOf(in) * frame.linear().transpose()});
    out.mass += in.mass;
    out.com += in.mass * frame.translation();
  }
  if (!(out.mass > 0.0)) throw std::runtime_error("URDF has no link with a positive mass");
  out.com /= out.mass;
  for (const Part& p : parts) {
    const Eigen::Vector3d r = p.com - out.com;
    out.inertia += p.inertia + p.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }

  // The chassis collision cylinder, if the URDF has one; otherwise the defaults stand.
  urdf::LinkConstSharedPtr chassis = model->getLink(chassis_link);
  if (chassis) {
    const auto [cylinder, origin] = collisionCylinder(*chassis);
    out.body_radius = cylinder->radius;
    out.body_height = cylinder->length;
    out.body_z = (linkInBase(*model, chassis_link, base_link) * toEigen(origin)).translation().z();
  }

  // Checks the joints and reads the radii once, from the model parsed here.
  const std::vector<WheelGeometry> wheels = wheelGeometry(*model, joint_names, base_link);
  for (std::size_t i = 0; i < joint_names.size(); ++i) {
    const std::string& name = joint_names[i];
    urdf::JointConstSharedPtr joint = model->getJoint(name);
    urdf::LinkConstSharedPtr link = model->getLink(joint->child_link_name);
    const Eigen::Isometry3d pose = jointInBase(*model, *joint, base_link);
    SimWheel sw;
    sw.joint_name = name;
    sw.hub = pose.translation();
    sw.axle = (pose.linear() * Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z)).normalized();
    sw.radius = wheels[i].radius;
    sw.width = collisionCylinder(*link).first->length;
    if (link->inertial) {
      // Inertia about the axle, from the link's inertia tensor in the joint frame.
      const urdf::Inertial& in = *link->inertial;
      const Eigen::Matrix3d r = toEigen(in.origin).linear();
      const Eigen::Vector3d a = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
      sw.axle_inertia = a.dot(r * inertiaOf(in) * r.transpose() * a);
    }
    out.wheels.push_back(sw);
  }
  return out;
}

std::vector<MarkerGeometry> markersFromUrdf(const std::string& urdf_xml,
                                            const std::vector<std::string>& links,
                                            const std::string& base_link) {
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_xml, base_link);
  std::vector<MarkerGeometry> out;
  for (const std::string& name : links) {
    urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link) throw std::runtime_error("URDF has no link '" + name + "'");
    std::vector<urdf::VisualSharedPtr> visuals = link->visual_array;
    if (visuals.empty() && link->visual) visuals.push_back(link->visual);
    const urdf::Visual* sphere = nullptr;
    for (const auto& v : visuals)
      if (v && v->geometry && v->geometry->type == urdf::Geometry::SPHERE) {
        sphere = v.get();
        break;
      }
    if (!sphere) throw std::runtime_error("marker link '" + name + "' has no sphere visual");
    MarkerGeometry m;
    m.link = name;
    m.position = (linkInBase(*model, name, base_link) * toEigen(sphere->origin)).translation();
    m.radius = static_cast<const urdf::Sphere*>(sphere->geometry.get())->radius;
    urdf::MaterialSharedPtr material = sphere->material;
    if (!material && !sphere->material_name.empty()) material = model->getMaterial(sphere->material_name);
    if (material) m.rgba << material->color.r, material->color.g, material->color.b, material->color.a;
    out.push_back(m);
  }
  return out;
}

namespace {

// How far a shape reaches along the unit direction e from its centre, given its pose in
// base_link (for a cylinder: its axis is the z of that pose).
double reach(const urdf::Geometry& g, const Eigen::Matrix3d& r, const Eigen::Vector3d& e) {
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      return static_cast<const urdf::Sphere&>(g).radius;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      const double along = std::abs(e.dot(r.col(2)));
      return along * 0.5 * c.length + c.radius * std::sqrt(std::max(0.0, 1.0 - along * along));
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      return 0.5 * (std::abs(e.dot(r.col(0))) * b.dim.x + std::abs(e.dot(r.col(1))) * b.dim.y +
                    std::abs(e.dot(r.col(2))) * b.dim.z);
    }
    default:
      throw std::runtime_error("robot hull: a mesh shape has no known bound");
  }
}

}  // namespace

RobotHull hullFromUrdf(const std::string& urdf_xml, const std::string& base_link) {
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_xml, base_link);
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  RobotHull hull;
  for (const auto& link : links) {
    // The link's frame in base_link, through its joint at angle zero if it moves.
    const Eigen::Isometry3d link_pose =
        link->name == base_link ? Eigen::Isometry3d::Identity()
        : link->parent_joint && link->parent_joint->type != urdf::Joint::FIXED
            ? jointInBase(*model, *link->parent_joint, base_link)
            : linkInBase(*model, link->name, base_link);
    std::vector<std::pair<const urdf::Geometry*, urdf::Pose>> shapes;
    for (const auto& v : link->visual_array)
      if (v && v->geometry) shapes.emplace_back(v->geometry.get(), v->origin);
    for (const auto& c : link->collision_array)
      if (c && c->geometry) shapes.emplace_back(c->geometry.get(), c->origin);
    if (link->visual_array.empty() && link->visual && link->visual->geometry)
      shapes.emplace_back(link->visual->geometry.get(), link->visual->origin);
    if (link->collision_array.empty() && link->collision && link->collision->geometry)
      shapes.emplace_back(link->collision->geometry.get(), link->collision->origin);
    if (shapes.empty()) continue;
    HullPart part;
    part.link = link->name;
    part.support.assign(HullPart::kDirections, -std::numeric_limits<double>::infinity());
    for (const auto& [geometry, origin] : shapes) {
      const Eigen::Isometry3d pose = link_pose * toEigen(origin);
      const Eigen::Vector3d& c = pose.translation();
      part.height = std::max(part.height, c.z() + reach(*geometry, pose.linear(), Eigen::Vector3d::UnitZ()));
      for (int k = 0; k < HullPart::kDirections; ++k) {
        const double a = 2.0 * M_PI * k / HullPart::kDirections;
        const Eigen::Vector3d e(std::cos(a), std::sin(a), 0.0);
        double& s = part.support[static_cast<std::size_t>(k)];
        s = std::max(s, c.dot(e) + reach(*geometry, pose.linear(), e));
      }
    }
    hull.height = std::max(hull.height, part.height);
    for (const double s : part.support) hull.radius = std::max(hull.radius, s);
    hull.parts.push_back(std::move(part));
  }
  if (hull.parts.empty()) throw std::runtime_error("robot hull: the URDF has no shape");
  // The sampled directions miss a shape's farthest point by at most 1 - cos(2.5 deg).
  hull.radius /= std::cos(M_PI / HullPart::kDirections);
  return hull;
}

std::vector<Eigen::Vector2d> outline(const HullPart& part, double grow) {
  // Each vertex is where two neighbouring support lines meet.
  const int n = static_cast<int>(part.support.size());
  std::vector<Eigen::Vector2d> vertices;
  vertices.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double a0 = 2.0 * M_PI * k / n, a1 = 2.0 * M_PI * (k + 1) / n;
    Eigen::Matrix2d lines;
    lines << std::cos(a0), std::sin(a0), std::cos(a1), std::sin(a1);
    const Eigen::Vector2d offsets(part.support[static_cast<std::size_t>(k)] + grow,
                                  part.support[static_cast<std::size_t>((k + 1) % n)] + grow);
    vertices.push_back(lines.inverse() * offsets);
  }
  return vertices;
}

}  // namespace omni_description

#include "omni_control/urdf_geometry.hpp"

#include <stdexcept>

#include <Eigen/Geometry>
#include <urdf_parser/urdf_parser.h>

namespace omni_control {
namespace {

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << pose.position.x, pose.position.y, pose.position.z;
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z).normalized().toRotationMatrix();
  return t;
}

// Transform from `base_link` to the frame of `joint` (its origin, before motion).
Eigen::Isometry3d jointInBase(const urdf::ModelInterface& model, const urdf::Joint& joint,
                              const std::string& base_link) {
  Eigen::Isometry3d t = toEigen(joint.parent_to_joint_origin_transform);
  std::string link = joint.parent_link_name;
  while (link != base_link) {
    urdf::LinkConstSharedPtr l = model.getLink(link);
    if (!l || !l->parent_joint)
      throw std::runtime_error("joint '" + joint.name + "' is not below link '" + base_link + "'");
    if (l->parent_joint->type != urdf::Joint::FIXED)
      throw std::runtime_error("joint '" + joint.name + "' hangs from the moving joint '" +
                               l->parent_joint->name + "'");
    t = toEigen(l->parent_joint->parent_to_joint_origin_transform) * t;
    link = l->parent_joint->parent_link_name;
  }
  return t;
}

double collisionCylinderRadius(const urdf::Link& link) {
  for (const auto& collision : link.collision_array) {
    if (collision && collision->geometry && collision->geometry->type == urdf::Geometry::CYLINDER)
      return std::static_pointer_cast<urdf::Cylinder>(collision->geometry)->radius;
  }
  if (link.collision && link.collision->geometry &&
      link.collision->geometry->type == urdf::Geometry::CYLINDER)
    return std::static_pointer_cast<urdf::Cylinder>(link.collision->geometry)->radius;
  throw std::runtime_error("wheel link '" + link.name + "' has no collision cylinder");
}

}  // namespace

std::vector<std::string> defaultWheelJoints() {
  return {"wheel_0_joint", "wheel_1_joint", "wheel_2_joint", "wheel_3_joint"};
}

std::vector<WheelGeometry> wheelGeometryFromUrdf(const std::string& urdf_xml,
                                                 const std::vector<std::string>& joint_names,
                                                 const std::string& base_link) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("robot_description is not a valid URDF");
  if (!model->getLink(base_link))
    throw std::runtime_error("URDF has no link '" + base_link + "'");

  std::vector<WheelGeometry> wheels;
  for (const std::string& name : joint_names) {
    urdf::JointConstSharedPtr joint = model->getJoint(name);
    if (!joint) throw std::runtime_error("URDF has no joint '" + name + "'");
    if (joint->type != urdf::Joint::CONTINUOUS && joint->type != urdf::Joint::REVOLUTE)
      throw std::runtime_error("joint '" + name + "' must be continuous or revolute");
    urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
    if (!child) throw std::runtime_error("joint '" + name + "' has no child link");

    const Eigen::Isometry3d pose = jointInBase(*model, *joint, base_link);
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

}  // namespace omni_control

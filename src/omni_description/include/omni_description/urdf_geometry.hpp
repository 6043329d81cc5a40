// Reads the wheel layout from a URDF (urdfdom; ROS-free).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_description/sim_model.hpp"
#include "omni_description/wheel_geometry.hpp"

namespace omni_description {

// For each named joint (continuous or revolute): its position and axle in `base_link`,
// composed through the kinematic tree, and the radius of the child link's collision
// cylinder. The drive direction is axle × ẑ: the way the hub moves for a positive joint
// speed when the wheel rolls on the floor. Throws std::runtime_error naming what is
// missing or wrong.
std::vector<WheelGeometry> wheelGeometryFromUrdf(const std::string& urdf_xml,
                                                 const std::vector<std::string>& joint_names,
                                                 const std::string& base_link = "base_link");

// What the physics simulation needs: total mass, COM and inertia of every link's inertial
// (composed about the COM), the chassis collision cylinder, and the wheels' hubs, axles,
// radii and axle inertias. Throws std::runtime_error naming what is missing.
SimRobotModel simModelFromUrdf(const std::string& urdf_xml, const std::vector<std::string>& joint_names,
                               const std::string& base_link = "base_link",
                               const std::string& chassis_link = "chassis_link");

// A colour marker (ping-pong ball) of the robot: its sphere visual in base_link.
struct MarkerGeometry {
  std::string link;
  Eigen::Vector3d position{0.0, 0.0, 0.0};  // ball centre in base_link (m)
  double radius = 0.0;                       // m
  Eigen::Vector4d rgba{1.0, 1.0, 1.0, 1.0};  // the visual's material colour, if given
};

// The sphere visuals of the named links (by default the blue centre ball and the green
// heading ball). Throws std::runtime_error naming what is missing.
std::vector<MarkerGeometry> markersFromUrdf(
    const std::string& urdf_xml,
    const std::vector<std::string>& links = {"marker_center_link", "marker_heading_link"},
    const std::string& base_link = "base_link");

// The vertical cylinder about base_link's z axis that holds the whole robot: every visual and
// collision shape of every link (cylinders, spheres, boxes), from the floor up to the top of
// the highest one. Links below moving joints are taken at joint angle zero: a wheel and its
// rollers turn inside the wheel's own cylinder. What an overhead camera sees of the robot lies
// inside it. Throws std::runtime_error for a URDF with no shape, or with a mesh (no bound known).
//
// The same, link by link: each link's shapes bounded by a vertical prism on a convex outline,
// the intersection of its support half-planes in 72 horizontal directions. Their union is much
// tighter than the whole hull (the marker balls on their masts are not a 0.17 m wide drum).
// Each prism stands on the floor: from above nothing under a part is seen as floor either. A
// turning wheel stays inside its outline: its rollers lie inside its tyre.
struct HullPart {
  static constexpr int kDirections = 72;
  std::string link;
  std::vector<double> support;  // m: in base_link direction 2 pi k / kDirections, how far the link reaches
  double height = 0.0;          // m, the top above the floor
};
// The outline of a part, grown by `grow` (m), as a counter-clockwise polygon in base_link.
std::vector<Eigen::Vector2d> outline(const HullPart& part, double grow = 0.0);

struct RobotHull {
  double radius = 0.0;  // m, from the z axis of base_link
  double height = 0.0;  // m, above the floor (z = 0 of base_link)
  std::vector<HullPart> parts;  // one per link with a shape
};
RobotHull hullFromUrdf(const std::string& urdf_xml, const std::string& base_link = "base_link");

// The default wheel joint names, in the order of the paper's eq. 1.
std::vector<std::string> defaultWheelJoints();

}  // namespace omni_description

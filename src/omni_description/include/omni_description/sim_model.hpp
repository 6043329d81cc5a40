// What the physics simulation needs to know about the robot, as simModelFromUrdf
// (urdf_geometry.hpp) reads it from the URDF.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace omni_description {

struct SimWheel {
  std::string joint_name;
  Eigen::Vector3d hub{0.0, 0.0, 0.0};   // wheel centre in base_link (m)
  Eigen::Vector3d axle{1.0, 0.0, 0.0};  // unit joint axis in base_link
  double radius = 0.05;                 // collision cylinder (m)
  double width = 0.03;                  // m
  double axle_inertia = 0.0;            // kg·m² about the axle (wheel only, no motor)
};

struct SimRobotModel {
  double mass = 0.0;                              // kg, whole robot (chassis, wheels, markers)
  Eigen::Vector3d com{0.0, 0.0, 0.0};             // in base_link
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, base_link axes
  double body_radius = 0.13;                      // chassis collision cylinder
  double body_height = 0.06;
  double body_z = 0.08;                           // its centre height in base_link
  std::vector<SimWheel> wheels;
};

}  // namespace omni_description

// Kinematics of an N-omniwheel base (ROS-free, Eigen).
//
// Each wheel i sits at p_i in the base frame and pushes along its unit drive direction
// d_i (its rollers let it slide freely across d_i). Its rim speed for a body twist
// (vx, vy, wz) is
//     v_i = d_i · (v + wz ẑ × p_i) = d_ix vx + d_iy vy + (p_ix d_iy − p_iy d_ix) wz,
// which for the paper's four wheels at 90° is eq. 1 with heading 0. With N > 3 wheels
// forward kinematics is a least-squares fit, and its residual lies in the
// (N − 3)-dimensional left null space of the wheel matrix.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_description/wheel_geometry.hpp"

namespace omni_control {

// Planar twist: linear (vx, vy) in m/s and angular wz in rad/s.
struct Twist2D {
  double vx = 0.0;
  double vy = 0.0;
  double wz = 0.0;
  Eigen::Vector3d vector() const { return {vx, vy, wz}; }
  static Twist2D fromVector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
};

// Planar pose: position (x, y) in m and heading yaw in rad.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// The layout comes from the URDF reader, which owns the struct.
using omni_description::WheelGeometry;

class OmniKinematics {
 public:
  struct Forward {
    Twist2D twist;             // least-squares body twist
    Eigen::VectorXd residual;  // rim speeds the fit cannot explain (m/s), one per wheel
    // Wheel-consistency measure: norm of the residual (m/s). It is zero whenever the
    // wheels agree with some rigid motion, which includes slip shared by all wheels.
    double inconsistency = 0.0;
  };

  // Throws std::invalid_argument for fewer than three wheels, a non-positive radius,
  // a zero drive direction, or a layout that cannot produce every planar twist.
  explicit OmniKinematics(std::vector<WheelGeometry> wheels);

  std::size_t size() const { return wheels_.size(); }
  const std::vector<WheelGeometry>& wheels() const { return wheels_; }
  // N×3 matrix mapping a body twist to rim speeds.
  const Eigen::MatrixXd& bodyMatrix() const { return body_matrix_; }
  // N×3 matrix mapping a world-frame twist at `heading` to rim speeds: the paper's B⁻¹.
  Eigen::MatrixXd worldMatrix(double heading) const;
  // Orthonormal N×(N−3) basis of the residual space.
  const Eigen::MatrixXd& residualBasis() const { return residual_basis_; }

  Eigen::VectorXd rimSpeeds(const Twist2D& body) const;
  Eigen::VectorXd jointVelocities(const Twist2D& body) const;  // rad/s
  Forward forwardFromRimSpeeds(const Eigen::VectorXd& rim) const;
  Forward forwardFromJointVelocities(const Eigen::VectorXd& joint) const;
  Eigen::VectorXd rimFromJoint(const Eigen::VectorXd& joint) const;

  // Scales all speeds by one factor so that none exceeds `limit` in magnitude, which
  // keeps the direction of motion. Returns the factor applied (1 when none needed).
  static double saturate(Eigen::VectorXd& speeds, double limit);

 private:
  std::vector<WheelGeometry> wheels_;
  Eigen::VectorXd radii_;
  Eigen::MatrixXd body_matrix_;
  Eigen::MatrixXd pseudo_inverse_;
  Eigen::MatrixXd residual_basis_;
};

// Wraps an angle to (−π, π].
double wrapAngle(double angle);

}  // namespace omni_control

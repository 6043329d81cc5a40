#include "omni_control/kinematics.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/SVD>

namespace omni_control {

OmniKinematics::OmniKinematics(std::vector<WheelGeometry> wheels) : wheels_(std::move(wheels)) {
  const auto n = static_cast<Eigen::Index>(wheels_.size());
  if (n < 3)
    throw std::invalid_argument("a holonomic base needs at least 3 wheels, got " +
                                std::to_string(n));
  body_matrix_.resize(n, 3);
  radii_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    WheelGeometry& w = wheels_[static_cast<std::size_t>(i)];
    if (!(w.radius > 0.0) || !std::isfinite(w.radius))
      throw std::invalid_argument("wheel '" + w.joint_name + "' has radius " +
                                  std::to_string(w.radius) + "; it must be > 0");
    const double norm = w.drive_direction.norm();
    if (!(norm > 1e-9) || !std::isfinite(norm))
      throw std::invalid_argument("wheel '" + w.joint_name + "' has no drive direction");
    w.drive_direction /= norm;
    const Eigen::Vector2d& d = w.drive_direction;
    const Eigen::Vector2d& p = w.position;
    body_matrix_.row(i) << d.x(), d.y(), p.x() * d.y() - p.y() * d.x();
    radii_(i) = w.radius;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(body_matrix_, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  if (sigma(2) < 1e-6 * std::max(1.0, sigma(0)))
    throw std::invalid_argument(
        "wheel layout is degenerate: the wheels cannot produce every planar twist");
  pseudo_inverse_ = svd.matrixV() * sigma.cwiseInverse().asDiagonal() *
                    svd.matrixU().leftCols(3).transpose();
  residual_basis_ = svd.matrixU().rightCols(n - 3);
}

Eigen::MatrixXd OmniKinematics::worldMatrix(double heading) const {
  // World velocity -> body velocity is a rotation by −heading on the linear part.
  Eigen::Matrix3d world_to_body = Eigen::Matrix3d::Identity();
  const double c = std::cos(heading), s = std::sin(heading);
  world_to_body.topLeftCorner<2, 2>() << c, s, -s, c;
  return body_matrix_ * world_to_body;
}

Eigen::VectorXd OmniKinematics::rimSpeeds(const Twist2D& body) const {
  return body_matrix_ * body.vector();
}

Eigen::VectorXd OmniKinematics::jointVelocities(const Twist2D& body) const {
  return rimSpeeds(body).cwiseQuotient(radii_);
}

Eigen::VectorXd OmniKinematics::rimFromJoint(const Eigen::VectorXd& joint) const {
  if (joint.size() != radii_.size())
    throw std::invalid_argument("expected " + std::to_string(radii_.size()) + " wheel values, got " +
                                std::to_string(joint.size()));
  return joint.cwiseProduct(radii_);
}

OmniKinematics::Forward OmniKinematics::forwardFromRimSpeeds(const Eigen::VectorXd& rim) const {
  if (rim.size() != radii_.size())
    throw std::invalid_argument("expected " + std::to_string(radii_.size()) + " wheel values, got " +
                                std::to_string(rim.size()));
  Forward out;
  out.twist = Twist2D::fromVector(pseudo_inverse_ * rim);
  out.residual = residual_basis_ * (residual_basis_.transpose() * rim);
  out.inconsistency = out.residual.norm();
  return out;
}

OmniKinematics::Forward OmniKinematics::forwardFromJointVelocities(
    const Eigen::VectorXd& joint) const {
  return forwardFromRimSpeeds(rimFromJoint(joint));
}

double OmniKinematics::saturate(Eigen::VectorXd& speeds, double limit) {
  const double peak = speeds.size() ? speeds.cwiseAbs().maxCoeff() : 0.0;
  if (!(peak > limit)) return 1.0;
  const double scale = limit / peak;
  speeds *= scale;
  return scale;
}

double wrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * M_PI);
  return angle <= -M_PI ? angle + 2.0 * M_PI : angle;
}

}  // namespace omni_control

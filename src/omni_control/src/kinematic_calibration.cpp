#include "omni_control/kinematic_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "omni_control/base_controller.hpp"

namespace omni_control {

namespace {

// Two standard errors: about 95 % for the tens of degrees of freedom a pattern gives.
constexpr double kConfidenceFactor = 1.96;
// Below this ratio of smallest to largest singular value (columns scaled to unit norm), the
// columns are near-dependent: some radius and l are not told apart.
constexpr double kMinConditioning = 1e-3;

std::string formatMetres(double value) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << value << " m";
  return s.str();
}

}  // namespace

KinematicCalibration::KinematicCalibration(std::vector<WheelGeometry> nominal) : nominal_(std::move(nominal)) {
  if (nominal_.size() < 3)
    throw std::invalid_argument("a calibration needs at least 3 wheels, got " + std::to_string(nominal_.size()));
  lever_.resize(static_cast<Eigen::Index>(nominal_.size()));
  for (std::size_t i = 0; i < nominal_.size(); ++i) {
    WheelGeometry& w = nominal_[i];
    const double norm = w.drive_direction.norm();
    if (!(norm > 1e-9) || !(w.position.norm() > 1e-9))
      throw std::invalid_argument("wheel '" + w.joint_name + "' has no drive direction or sits at the centre");
    w.drive_direction /= norm;
    const Eigen::Vector2d p = w.position.normalized();
    lever_(static_cast<Eigen::Index>(i)) = p.x() * w.drive_direction.y() - p.y() * w.drive_direction.x();
  }
}

void KinematicCalibration::addStretch(const std::vector<CalibrationSample>& samples) {
  if (samples.size() < 2) throw std::invalid_argument("a stretch needs at least 2 samples, got " +
                                                      std::to_string(samples.size()));
  const auto n = static_cast<Eigen::Index>(nominal_.size());
  for (const CalibrationSample& s : samples) {
    if (s.joints.size() != n)
      throw std::invalid_argument("a sample has " + std::to_string(s.joints.size()) + " joint positions, not " +
                                  std::to_string(n));
    if (!s.joints.allFinite() || !std::isfinite(s.camera.x) || !std::isfinite(s.camera.y) ||
        !std::isfinite(s.camera.yaw))
      throw std::invalid_argument("a sample holds a non-finite value");
  }
  // The fixes at rest at each end, averaged into one (headings about the end's, unwrapped).
  auto still = [&](const CalibrationSample& s, const CalibrationSample& end) {
    return (s.joints - end.joints).cwiseAbs().maxCoeff() <= kRestTolerance;
  };
  std::size_t first = 0, last = samples.size() - 1;
  while (first + 1 < last && still(samples[first + 1], samples.front())) ++first;
  while (last > first + 1 && still(samples[last - 1], samples.back())) --last;
  auto mean = [&](std::size_t from, std::size_t to) {
    Pose2D m{0.0, 0.0, 0.0};
    const Pose2D& ref = samples[from].camera;
    for (std::size_t k = from; k <= to; ++k) {
      m.x += samples[k].camera.x;
      m.y += samples[k].camera.y;
      m.yaw += wrapAngle(samples[k].camera.yaw - ref.yaw);
    }
    const double n = static_cast<double>(to - from + 1);
    return Pose2D{m.x / n, m.y / n, ref.yaw + m.yaw / n};
  };
  std::vector<Pose2D> track{mean(0, first)};
  for (std::size_t k = first + 1; k < last; ++k) track.push_back(samples[k].camera);
  track.push_back(mean(last, samples.size() - 1));

  // The body-frame displacement, each camera step turned by its mid heading: exact for
  // steps of constant twist, and the noise of the fixes in between nearly cancels.
  Stretch row{Eigen::Vector2d::Zero(), 0.0, samples.back().joints - samples.front().joints};
  for (std::size_t k = 0; k + 1 < track.size(); ++k) {
    const Pose2D& a = track[k];
    const Pose2D& b = track[k + 1];
    const double turn = wrapAngle(b.yaw - a.yaw);
    const double mid = a.yaw + 0.5 * turn;
    const double dx = b.x - a.x, dy = b.y - a.y;
    row.body_displacement += Eigen::Vector2d(std::cos(mid) * dx + std::sin(mid) * dy,
                                             -std::sin(mid) * dx + std::cos(mid) * dy);
    row.turn += turn;
  }
  rows_.push_back(std::move(row));
}

KinematicFit KinematicCalibration::fit() const {
  const auto n = static_cast<Eigen::Index>(nominal_.size());
  const auto w = static_cast<Eigen::Index>(rows_.size());
  if (w < 2) throw std::runtime_error("too little motion: " + std::to_string(w) + " stretch(es); at least 2");
  const double l_nominal = wheelDistance(nominal_);

  // What each parameter is seen by: rim travel from lines along each wheel, and from turning.
  double turning = 0.0;
  for (const Stretch& s : rows_) turning += s.turn * s.turn;
  turning = l_nominal * std::sqrt(turning);
  for (Eigen::Index i = 0; i < n; ++i) {
    double along = 0.0;
    for (const Stretch& s : rows_) along += std::pow(nominal_[i].drive_direction.dot(s.body_displacement), 2);
    along = std::sqrt(along);
    if (along < kMinTravel)
      throw std::runtime_error("no line along " + nominal_[i].joint_name + "'s drive direction: " +
                               formatMetres(along) + " of travel along it; at least " + formatMetres(kMinTravel));
  }
  if (turning < kMinTravel)
    throw std::runtime_error("no turn: " + formatMetres(turning) + " of rim travel from turning; at least " +
                             formatMetres(kMinTravel) + " (spins in place)");

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n * w, n + 1);
  Eigen::VectorXd b(n * w);
  for (Eigen::Index s = 0; s < w; ++s) {
    const Stretch& st = rows_[static_cast<std::size_t>(s)];
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index r = s * n + i;
      a(r, i) = st.joint_increments(i);
      a(r, n) = -lever_(i) * st.turn;
      b(r) = nominal_[i].drive_direction.dot(st.body_displacement);
    }
  }
  if (n * w <= n + 1) throw std::runtime_error("too little motion: fewer rows than unknowns");
  const Eigen::VectorXd scale = a.colwise().norm().transpose();
  if (!(scale.minCoeff() > 0.0)) throw std::runtime_error("a wheel never turned");
  const Eigen::MatrixXd scaled = a * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  if (sigma(sigma.size() - 1) < kMinConditioning * sigma(0))
    throw std::runtime_error(
        "the radii and l cannot be told apart: every stretch mixes lines and turns alike; drive pure lines "
        "and pure spins");
  const Eigen::VectorXd x = scale.cwiseInverse().asDiagonal() * svd.solve(b);

  const Eigen::VectorXd residual = a * x - b;
  const double dof = static_cast<double>(n * w - (n + 1));
  const double variance = residual.squaredNorm() / dof;
  // (AᵀA)⁻¹ through the scaled SVD: V Σ⁻² Vᵀ, unscaled.
  const Eigen::MatrixXd v = scale.cwiseInverse().asDiagonal() * svd.matrixV();
  const Eigen::VectorXd covariance_diagonal =
      (v * sigma.cwiseInverse().cwiseAbs2().asDiagonal() * v.transpose()).diagonal() * variance;

  KinematicFit fit;
  for (Eigen::Index i = 0; i < n; ++i) {
    fit.geometry.wheel_radius.push_back(x(i));
    fit.radius_ci.push_back(kConfidenceFactor * std::sqrt(covariance_diagonal(i)));
  }
  fit.geometry.wheel_distance = x(n);
  fit.wheel_distance_ci = kConfidenceFactor * std::sqrt(covariance_diagonal(n));
  fit.residual_rms = std::sqrt(residual.squaredNorm() / static_cast<double>(n * w));
  fit.stretches = rows_.size();
  return fit;
}

OdometryDrift odometryDrift(const std::vector<CalibrationSample>& samples, const OmniKinematics& kinematics) {
  OdometryDrift drift;
  if (samples.empty()) return drift;
  WheelOdometry odometry(kinematics);
  const Pose2D& start = samples.front().camera;
  odometry.reset(start.x, start.y, start.yaw);
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kinematics.size()));
  for (const CalibrationSample& s : samples) {
    odometry.update(s.joints, still);
    const double error = std::hypot(odometry.x() - s.camera.x, odometry.y() - s.camera.y);
    drift.max_position_error = std::max(drift.max_position_error, error);
    drift.final_position_error = error;
    drift.final_yaw_error = wrapAngle(odometry.yaw() - s.camera.yaw);
  }
  return drift;
}

}  // namespace omni_control

namespace omni_control {

double relativeChange(const WheelCalibration& a, const WheelCalibration& b) {
  if (a.wheel_radius.size() != b.wheel_radius.size())
    throw std::invalid_argument("the calibrations have different numbers of wheels");
  double change = std::abs(a.wheel_distance - b.wheel_distance) / std::abs(b.wheel_distance);
  for (std::size_t i = 0; i < a.wheel_radius.size(); ++i)
    change = std::max(change, std::abs(a.wheel_radius[i] - b.wheel_radius[i]) / std::abs(b.wheel_radius[i]));
  return change;
}

std::vector<std::vector<Pose2D>> calibrationLegs(const Eigen::Vector2d& centre, double heading, double size) {
  std::vector<std::vector<Pose2D>> legs;
  const Pose2D home{centre.x(), centre.y(), heading};
  for (double direction : {0.0, 0.5 * M_PI, 0.25 * M_PI, -0.25 * M_PI}) {
    const double a = heading + direction;
    legs.push_back({{centre.x() + size * std::cos(a), centre.y() + size * std::sin(a), heading}});
    legs.push_back({home});
  }
  for (double sense : {1.0, -1.0}) {
    std::vector<Pose2D> spin;
    for (int k = 1; k <= 3; ++k) spin.push_back({centre.x(), centre.y(), wrapAngle(heading + sense * k * 2.0 * M_PI / 3.0)});
    legs.push_back(spin);
  }
  return legs;
}

}  // namespace omni_control

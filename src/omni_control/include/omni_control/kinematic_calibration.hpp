// Effective wheel radii and centre-to-wheel distance l from encoder increments against the
// camera's view of the motion, by linear least squares (ROS-free, Eigen).
//
// Over a stretch of motion, wheel i's rim travels r_i Δθ_i. Rolling without slip, that is the
// base's travel along the wheel's drive direction d_i plus its turn times l k_i, where
// k_i = (p̂_i × d_i)_z is the wheel's lever direction (±1 for the paper's wheels):
//     r_i Δθ_i − k_i Δψ l = d_i · Δb,
// Δb being the body-frame displacement and Δψ the turn that the camera saw. Each stretch gives
// one such row per wheel, linear in (r_0 … r_{N−1}, l). Lines along every wheel's drive
// direction fix the radii; spins then fix l. Each stretch should start and end at rest, where
// the camera and the encoders agree in time: the sums then do not depend on their latency.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/kinematics.hpp"
#include "omni_control/wheel_calibration.hpp"

namespace omni_control {

// A camera fix (base_link in world) with the wheel joints' positions (rad) at its stamp.
struct CalibrationSample {
  Pose2D camera;
  Eigen::VectorXd joints;
};

struct KinematicFit {
  WheelCalibration geometry;
  std::vector<double> radius_ci;  // m, half-width of the 95 % confidence interval per wheel
  double wheel_distance_ci = 0.0;  // m, likewise
  double residual_rms = 0.0;       // m of rim travel the fit leaves unexplained, per row
  std::size_t stretches = 0;
};

class KinematicCalibration {
 public:
  // `nominal`: the URDF's wheels (positions and drive directions; radii only for reporting).
  // Throws std::invalid_argument for fewer than three wheels.
  explicit KinematicCalibration(std::vector<WheelGeometry> nominal);

  // One stretch of motion: consecutive fixes, at rest at both ends. The fixes at rest before
  // and after the motion (joints within kRestTolerance of the first's, or of the last's) are
  // averaged into one, which cuts the camera's noise where it counts. Throws
  // std::invalid_argument for fewer than two samples, a wrong joint count or a non-finite value.
  void addStretch(const std::vector<CalibrationSample>& samples);
  std::size_t stretches() const { return rows_.size(); }

  // The least-squares fit. Throws std::runtime_error, saying what motion is missing, when the
  // stretches cannot determine every radius and l: a wheel that barely turned, no line along
  // some wheel's drive direction, no turn, too few stretches.
  KinematicFit fit() const;

  // What the fit needs at least (m): rim travel from lines along each wheel, and from turning.
  static constexpr double kMinTravel = 0.1;
  // rad of every joint: still (0.05 mm of rim at r = 50 mm).
  static constexpr double kRestTolerance = 1e-3;

 private:
  struct Stretch {
    Eigen::Vector2d body_displacement;  // m, Δb
    double turn;                        // rad, Δψ
    Eigen::VectorXd joint_increments;   // rad, Δθ
  };
  std::vector<WheelGeometry> nominal_;
  Eigen::VectorXd lever_;  // k_i
  std::vector<Stretch> rows_;
};

// Dead reckoning through `kinematics` over consecutive samples, started at the first camera
// fix, against the camera: the largest position error (m) and the final heading error (rad).
struct OdometryDrift {
  double max_position_error = 0.0;
  double final_position_error = 0.0;
  double final_yaw_error = 0.0;
};
OdometryDrift odometryDrift(const std::vector<CalibrationSample>& samples, const OmniKinematics& kinematics);

}  // namespace omni_control

namespace omni_control {

// The largest relative difference of any radius or of l between two calibrations: what the
// iteration stops on.
double relativeChange(const WheelCalibration& a, const WheelCalibration& b);

// The calibration pattern's legs, each a path of waypoints (x, y, yaw) in world that starts and
// ends at rest: at `heading`, lines of `size` m from `centre` and back along the body's x, its y
// and both diagonals (every wheel rolls along its drive direction), then a full turn in place
// each way (which fixes l), in three steps of 120° (each the short way round).
std::vector<std::vector<Pose2D>> calibrationLegs(const Eigen::Vector2d& centre, double heading, double size);

}  // namespace omni_control

// A calibrated wheel geometry over the URDF's nominal one (ROS-free): the effective radius of
// each wheel and the centre-to-wheel distance l, as calibrate_kinematics writes them
// (`wheel_radius`, `wheel_distance`) and the base controller and the odometry load them.
#pragma once

#include <string>
#include <vector>

#include "omni_control/kinematics.hpp"

namespace omni_control {

struct WheelCalibration {
  std::vector<double> wheel_radius;  // m, one per wheel in the joints' order
  double wheel_distance = 0.0;       // m, from the base centre to every wheel
};

// How far a calibration may stray from the URDF: worn tyres, slip and a bent frame, not
// another robot. Beyond it the calibration (or the URDF) is wrong.
constexpr double kMaxCalibrationDeviation = 0.2;

// The mean distance of the wheels from the base centre (m).
double wheelDistance(const std::vector<WheelGeometry>& wheels);

// "" when `c` fits `nominal`: one finite radius per wheel and a finite distance, each within
// kMaxCalibrationDeviation of the nominal. Otherwise the message naming `prefix` + the field,
// the value and what is allowed.
std::string validate(const WheelCalibration& c, const std::vector<WheelGeometry>& nominal,
                     const std::string& prefix = "");

// The nominal wheels with the calibrated radii, each moved radially to the calibrated
// distance (the drive directions stay). Throws std::invalid_argument with validate()'s message.
std::vector<WheelGeometry> calibrated(std::vector<WheelGeometry> nominal, const WheelCalibration& c);

// The nominal wheels as a calibration (their radii and mean distance).
WheelCalibration nominalCalibration(const std::vector<WheelGeometry>& nominal);

}  // namespace omni_control

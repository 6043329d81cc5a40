#include "omni_control/wheel_calibration.hpp"

#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_control {

using omni_description::checkRange;
using omni_description::formatNumber;

double wheelDistance(const std::vector<WheelGeometry>& wheels) {
  double sum = 0.0;
  for (const WheelGeometry& w : wheels) sum += w.position.norm();
  return wheels.empty() ? 0.0 : sum / static_cast<double>(wheels.size());
}

std::string validate(const WheelCalibration& c, const std::vector<WheelGeometry>& nominal, const std::string& prefix) {
  const double lo = 1.0 - kMaxCalibrationDeviation, hi = 1.0 + kMaxCalibrationDeviation;
  const std::string band = " (within " + formatNumber(kMaxCalibrationDeviation * 100.0) + " % of the URDF's ";
  if (c.wheel_radius.size() != nominal.size())
    return prefix + "wheel_radius has " + std::to_string(c.wheel_radius.size()) + " values; allowed: " +
           std::to_string(nominal.size()) + " radii in m, one per wheel joint";
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    const double r = nominal[i].radius;
    if (std::string e = checkRange(prefix + "wheel_radius[" + std::to_string(i) + "]", c.wheel_radius[i], lo * r,
                                   hi * r, false);
        !e.empty())
      return e + " m" + band + formatNumber(r) + " m for " + nominal[i].joint_name + ")";
  }
  const double l = wheelDistance(nominal);
  if (std::string e = checkRange(prefix + "wheel_distance", c.wheel_distance, lo * l, hi * l, false); !e.empty())
    return e + " m" + band + formatNumber(l) + " m)";
  return {};
}

std::vector<WheelGeometry> calibrated(std::vector<WheelGeometry> nominal, const WheelCalibration& c) {
  if (const std::string e = validate(c, nominal); !e.empty()) throw std::invalid_argument(e);
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    WheelGeometry& w = nominal[i];
    w.radius = c.wheel_radius[i];
    const double distance = w.position.norm();
    if (distance > 0.0) w.position *= c.wheel_distance / distance;
  }
  return nominal;
}

WheelCalibration nominalCalibration(const std::vector<WheelGeometry>& nominal) {
  WheelCalibration c;
  for (const WheelGeometry& w : nominal) c.wheel_radius.push_back(w.radius);
  c.wheel_distance = wheelDistance(nominal);
  return c;
}

}  // namespace omni_control

#include "omni_sim/true_geometry.hpp"

#include <cmath>
#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_sim {

using omni_description::checkRange;
using omni_description::SimRobotModel;

namespace {

double nominalDistance(const SimRobotModel& model) {
  double sum = 0.0;
  for (const auto& w : model.wheels) sum += w.hub.head<2>().norm();
  return model.wheels.empty() ? 0.0 : sum / static_cast<double>(model.wheels.size());
}

}  // namespace

std::string validate(const TrueGeometry& truth, const SimRobotModel& model, const std::string& prefix) {
  const double lo = 1.0 - kMaxTrueGeometryDeviation, hi = 1.0 + kMaxTrueGeometryDeviation;
  if (!truth.radius_scale.empty()) {
    if (truth.radius_scale.size() != model.wheels.size())
      return prefix + "true_wheel_radius_scale has " + std::to_string(truth.radius_scale.size()) +
             " values; allowed: " + std::to_string(model.wheels.size()) + " (one per wheel) or none";
    for (double s : truth.radius_scale)
      if (std::string e = checkRange(prefix + "true_wheel_radius_scale", s, lo, hi, false); !e.empty()) return e;
  }
  if (truth.wheel_distance != 0.0) {
    const double l = nominalDistance(model);
    if (std::string e = checkRange(prefix + "true_wheel_distance", truth.wheel_distance, lo * l, hi * l, false);
        !e.empty())
      return e + " m (the URDF's " + omni_description::formatNumber(l) + " m within 20 %), or empty";
  }
  return {};
}

SimRobotModel withTrueGeometry(SimRobotModel model, const TrueGeometry& truth) {
  if (const std::string e = validate(truth, model); !e.empty()) throw std::invalid_argument(e);
  for (std::size_t i = 0; i < model.wheels.size(); ++i) {
    omni_description::SimWheel& w = model.wheels[i];
    if (!truth.radius_scale.empty()) {
      const double radius = truth.radius_scale[i] * w.radius;
      w.hub.z() += radius - w.radius;
      w.radius = radius;
    }
    const double distance = w.hub.head<2>().norm();
    if (truth.wheel_distance != 0.0 && distance > 0.0) w.hub.head<2>() *= truth.wheel_distance / distance;
  }
  return model;
}

}  // namespace omni_sim

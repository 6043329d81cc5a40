// The simulated robot's real wheel geometry, which may differ from the URDF that the
// controller believes: what a kinematic calibration has to find (ROS-free).
#pragma once

#include <string>
#include <vector>

#include "omni_description/sim_model.hpp"

namespace omni_sim {

struct TrueGeometry {
  std::vector<double> radius_scale;  // true radius over the URDF's, one per wheel; empty: all 1
  double wheel_distance = 0.0;       // m from the base centre to every hub; 0: the URDF's
};

// How far the truth may stray from the URDF: a wheel worn or swapped for another size, a
// frame bent, not another robot.
constexpr double kMaxTrueGeometryDeviation = 0.2;

// "" when allowed for `model`; otherwise the message naming `prefix` + the field, the value and
// what is allowed.
std::string validate(const TrueGeometry& truth, const omni_description::SimRobotModel& model,
                     const std::string& prefix = "");

// `model` with the true geometry: each radius scaled, each hub moved radially to the true
// distance. A hub also rises by its radius change, so that every tyre still touches the floor
// where the URDF's does and the chassis stays level with equal loads. Throws
// std::invalid_argument with validate()'s message.
omni_description::SimRobotModel withTrueGeometry(omni_description::SimRobotModel model, const TrueGeometry& truth);

}  // namespace omni_sim

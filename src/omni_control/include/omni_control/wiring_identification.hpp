// Which joint's station drives which wheel, and which way it pushes, from slow body motions
// seen by the camera (ROS-free): the wheel check under the camera. The trials command body
// displacements through the nominal inverse kinematics; the robot moves as its wheels really
// push, the least-squares rigid motion of their rims (forward kinematics) when they disagree.
// Every signed permutation of the stations is scored against the camera's displacements (with
// one free scale over all trials, for slip);
// the best one gives the mirrored units (sign -1) and the swapped cables.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "omni_control/kinematics.hpp"

namespace omni_control {

struct WiringTrial {
  Twist2D commanded;  // body displacement commanded (m, m, rad), base frame at the start
  Twist2D observed;   // the displacement the camera saw, in the same frame
};

struct Wiring {
  // station_of[p]: the joint whose command turns the wheel at joint p's place.
  std::vector<std::size_t> station_of;
  // sign[p]: +1 when that wheel pushes the way the URDF says for a positive command, -1 mirrored.
  std::vector<int> sign;
  double cost = 0.0;         // mean squared misfit (m²) of the best wiring
  double runner_up = 0.0;    // the next best one's
  bool identity() const;
};

// Throws std::invalid_argument for fewer trials than needed to tell the wirings apart (three),
// or a non-finite value. `length` (m) weighs rotation against translation (the wheels' distance
// from the centre: a radian turned moves the rims that far).
Wiring identifyWiring(const OmniKinematics& kinematics, const std::vector<WiringTrial>& trials, double length);

// True when the best wiring is clearly better than the next: its misfit at most `ratio` times smaller.
bool confident(const Wiring& w, double ratio = 4.0);

}  // namespace omni_control

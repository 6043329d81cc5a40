// Which joint's station drives which wheel, and which way it pushes, from slow body motions
// seen by the camera (ROS-free): the wheel check under the camera. The trials command body
// displacements through the nominal inverse kinematics; the robot moves as its wheels really
// push, the least-squares rigid motion of their rims (forward kinematics) when they disagree.
// Every signed permutation of the stations is scored against the camera's displacements (with
// one free scale over all trials, for slip);
// the best one gives the mirrored units (sign -1) and the swapped cables.
//
// Body motions cannot tell every pair of wirings apart: two swaps whose stations' drive
// directions mirror each other (the +x pair swapped, or the +y pair) give the same rigid
// motion for every twist, and differ only in how the wheels fight. Pushes settle them: one
// wheel turned on its own with the other drives cut moves the base along that wheel's drive
// direction and turns it about the centre the way its lever arm does.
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

// One wheel turned on its own (the single-wheel test on the floor, the other drives cut). How the
// push divides between sliding and turning depends on the mass, the inertia and the cut
// drives' drag, so only its directions are modelled: the base's constant-twist motion (the
// displacement's SE(2) logarithm) goes along the wheel's drive direction, times the sign of
// the push, and turns with the sign of the wheel's lever arm; two free non-negative scales.
struct WiringPush {
  std::size_t joint = 0;  // the joint commanded
  double angle = 0.0;     // rad the joint turned (signed: the way of the push)
  Pose2D observed;        // the displacement the camera saw, in the base frame at the start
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
// a non-finite value, a zero push or a push of a joint that is not there. `length` (m) weighs
// rotation against translation (the wheels' distance from the centre: a radian turned moves the
// rims that far). The misfit is the body trials' mean plus the pushes' mean (m²).
Wiring identifyWiring(const OmniKinematics& kinematics, const std::vector<WiringTrial>& trials, double length,
                      const std::vector<WiringPush>& pushes = {});

// True when the best wiring is clearly better than the next: its misfit at most `ratio` times
// smaller, and smaller by more than `floor` (m²; a millimetre squared, the camera's noise), so
// that two wirings which predict the same motions are never told apart by rounding.
bool confident(const Wiring& w, double ratio = 4.0, double floor = 1e-6);

}  // namespace omni_control

// How far the robot reaches from its centre on the floor plane, from the model the URDF
// reader gives (omni_description::simModelFromUrdf): the planner inflates obstacles by it.
#pragma once

#include "omni_description/sim_model.hpp"

namespace omni_control {

// The largest distance from base_link's z axis of the chassis cylinder and of every wheel's
// collision cylinder, seen from above: a wheel with a level axle covers a rectangle of its
// width along the axle and its diameter across it, so its outer corners count.
double footprintRadius(const omni_description::SimRobotModel& model);

}  // namespace omni_control

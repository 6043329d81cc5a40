// ROS layer: obstacles from a spawn request and from the `obstacles` parameter (a YAML list),
// and to the simulator's messages (omni_msgs/SimObstacle, the truth markers).
#pragma once

#include <string>
#include <vector>

#include <omni_msgs/SimObstacle.h>
#include <omni_msgs/SpawnObstacle.h>
#include <ros/node_handle.h>
#include <visualization_msgs/MarkerArray.h>

#include "omni_sim/obstacle.hpp"

namespace omni_sim {

// Throws std::invalid_argument naming the field (shape, rgb) that is wrong; the values
// themselves are checked by validate().
Obstacle obstacleFromRequest(const omni_msgs::SpawnObstacle::Request& req);

// The list under `name` on `nh` (empty when not set): each entry a dictionary with name,
// shape, x, y, yaw, size_x, size_y (a box's; default size_x), height, rgb, vx, vy. Throws
// omni_description::ParameterError naming the entry, the field, its value and what is allowed.
std::vector<Obstacle> obstaclesFromParam(const ros::NodeHandle& nh, const std::string& name);

omni_msgs::SimObstacle toMsg(const Obstacle& o);
Obstacle fromMsg(const omni_msgs::SimObstacle& msg);

// One shape and one name label per obstacle at time t, after a DELETEALL, in `frame`.
visualization_msgs::MarkerArray toMarkers(const std::vector<Obstacle>& obstacles, double t, const std::string& frame);

}  // namespace omni_sim

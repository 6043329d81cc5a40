#include "omni_sim/ground_truth_robot_hw.hpp"

#include <algorithm>

#include <nav_msgs/Odometry.h>
#include <omni_msgs/SimState.h>
#include <std_msgs/UInt32.h>

#include "omni_sim/obstacle_ros.hpp"
#include "omni_sim/unit_faults.hpp"

namespace omni_sim {

namespace {
constexpr double kMovingMarkersPeriod = 0.1;  // s: the truth markers of moving obstacles at 10 Hz
}

GroundTruthRobotHW::GroundTruthRobotHW(std::vector<std::string> joints, std::unique_ptr<OmniPhysics> physics,
                                       ros::NodeHandle& nh, double rate, std::vector<Obstacle> obstacles,
                                       double obstacles_at)
    : SimRobotHW(std::move(joints), std::move(physics)), launch_obstacles_(std::move(obstacles)),
      obstacles_at_(obstacles_at), period_(1.0 / rate) {
  pub_ = nh.advertise<nav_msgs::Odometry>("sim/ground_truth", 50);
  state_pub_ = nh.advertise<omni_msgs::SimState>("sim/state", 50);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("sim/obstacles", 1, true);
  collisions_pub_ = nh.advertise<std_msgs::UInt32>("sim/collisions", 1, true);
  fault_srv_ = nh.advertiseService("sim/set_wheel_fault", &GroundTruthRobotHW::onFault, this);
  spawn_srv_ = nh.advertiseService("sim/spawn_obstacle", &GroundTruthRobotHW::onSpawn, this);
  remove_srv_ = nh.advertiseService("sim/remove_obstacle", &GroundTruthRobotHW::onRemove, this);
  publishObstacleTruth(0.0, true);
}

void GroundTruthRobotHW::read(double time, double period) {
  {
    std::lock_guard<std::mutex> lock(world_mutex_);
    applyFaults();
    placeLaunchObstacles(time);
    SimRobotHW::read(time, period);
  }
  publishObstacleTruth(time, false);
}

void GroundTruthRobotHW::placeLaunchObstacles(double time) {
  if (launch_obstacles_.empty() || time + 1e-9 < obstacles_at_) return;
  for (const Obstacle& o : launch_obstacles_) {
    const std::string e = physics().placeObstacle(o);
    if (!e.empty()) ROS_ERROR("sim: the launch's obstacle '%s' is not placed: %s", o.name.c_str(), e.c_str());
  }
  ROS_INFO("sim: %zu obstacles placed at %.3f s", physics().obstacles().size(), time);
  launch_obstacles_.clear();
  markers_dirty_ = true;
}

void GroundTruthRobotHW::publishObstacleTruth(double time, bool force) {
  visualization_msgs::MarkerArray markers;
  bool send_markers = false;
  long collisions = 0;
  {
    std::lock_guard<std::mutex> lock(world_mutex_);
    const std::vector<Obstacle>& obstacles = physics().obstacles();
    const bool moving = std::any_of(obstacles.begin(), obstacles.end(), [](const Obstacle& o) { return o.moving(); });
    send_markers = force || markers_dirty_ || (moving && time + 1e-9 >= next_markers_);
    if (send_markers) {
      markers = toMarkers(obstacles, time, "world");
      markers_dirty_ = false;
      next_markers_ = time + kMovingMarkersPeriod;
    }
    collisions = physics().collisionCount();
    if (!force && collisions == published_collisions_) collisions = -1;
    else published_collisions_ = collisions;
  }
  if (send_markers) markers_pub_.publish(markers);
  if (collisions >= 0) {
    std_msgs::UInt32 count;
    count.data = static_cast<std::uint32_t>(collisions);
    collisions_pub_.publish(count);
  }
}

bool GroundTruthRobotHW::onSpawn(omni_msgs::SpawnObstacle::Request& req, omni_msgs::SpawnObstacle::Response& res) {
  Obstacle o;
  try {
    o = obstacleFromRequest(req);
  } catch (const std::invalid_argument& e) {
    res.success = false;
    res.message = "obstacle '" + req.name + "': " + e.what();
    return true;
  }
  double now = 0.0;
  {
    std::lock_guard<std::mutex> lock(world_mutex_);
    const bool existed = std::any_of(physics().obstacles().begin(), physics().obstacles().end(),
                                     [&](const Obstacle& b) { return b.name == o.name; });
    const std::string e = physics().placeObstacle(o);
    res.success = e.empty();
    res.message = e.empty() ? (existed ? "moved '" : "placed '") + o.name + "'" : e;
    if (res.success) markers_dirty_ = true;
    now = physics().time();
  }
  if (res.success) {
    ROS_INFO("sim: %s at %.3f s", res.message.c_str(), now);
    publishObstacleTruth(now, false);
  } else {
    ROS_WARN("sim: spawn refused: %s", res.message.c_str());
  }
  return true;
}

bool GroundTruthRobotHW::onRemove(omni_msgs::RemoveObstacle::Request& req, omni_msgs::RemoveObstacle::Response& res) {
  double now = 0.0;
  {
    std::lock_guard<std::mutex> lock(world_mutex_);
    res.success = physics().removeObstacle(req.name);
    res.message = res.success ? "removed '" + req.name + "'" : "there is no obstacle '" + req.name + "'";
    if (res.success) markers_dirty_ = true;
    now = physics().time();
  }
  if (res.success) publishObstacleTruth(now, false);
  return true;
}

void GroundTruthRobotHW::write(double time, double period) {
  SimRobotHW::write(time, period);
  if (time + 1e-9 < next_publish_) return;
  next_publish_ = time + period_ - 1e-9;
  publishState(time);
}

void GroundTruthRobotHW::publishState(double time) {
  if (time == last_published_) return;
  last_published_ = time;
  GroundTruth gt;
  omni_msgs::SimState state;
  {
    std::lock_guard<std::mutex> lock(world_mutex_);
    gt = physics().groundTruth();
    for (const Obstacle& o : physics().obstacles()) state.obstacles.push_back(toMsg(o));
  }
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(time);
  msg.header.frame_id = "world";
  msg.child_frame_id = "base_link";
  const Eigen::Quaterniond q(gt.pose.linear());
  msg.pose.pose.position.x = gt.pose.translation().x();
  msg.pose.pose.position.y = gt.pose.translation().y();
  msg.pose.pose.position.z = gt.pose.translation().z();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  msg.pose.pose.orientation.w = q.w();
  // nav_msgs/Odometry: the twist is in the child frame.
  const Eigen::Vector3d v = gt.pose.linear().transpose() * gt.linear;
  const Eigen::Vector3d w = gt.pose.linear().transpose() * gt.angular;
  msg.twist.twist.linear.x = v.x();
  msg.twist.twist.linear.y = v.y();
  msg.twist.twist.linear.z = v.z();
  msg.twist.twist.angular.x = w.x();
  msg.twist.twist.angular.y = w.y();
  msg.twist.twist.angular.z = w.z();
  pub_.publish(msg);
  state.header = msg.header;
  state.robot = msg.pose.pose;
  state_pub_.publish(state);
}

bool GroundTruthRobotHW::onFault(omni_msgs::SetWheelFault::Request& req, omni_msgs::SetWheelFault::Response& res) {
  res.success = false;
  try {
    indexOf(req.joint);
    if (!req.swap_with.empty()) indexOf(req.swap_with);
  } catch (const std::out_of_range& e) {
    res.message = e.what();
    return true;
  }
  if (const std::string e = validate(unitFaultsOf(req)); !e.empty()) {
    res.message = e;
    return true;
  }
  std::lock_guard<std::mutex> lock(fault_mutex_);
  faults_.push_back(req);
  res.success = true;
  res.message = req.joint + (req.stalled ? " stalled" : " free") + (req.reverse_encoder ? ", encoder reversed" : "") +
                (req.mirrored ? ", mirrored" : "") + (req.swap_with.empty() ? "" : ", swapped with " + req.swap_with);
  return true;
}

void GroundTruthRobotHW::applyFaults() {
  std::lock_guard<std::mutex> lock(fault_mutex_);
  for (const auto& f : faults_) {
    // The unit faults belong to the wheel at that joint, whatever its station's cabling.
    const std::size_t joint = indexOf(f.joint);
    MotorDriver& driver = physics().driver(joint);
    apply(unitFaultsOf(f), driver);
    wiring().swap(joint, f.swap_with.empty() ? joint : indexOf(f.swap_with));
    ROS_WARN("sim: fault injected on %s: %s%s%s", f.joint.c_str(), describe(driver).c_str(),
             wiring().unitOf(joint) == joint ? "" : ", its station swapped with ",
             wiring().unitOf(joint) == joint ? "" : jointNames()[wiring().unitOf(joint)].c_str());
  }
  faults_.clear();
}

}  // namespace omni_sim

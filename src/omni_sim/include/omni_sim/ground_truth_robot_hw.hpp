// ROS layer: the Bullet fake hardware as the control loop sees it. It publishes the
// simulator's ground truth (/sim/ground_truth, and /sim/state with the obstacles for the
// simulated camera) at ground_truth_rate and whenever the clock asks (at every cycle a lockstep
// client waits at, so that the simulated camera has a sample at each frame's time), and takes
// wheel faults from /sim/set_wheel_fault. It keeps the world's obstacles: those of the launch
// (placed at a given simulated time), /sim/spawn_obstacle and /sim/remove_obstacle, with their
// truth on /sim/obstacles (markers) and /sim/collisions. Ground truth is for tests and display:
// it never goes into tf.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <omni_msgs/RemoveObstacle.h>
#include <omni_msgs/SetWheelFault.h>
#include <omni_msgs/SpawnObstacle.h>
#include <ros/ros.h>

#include "omni_sim/obstacle.hpp"
#include "omni_sim/sim_robot_hw.hpp"

namespace omni_sim {

class GroundTruthRobotHW : public SimRobotHW {
 public:
  // `obstacles` are placed once simulated time reaches `obstacles_at` (s).
  GroundTruthRobotHW(std::vector<std::string> joints, std::unique_ptr<OmniPhysics> physics, ros::NodeHandle& nh,
                     double rate, std::vector<Obstacle> obstacles = {}, double obstacles_at = 0.0);

  void read(double time, double period) override;
  // Ground truth goes out here, once the controller has used the cycle's state (read()
  // stepped the physics to `time`; write() only stores targets): a client that answers a
  // sample at once, whatever the timing, lands its command in the next cycle.
  void write(double time, double period) override;
  // The state of `time`, unless it went out already.
  void publishState(double time);

 private:
  // Service calls come on the spinner thread; the faults are applied in the loop thread.
  bool onFault(omni_msgs::SetWheelFault::Request& req, omni_msgs::SetWheelFault::Response& res);
  void applyFaults();
  bool onSpawn(omni_msgs::SpawnObstacle::Request& req, omni_msgs::SpawnObstacle::Response& res);
  bool onRemove(omni_msgs::RemoveObstacle::Request& req, omni_msgs::RemoveObstacle::Response& res);
  void placeLaunchObstacles(double time);
  // The truth markers and the contact count, when they changed (world_mutex_ not held).
  void publishObstacleTruth(double time, bool force);

  ros::Publisher pub_, state_pub_, markers_pub_, collisions_pub_;
  ros::ServiceServer fault_srv_, spawn_srv_, remove_srv_;
  // The physics is stepped by the loop thread and changed by the services' spinner threads.
  std::mutex world_mutex_;
  std::vector<Obstacle> launch_obstacles_;
  double obstacles_at_ = 0.0;
  bool markers_dirty_ = true;
  double next_markers_ = 0.0;
  long published_collisions_ = -1;
  std::mutex fault_mutex_;
  std::vector<omni_msgs::SetWheelFault::Request> faults_;
  double period_;
  double next_publish_ = 0.0;
  double last_published_ = -1.0;
};

}  // namespace omni_sim

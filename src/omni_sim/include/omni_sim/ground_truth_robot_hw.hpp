// ROS layer: the Bullet fake hardware as the control loop sees it. It publishes the
// simulator's ground truth (/sim/ground_truth) at ground_truth_rate and whenever the clock asks
// (at every cycle a lockstep client waits at, so that the simulated camera has a sample at each
// frame's time), and takes wheel faults from /sim/set_wheel_fault. Ground truth is for tests
// and display: it never goes into tf.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <omni_msgs/SetWheelFault.h>
#include <ros/ros.h>

#include "omni_sim/sim_robot_hw.hpp"

namespace omni_sim {

class GroundTruthRobotHW : public SimRobotHW {
 public:
  GroundTruthRobotHW(std::vector<std::string> joints, std::unique_ptr<OmniPhysics> physics, ros::NodeHandle& nh,
                     double rate);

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

  ros::Publisher pub_;
  ros::ServiceServer fault_srv_;
  std::mutex fault_mutex_;
  std::vector<omni_msgs::SetWheelFault::Request> faults_;
  double period_;
  double next_publish_ = 0.0;
  double last_published_ = -1.0;
};

}  // namespace omni_sim

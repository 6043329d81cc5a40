// ROS layer: the simulator's clock. It steps the control loop on simulated time, publishes
// /clock, and keeps the lockstep clients (omni_msgs/SimSync on /sim/sync: the simulated camera,
// the follower) in step through a LockstepBarrier, paced at sim_speed × wall time.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <omni_msgs/SimSync.h>
#include <ros/ros.h>

#include "omni_description/inline_callback_queue.hpp"
#include "omni_hw/hardware_plugin.hpp"
#include "omni_sim/lockstep_barrier.hpp"

namespace omni_sim {

class LockstepClock : public omni_hw::SimulationClock {
 public:
  // Publishes the simulation's state (the ground truth) of a time, if it has not yet.
  using PublishState = std::function<void(double time)>;

  // Reads sim_speed, sync_timeout, sync_clients and clock_rate from `pnh`; throws
  // ParameterError on a bad one.
  LockstepClock(ros::NodeHandle nh, const ros::NodeHandle& pnh, double loop_rate, PublishState publish_state);

  void run(const Cycle& cycle, const std::atomic<bool>& running, omni_hw::LoopTimingStats& timing) override;
  void commandFrom(const std::string& publisher) override;
  omni_hw::DiagnosticValues diagnosticValues() const override;

 private:
  void waitForExpectedClients(const std::atomic<bool>& running);
  void onSync(const omni_msgs::SimSync& msg);
  // A process stopped listening to /clock: its lockstep clients are gone with it.
  void onClockUnsubscribed(const std::string& caller_id);
  // Blocks until no client still has to react to a time before `t`.
  void waitForClients(double t, const std::atomic<bool>& running);
  bool clientWouldHold(double t);

  double period_;
  PublishState publish_state_;
  double sim_speed_ = 1.0;
  double sync_timeout_ = 2.0;
  std::int64_t clock_divider_ = 1;  // loop cycles per /clock message
  std::vector<std::string> expected_clients_;

  omni_description::InlineCallbackQueue inline_queue_;  // before the subscriber it outlives
  ros::Publisher clock_pub_;
  ros::Subscriber sync_sub_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  LockstepBarrier barrier_;
  double real_time_factor_ = 0.0;
  double lockstep_wait_ = 0.0;        // s of wall time waited for clients since the last report
  double lockstep_wait_share_ = 0.0;  // of the last report's wall time
};

}  // namespace omni_sim

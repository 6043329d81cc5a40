// The client side of the simulator's lockstep (/sim/sync): after reacting to the simulated
// time it was woken for, a client tells the simulator how far it may run without hearing from
// it again, and how many inputs it has published. A template on the message type
// (omni_msgs/SimSync) so that this package needs no message package.
//
// Not thread-safe: one thread of the client sends.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>

#include <ros/node_handle.h>
#include <ros/this_node.h>

namespace omni_description {

template <class SyncMsg>
class LockstepClient {
 public:
  // `client`: the name the simulator knows it by (a node's, or a nodelet's).
  void advertise(ros::NodeHandle& nh, const std::string& client) {
    client_ = client;
    pub_ = nh.advertise<SyncMsg>("/sim/sync", 100);
  }

  // Lets the simulator run to `target` (s of simulated time) and wait there. A client whose
  // targets fall between the simulator's cycles gives the cycle period (`cycle` > 0): the
  // simulator then runs to the first cycle at or after the target, so that the client sees
  // the state at that cycle.
  void send(double target, std::uint64_t published, double cycle = 0.0) {
    target_ = target;
    SyncMsg msg;
    msg.client = client_;
    msg.publisher = ros::this_node::getName();  // the caller id the simulator sees on its inputs
    msg.until = ros::Time(std::max(0.0, cycle > 0.0 ? target + cycle - 2.0 * kTimeEps : target));
    msg.published = published;
    sent_ = now();
    pub_.publish(msg);
  }
  // The last target again: a sync may be lost while connections are being made.
  void resend(std::uint64_t published, double cycle = 0.0) { send(target_, published, cycle); }

  // Wall time since the last sync went (s).
  double sinceSent() const { return now() - sent_; }
  double target() const { return target_; }

 private:
  static constexpr double kTimeEps = 1e-6;  // s: stamps are whole nanoseconds
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  ros::Publisher pub_;
  std::string client_;
  double target_ = 0.0;
  double sent_ = 0.0;
};

}  // namespace omni_description

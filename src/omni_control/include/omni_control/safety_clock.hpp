// Which clock the control loop's safety timing runs on (ROS-free).
//
// Stamps on published messages are ROS time. The command timeout, the loop's dt and the bus
// heartbeats are safety timing: on real hardware they run on CLOCK_MONOTONIC, so that a
// stalled /clock (a paused `rosbag play --clock`, a dead simulator) cannot keep the last
// twist alive, and a wall-clock step (NTP, `date`) neither blinds a watchdog nor makes a
// fresh command stale. In simulation the simulator owns time and steps the loop: there the
// safety timing is the simulated time it was stepped to, so runs repeat at any speed.
#pragma once

#include <atomic>
#include <functional>
#include <string>

namespace omni_control {

class SafetyClock {
 public:
  using Source = std::function<double()>;

  // Real hardware (simulated false): safety time is `monotonic`. Simulation: it is the time of
  // the last step(), which the loop thread sets and command callbacks read.
  SafetyClock(bool simulated, Source monotonic) : simulated_(simulated), source_(std::move(monotonic)) {}
  SafetyClock(const SafetyClock&) = delete;
  SafetyClock& operator=(const SafetyClock&) = delete;

  bool isSimulated() const { return simulated_; }
  // Seconds on the safety clock now.
  double now() const { return simulated_ ? stepped_.load() : source_(); }
  // The loop's cycle in progress runs at `time` (on this clock).
  void step(double time) { stepped_ = time; }
  // The time of the cycle in progress. Commands are stamped with it, never with a later
  // reading: a command that arrived inside the cycle must not look as if from the future to
  // that cycle's controller (a negative age counts as stale).
  double cycleTime() const { return stepped_.load(); }

 private:
  const bool simulated_;
  const Source source_;
  std::atomic<double> stepped_{0.0};
};

// Empty when the hardware may run under the ROS clock setting; else why not, naming the
// parameter. Real hardware refuses simulated time: its safety timing must never wait for /clock,
// and everything it stamps must be wall time (INTERFACES: on the robot ROS time is wall time).
std::string checkClockSetting(const std::string& hardware, bool hardware_simulated, bool use_sim_time,
                              const std::string& use_sim_time_name);

}  // namespace omni_control

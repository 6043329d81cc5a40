// ROS layer: the hardware the control loop loads by name (the `hardware` parameter), as
// ros_control loads a RobotHW: each kind is a pluginlib class deriving from HardwarePlugin,
// declared in its package's hardware_plugins.xml. The real hardware and the loop-back fake
// are this package's; the simulated base is omni_sim's, so the control loop links no physics.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ros/node_handle.h>
#include <ros/time.h>

#include "omni_description/sim_model.hpp"
#include "omni_hw/loop_timing.hpp"
#include "omni_hw/robot_hw.hpp"

namespace omni_hw {

// What a plugin builds its hardware from.
struct HardwareSetup {
  std::vector<std::string> joints;       // in the order of the paper's eq. 1
  omni_description::SimRobotModel model; // the robot as the URDF describes it
  ros::NodeHandle nh;                    // the control loop's namespace (topics)
  ros::NodeHandle pnh;                   // its private namespace (the hardware's parameters)
  double loop_rate = 500.0;              // Hz of the control loop
};

// The clock of a simulation, which owns time: it runs the control loop's cycles on simulated
// time itself (and publishes /clock) instead of the loop pacing itself on the monotonic clock.
class SimulationClock {
 public:
  // One cycle stamped `stamp`, at `time` (s) on the safety clock, `period` s after the last.
  using Cycle = std::function<void(const ros::Time& stamp, double time, double period)>;

  virtual ~SimulationClock() = default;
  // Runs cycles while `running` holds and ROS is up, recording each in `timing`.
  virtual void run(const Cycle& cycle, const std::atomic<bool>& running, LoopTimingStats& timing) = 0;
  // The control loop received a velocity command from the node `publisher` (a lockstep
  // client's input may be among them).
  virtual void commandFrom(const std::string& publisher) = 0;
  // Key/value detail for the control loop's diagnostics (speed, waits).
  virtual DiagnosticValues diagnosticValues() const = 0;
};

struct Hardware {
  std::unique_ptr<RobotHW> robot;
  std::unique_ptr<SimulationClock> clock;  // null: real time, paced on the monotonic clock
};

class HardwarePlugin {
 public:
  virtual ~HardwarePlugin() = default;
  // Reads the hardware's own parameters from setup.pnh; throws ParameterError naming the
  // parameter, its value and what is allowed.
  virtual Hardware create(const HardwareSetup& setup) = 0;
};

}  // namespace omni_hw

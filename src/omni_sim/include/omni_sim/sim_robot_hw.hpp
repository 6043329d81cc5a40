// RobotHW over the Bullet physics: the "fake hardware" that the same control loop and base
// controller run on unchanged (ROS-free).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "omni_sim/omni_physics.hpp"
#include "omni_sim/station_wiring.hpp"
#include "omni_hw/robot_hw.hpp"

namespace omni_sim {

class SimRobotHW : public omni_hw::RobotHW {
 public:
  // The joints must be the physics model's wheels, in the same order.
  SimRobotHW(std::vector<std::string> joint_names, std::unique_ptr<OmniPhysics> physics);

  // Advances the physics by `period` in whole physics steps (carrying the remainder),
  // driving the motors with the commands of the last write(). Joint i reads the encoder of,
  // and commands, the wheel its station is cabled to (wiring()), as its driver senses it.
  void read(double time, double period) override;
  void write(double time, double period) override;

  OmniPhysics& physics() { return *physics_; }
  const OmniPhysics& physics() const { return *physics_; }
  // Which physics wheel each joint's station drives (the swap_with fault).
  StationWiring& wiring() { return wiring_; }

 private:
  std::unique_ptr<OmniPhysics> physics_;
  StationWiring wiring_;
  std::vector<double> targets_;  // per physics wheel
  double pending_ = 0.0;
};

}  // namespace omni_sim

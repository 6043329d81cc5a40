// RobotHW over the Bullet physics: the "fake hardware" that the same control loop and base
// controller run on unchanged (ROS-free).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "omni_sim/omni_physics.hpp"
#include "omni_hw/robot_hw.hpp"

namespace omni_sim {

class SimRobotHW : public omni_hw::RobotHW {
 public:
  // The joints must be the physics model's wheels, in the same order.
  SimRobotHW(std::vector<std::string> joint_names, std::unique_ptr<OmniPhysics> physics);

  // Advances the physics by `period` in whole physics steps (carrying the remainder),
  // driving the motors with the commands of the last write().
  void read(double time, double period) override;
  void write(double time, double period) override;

  OmniPhysics& physics() { return *physics_; }
  const OmniPhysics& physics() const { return *physics_; }

 private:
  std::unique_ptr<OmniPhysics> physics_;
  std::vector<double> targets_;
  double pending_ = 0.0;
};

}  // namespace omni_sim

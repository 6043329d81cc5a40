#include "omni_sim/sim_robot_hw.hpp"

#include <cmath>
#include <stdexcept>

namespace omni_sim {

SimRobotHW::SimRobotHW(std::vector<std::string> joint_names, std::unique_ptr<OmniPhysics> physics)
    : RobotHW(std::move(joint_names)), physics_(std::move(physics)), wiring_(size()) {
  if (!physics_) throw std::invalid_argument("SimRobotHW needs a physics world");
  if (physics_->wheelCount() != size())
    throw std::invalid_argument("the physics has " + std::to_string(physics_->wheelCount()) +
                                " wheels but the hardware " + std::to_string(size()) + " joints");
  targets_.assign(size(), 0.0);
}

void SimRobotHW::read(double /*time*/, double period) {
  const double step = physics_->stepSize();
  if (std::isfinite(period) && period > 0.0) pending_ += period;
  while (pending_ > 0.5 * step) {
    physics_->setWheelTargets(targets_);
    physics_->step();
    pending_ -= step;
  }
  for (std::size_t i = 0; i < size(); ++i) {
    const std::size_t u = wiring_.unitOf(i);
    const WheelState& w = physics_->wheel(u);
    const MotorDriver& d = physics_->driver(u);
    position_[i] = d.sensedAngle(w.angle);
    velocity_[i] = d.sensedSpeed(w.speed);
    effort_[i] = w.torque;
  }
}

void SimRobotHW::write(double /*time*/, double /*period*/) {
  for (std::size_t i = 0; i < size(); ++i) {
    const std::size_t u = wiring_.unitOf(i);
    targets_[u] = std::isfinite(command_[i]) ? command_[i] : 0.0;
    physics_->driver(u).setEnabled(drive_enabled_[i]);
    physics_->driver(u).setBenchCurrent(bench_current_);
  }
}

}  // namespace omni_sim

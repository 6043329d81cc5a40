#include "omni_hw/robot_hw.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace omni_hw {

JointStateHandle::JointStateHandle(std::string name, const double* position,
                                   const double* velocity, const double* effort)
    : name_(std::move(name)), position_(position), velocity_(velocity), effort_(effort) {}

VelocityJointHandle::VelocityJointHandle(const JointStateHandle& state, double* command)
    : JointStateHandle(state), command_(command) {}

RobotHW::RobotHW(std::vector<std::string> joint_names) : names_(std::move(joint_names)) {
  if (names_.empty()) throw std::invalid_argument("RobotHW needs at least one joint");
  if (std::set<std::string>(names_.begin(), names_.end()).size() != names_.size())
    throw std::invalid_argument("RobotHW joint names must be unique");
  position_.assign(names_.size(), 0.0);
  velocity_.assign(names_.size(), 0.0);
  effort_.assign(names_.size(), 0.0);
  command_.assign(names_.size(), 0.0);
  drive_enabled_.assign(names_.size(), true);
}

std::size_t RobotHW::indexOf(const std::string& joint) const {
  auto it = std::find(names_.begin(), names_.end(), joint);
  if (it == names_.end()) throw std::out_of_range("no joint named '" + joint + "'");
  return static_cast<std::size_t>(it - names_.begin());
}

JointStateHandle RobotHW::stateHandle(const std::string& joint) const {
  const std::size_t i = indexOf(joint);
  return JointStateHandle(joint, &position_[i], &velocity_[i], &effort_[i]);
}

VelocityJointHandle RobotHW::velocityHandle(const std::string& joint) {
  const std::size_t i = indexOf(joint);
  return VelocityJointHandle(stateHandle(joint), &command_[i]);
}

void LoopbackRobotHW::read(double /*time*/, double period) {
  if (sent_.size() != size()) sent_.assign(size(), 0.0);
  for (std::size_t i = 0; i < size(); ++i) {
    velocity_[i] = sent_[i];
    position_[i] += sent_[i] * period;
    effort_[i] = 0.0;
  }
}

void LoopbackRobotHW::write(double /*time*/, double /*period*/) {
  sent_.resize(size());
  // Even ideal hardware refuses a non-finite command.
  for (std::size_t i = 0; i < size(); ++i)
    sent_[i] = drive_enabled_[i] && std::isfinite(command_[i]) ? command_[i] : 0.0;
}

}  // namespace omni_hw

#include "omni_hw/hardware_factory.hpp"

#include <stdexcept>

namespace omni_hw {

std::vector<std::string> hardwareTypes() { return {"loopback"}; }

std::unique_ptr<RobotHW> createRobotHW(const std::string& type,
                                       const std::vector<std::string>& joints,
                                       ros::NodeHandle& /*nh*/) {
  if (type == "loopback") return std::make_unique<LoopbackRobotHW>(joints);
  std::string allowed;
  for (const auto& t : hardwareTypes()) allowed += (allowed.empty() ? "" : ", ") + t;
  throw std::invalid_argument("parameter 'hardware' is '" + type + "'; allowed: " + allowed);
}

}  // namespace omni_hw

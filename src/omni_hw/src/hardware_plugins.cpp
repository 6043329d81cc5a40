// The hardware this package provides, as plugins the control loop loads by name
// (hardware_plugins.xml): the loop-back fake and the real robot on CUnet.
#include <pluginlib/class_list_macros.hpp>
#include <ros/console.h>

#include "omni_description/ros_params.hpp"
#include "omni_hw/cunet_params.hpp"
#include "omni_hw/cunet_robot_hw.hpp"
#include "omni_hw/hardware_plugin.hpp"
#include "omni_hw/motor_params_ros.hpp"

using omni_description::ParameterError;

namespace omni_hw {

// Ideal wheels, on real time.
class LoopbackHardware : public HardwarePlugin {
 public:
  Hardware create(const HardwareSetup& setup) override {
    return {std::make_unique<LoopbackRobotHW>(setup.joints), nullptr};
  }
};

// The real robot: the PC's station on CUnet (config/cunet.yaml under the control loop).
class CunetHardware : public HardwarePlugin {
 public:
  Hardware create(const HardwareSetup& setup) override {
    const ros::NodeHandle& pnh = setup.pnh;
    const CunetBusConfig bus = readCunetBusConfig(pnh);
    std::vector<std::string> mapped;
    for (const auto& d : bus.drivers) mapped.push_back(d.joint);
    if (mapped != setup.joints) {
      std::string want, got;
      for (const auto& j : setup.joints) want += (want.empty() ? "" : ", ") + j;
      for (const auto& j : mapped) got += (got.empty() ? "" : ", ") + j;
      throw ParameterError("parameter '" + pnh.resolveName("cunet/joints") + "' is [" + got +
                           "]; allowed: the control loop's joints in the same order, [" + want + "]");
    }
    auto link = openCunetLink(pnh, bus, CunetRole::Pc);
    auto hw = std::make_unique<CunetRobotHW>(bus, readMotorParams(pnh), std::move(link), readCunetKey(pnh));
    ROS_INFO("CUnet hardware: PC station %d, %zu drivers, %s", bus.pc_address, bus.drivers.size(),
             hw->endpoint().link().describe().c_str());
    return {std::move(hw), nullptr};
  }
};

}  // namespace omni_hw

PLUGINLIB_EXPORT_CLASS(omni_hw::LoopbackHardware, omni_hw::HardwarePlugin)
PLUGINLIB_EXPORT_CLASS(omni_hw::CunetHardware, omni_hw::HardwarePlugin)

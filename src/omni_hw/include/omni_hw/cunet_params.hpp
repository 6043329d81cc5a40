// ROS layer: reads config/cunet.yaml (the `cunet/` parameters) into the bus configuration
// and opens the link, for the hardware interface (role Pc) and the driver simulator
// (role Drivers) alike. Throws ParameterError naming the parameter, value and what is allowed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "omni_hw/cunet_bus.hpp"
#include "omni_hw/cunet_key.hpp"
#include "omni_hw/cunet_link.hpp"

namespace omni_hw {

enum class CunetRole { Pc, Drivers };

CunetBusConfig readCunetBusConfig(const ros::NodeHandle& nh);
// The transport named by cunet/transport: udp (default), shm, or board (not available:
// the place for a CUnet board driver, see doc/cunet.md).
// Binding cunet/udp/bind_address to anything but loopback needs cunet/udp/allow_network.
std::unique_ptr<cunet::Link> openCunetLink(const ros::NodeHandle& nh, const CunetBusConfig& bus, CunetRole role);
// The bus key from cunet/key_file (default ~/.ros/omni_cunet.key). With `generate`, a
// missing file is first created as cunet_keygen would. The key itself never goes on the
// parameter server or into the log.
std::shared_ptr<const cunet::Key> readCunetKey(const ros::NodeHandle& nh, bool generate = false);

}  // namespace omni_hw

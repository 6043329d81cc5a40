// The four-driver bus of config/cunet.yaml, for the CUnet gtests and benchmarks.
#pragma once

#include <string>

#include "omni_hw/cunet_bus.hpp"

namespace omni_sim {
namespace test {

// Joint i's driver at station 2 + i owning blocks 8 + 6i .. 13 + 6i (status, then trailer); `reversed` is the
// index of a motor mounted the other way round (-1: none).
inline omni_hw::CunetBusConfig fourDriverBus(int reversed = -1) {
  omni_hw::CunetBusConfig b;
  for (int i = 0; i < 4; ++i) {
    omni_hw::CunetDriverConfig d;
    d.joint = "wheel_" + std::to_string(i) + "_joint";
    d.address = static_cast<std::uint8_t>(2 + i);
    d.first_block = static_cast<std::uint8_t>(8 + 6 * i);
    d.direction = i == reversed ? -1 : 1;
    b.drivers.push_back(d);
  }
  return b;
}

}  // namespace test
}  // namespace omni_sim

// The motor bus on CUnet as both sides configure it (ROS-free): the PC station and one
// driver station per wheel joint. config/cunet.yaml is read into this by the hardware
// interface and by the driver simulator alike, so the two cannot disagree on the map.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "omni_hw/cunet_endpoint.hpp"

namespace omni_hw {

struct CunetDriverConfig {
  std::string joint;             // wheel_0_joint ... in the order of eq. 1
  std::uint8_t address = 0;      // the driver's station address
  std::uint8_t first_block = 0;  // its six blocks: two of status, then its auth trailer
  double encoder_cpr = 4096.0;   // counts per motor-shaft revolution
  double pulley_ratio = 5.0;     // motor turns per wheel turn (the 1:5 belt)
  int direction = 1;             // +1, or -1 when the motor is mounted reversed
};

struct CunetBusConfig {
  std::uint8_t pc_address = 1;
  std::uint8_t pc_first_block = 0;  // command block of joint i: pc_first_block + i; then the PC's trailer
  std::vector<CunetDriverConfig> drivers;
  unsigned lost_after_cycles = 25;  // participation: a station is lost after this many silent cycles
  double heartbeat_timeout = 0.05;  // s: both watchdogs, in (0, kMaxHeartbeatTimeout]

  static constexpr double kMaxHeartbeatTimeout = 0.5;  // s: a lost link must stop the robot quickly

  // The network: the PC owns one command block per driver, each driver two status blocks,
  // and every station its four-block auth trailer after those (secure_session.hpp).
  std::vector<cunet::StationConfig> stations() const;
  std::uint8_t commandBlock(std::size_t driver) const {
    return static_cast<std::uint8_t>(pc_first_block + driver);
  }
  std::size_t pcBlocks() const;      // the PC's owned blocks, trailer included
  static std::size_t driverBlocks();  // a driver's owned blocks, trailer included
  // Block of a station's session nonce (the first of its trailer).
  std::uint8_t pcNonceBlock() const { return static_cast<std::uint8_t>(pc_first_block + drivers.size()); }
  std::uint8_t driverNonceBlock(std::size_t driver) const;
  cunet::EndpointConfig pcEndpoint() const;
  cunet::EndpointConfig driverEndpoint() const;  // every driver station, one endpoint
  // "station 3 (wheel_1_joint)"
  std::string describe(std::size_t driver) const;
};

// Empty when valid, else names the value and what is allowed.
std::string validate(const CunetBusConfig& config);

}  // namespace omni_hw

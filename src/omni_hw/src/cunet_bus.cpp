#include "omni_hw/cunet_bus.hpp"

#include <cmath>

#include "omni_description/validation.hpp"
#include "omni_hw/motor_protocol.hpp"
#include "omni_hw/secure_session.hpp"

using omni_description::checkRange;
using omni_description::checkPositive;
using omni_description::firstError;

namespace omni_hw {

std::size_t CunetBusConfig::pcBlocks() const { return drivers.size() + cunet::kAuthBlocks; }

std::size_t CunetBusConfig::driverBlocks() { return motor_protocol::kStatusBlocks + cunet::kAuthBlocks; }

std::uint8_t CunetBusConfig::driverNonceBlock(std::size_t driver) const {
  return static_cast<std::uint8_t>(drivers.at(driver).first_block + motor_protocol::kStatusBlocks);
}

std::vector<cunet::StationConfig> CunetBusConfig::stations() const {
  std::vector<cunet::StationConfig> s;
  s.push_back({pc_address, pc_first_block, static_cast<std::uint8_t>(pcBlocks())});
  for (const auto& d : drivers) s.push_back({d.address, d.first_block, static_cast<std::uint8_t>(driverBlocks())});
  return s;
}

cunet::EndpointConfig CunetBusConfig::pcEndpoint() const {
  return {stations(), {pc_address}, lost_after_cycles};
}

cunet::EndpointConfig CunetBusConfig::driverEndpoint() const {
  cunet::EndpointConfig c{stations(), {}, lost_after_cycles};
  for (const auto& d : drivers) c.local.push_back(d.address);
  return c;
}

std::string CunetBusConfig::describe(std::size_t driver) const {
  const auto& d = drivers.at(driver);
  return "station " + std::to_string(d.address) + " (" + d.joint + ")";
}

std::string validate(const CunetBusConfig& config) {
  if (config.drivers.empty()) return "cunet: no drivers configured; allowed: one per wheel joint";
  if (std::size_t(config.pc_first_block) + config.pcBlocks() > cunet::kBlockCount)
    return "cunet pc/first_block is " + std::to_string(config.pc_first_block) + "; allowed: room for " +
           std::to_string(config.drivers.size()) + " command blocks and the 4-block auth trailer within blocks 0..63";
  for (const auto& d : config.drivers)
    if (std::size_t(d.first_block) + CunetBusConfig::driverBlocks() > cunet::kBlockCount)
      return "cunet drivers/" + d.joint + "/first_block is " + std::to_string(d.first_block) +
             "; allowed: 0.." + std::to_string(cunet::kBlockCount - CunetBusConfig::driverBlocks()) +
             " (2 status blocks and the 4-block auth trailer)";
  if (std::string e = cunet::validate(config.stations()); !e.empty()) return "cunet: " + e;
  for (const auto& d : config.drivers) {
    const std::string p = "cunet joints/" + d.joint + "/";
    if (std::string e = firstError({checkPositive(p + "encoder_cpr", d.encoder_cpr),
                                    checkPositive(p + "pulley_ratio", d.pulley_ratio)});
        !e.empty())
      return e;
    if (d.direction != 1 && d.direction != -1)
      return p + "direction is " + std::to_string(d.direction) + "; allowed: 1 or -1";
  }
  if (config.lost_after_cycles < 1 || config.lost_after_cycles > 100000)
    return "cunet lost_after_cycles is " + std::to_string(config.lost_after_cycles) + "; allowed: 1..100000";
  return checkRange("cunet heartbeat_timeout", config.heartbeat_timeout, 0.0, CunetBusConfig::kMaxHeartbeatTimeout);
}

}  // namespace omni_hw

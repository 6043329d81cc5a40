#include "omni_hw/motor_protocol.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <boost/crc.hpp>

#include "omni_hw/little_endian.hpp"

namespace omni_hw {
namespace motor_protocol {

using little_endian::getU16;
using little_endian::getU32;
using little_endian::putU16;
using little_endian::putU32;

std::uint16_t crc16(const std::uint8_t* data, std::size_t size) {
  boost::crc_optimal<16, 0x1021, 0xFFFF, 0, false, false> crc;  // CRC-16/CCITT-FALSE
  crc.process_bytes(data, size);
  return crc.checksum();
}

std::int32_t speedToFixed(double speed) {
  if (!std::isfinite(speed)) return 0;
  const double clamped = std::fmax(-kMaxSpeed, std::fmin(kMaxSpeed, speed));
  return static_cast<std::int32_t>(std::lround(clamped / kSpeedLsb));
}

double speedFromFixed(std::int32_t fixed) { return fixed * kSpeedLsb; }

std::int16_t voltageToFixed(double volts) {
  if (!std::isfinite(volts)) return 0;
  const double counts = std::fmax(-32767.0, std::fmin(32767.0, std::round(volts / kVoltageLsb)));
  return static_cast<std::int16_t>(counts);
}

double voltageFromFixed(std::int16_t fixed) { return fixed * kVoltageLsb; }

cunet::Block encodeCommand(const Command& command) {
  cunet::Block b{};
  putU32(&b[0], static_cast<std::uint32_t>(speedToFixed(command.wheel_speed)));
  b[4] = static_cast<std::uint8_t>((command.enable ? kFlagEnable : 0) | (command.bench_current ? kFlagBenchCurrent : 0));
  b[5] = command.heartbeat;
  putU16(&b[6], crc16(b.data(), 6));
  return b;
}

bool decodeCommand(const cunet::Block& block, Command& out) {
  if (getU16(&block[6]) != crc16(block.data(), 6)) return false;
  const auto fixed = static_cast<std::int32_t>(getU32(&block[0]));
  // A valid check with an out-of-range speed is a PC bug: refuse it rather than clamp.
  if (std::abs(speedFromFixed(fixed)) > kMaxSpeed) return false;
  out.wheel_speed = speedFromFixed(fixed);
  out.enable = (block[4] & kFlagEnable) != 0;
  out.bench_current = (block[4] & kFlagBenchCurrent) != 0;
  out.heartbeat = block[5];
  return true;
}

std::array<std::uint8_t, kStatusBlocks * cunet::kBlockSize> encodeStatus(const Status& status) {
  std::array<std::uint8_t, kStatusBlocks * cunet::kBlockSize> b{};
  putU32(&b[0], static_cast<std::uint32_t>(status.encoder_count));
  putU32(&b[4], static_cast<std::uint32_t>(speedToFixed(status.measured_speed)));
  b[8] = status.faults;
  b[9] = status.heartbeat_echo;
  b[10] = status.heartbeat;
  b[11] = 0;
  putU16(&b[12], static_cast<std::uint16_t>(voltageToFixed(status.voltage)));
  putU16(&b[14], crc16(b.data(), 14));
  return b;
}

bool decodeStatus(const std::uint8_t* bytes, Status& out) {
  if (getU16(&bytes[14]) != crc16(bytes, 14)) return false;
  out.encoder_count = static_cast<std::int32_t>(getU32(&bytes[0]));
  out.measured_speed = speedFromFixed(static_cast<std::int32_t>(getU32(&bytes[4])));
  out.faults = bytes[8];
  out.heartbeat_echo = bytes[9];
  out.heartbeat = bytes[10];
  out.voltage = voltageFromFixed(static_cast<std::int16_t>(getU16(&bytes[12])));
  return true;
}

HeartbeatWatchdog::HeartbeatWatchdog(double timeout) : timeout_(timeout) {
  if (!(timeout > 0.0) || !std::isfinite(timeout))
    throw std::invalid_argument("heartbeat timeout is " + std::to_string(timeout) + "; allowed: a number > 0");
}

void HeartbeatWatchdog::observe(std::uint8_t heartbeat, double now) {
  if (!seen_ || heartbeat != last_) {
    seen_ = true;
    last_ = heartbeat;
    changed_at_ = now;
  }
}

double HeartbeatWatchdog::age(double now) const {
  return seen_ ? now - changed_at_ : std::numeric_limits<double>::infinity();
}

bool HeartbeatWatchdog::stale(double now) const { return !seen_ || age(now) > timeout_; }

}  // namespace motor_protocol
}  // namespace omni_hw

// The motor-driver protocol on CUnet's memory (ROS-free): one command block per driver,
// written by the PC, and two status blocks per driver, written by the driver. The memory
// map with units and limits is doc/cunet.md. All multi-byte fields are little-endian.
//
// Command block (8 B, PC station, block pc.first_block + joint index):
//   0..3  int32  target wheel speed, 1e-4 rad/s per count, |speed| <= 100 rad/s
//   4     uint8  flags: bit 0 enable, bit 1 bench current (a low current limit)
//   5     uint8  PC heartbeat, +1 every PC cycle
//   6..7  uint16 CRC-16/CCITT-FALSE of bytes 0..5
// Status blocks (16 B, the driver's station, its first two blocks):
//   0..3  int32  encoder count at the motor shaft (wraps)
//   4..7  int32  measured wheel speed, 1e-4 rad/s per count
//   8     uint8  fault bits (MotorFault)
//   9     uint8  echo of the last valid PC heartbeat
//  10     uint8  driver heartbeat, +1 every driver cycle
//  11     uint8  reserved (0)
//  12..13 int16  bridge voltage, mV
//  14..15 uint16 CRC-16/CCITT-FALSE of bytes 0..13
#pragma once

#include <array>
#include <cstdint>

#include "omni_hw/cunet_memory.hpp"

namespace omni_hw {
namespace motor_protocol {

constexpr double kSpeedLsb = 1e-4;          // rad/s per count
constexpr double kMaxSpeed = 100.0;         // rad/s, the wire's limit
constexpr double kVoltageLsb = 1e-3;        // V per count
constexpr std::size_t kStatusBlocks = 2;
constexpr std::uint8_t kFlagEnable = 0x01;
constexpr std::uint8_t kFlagBenchCurrent = 0x02;

enum MotorFault : std::uint8_t {
  kFaultStall = 0x01,       // commanded to turn, held still at the current limit; output off
  kFaultWatchdog = 0x02,    // the PC heartbeat is stale: motor stopped
  kFaultBadCommand = 0x04,  // the command block failed its check: ignored
};

// Fixed point on the wire. Speeds beyond ±kMaxSpeed clamp; non-finite becomes 0.
std::int32_t speedToFixed(double speed);
double speedFromFixed(std::int32_t fixed);
std::int16_t voltageToFixed(double volts);
double voltageFromFixed(std::int16_t fixed);

struct Command {
  double wheel_speed = 0.0;  // rad/s at the wheel, in the driver's direction
  bool enable = false;
  std::uint8_t heartbeat = 0;
  bool bench_current = false;  // the driver's low current limit, for a lifted wheel's test
};

struct Status {
  std::int32_t encoder_count = 0;
  double measured_speed = 0.0;  // rad/s at the wheel
  std::uint8_t faults = 0;
  std::uint8_t heartbeat_echo = 0;
  std::uint8_t heartbeat = 0;
  double voltage = 0.0;
};

cunet::Block encodeCommand(const Command& command);
// False (and `out` untouched) when the check fails: a block never written is all zeros,
// which fails too.
bool decodeCommand(const cunet::Block& block, Command& out);

std::array<std::uint8_t, kStatusBlocks * cunet::kBlockSize> encodeStatus(const Status& status);
bool decodeStatus(const std::uint8_t* bytes, Status& out);  // reads 16 bytes

std::uint16_t crc16(const std::uint8_t* data, std::size_t size);

// Staleness of a heartbeat counter: fresh while it changed within `timeout` seconds.
// Both watchdogs use it: the driver on the PC's, the PC on each driver's.
class HeartbeatWatchdog {
 public:
  explicit HeartbeatWatchdog(double timeout);
  void observe(std::uint8_t heartbeat, double now);
  bool stale(double now) const;
  bool everSeen() const { return seen_; }
  // Seconds since the counter last changed (infinite if never seen).
  double age(double now) const;
  void reset() { seen_ = false; }

 private:
  double timeout_;
  bool seen_ = false;
  std::uint8_t last_ = 0;
  double changed_at_ = 0.0;
};

}  // namespace motor_protocol
}  // namespace omni_hw

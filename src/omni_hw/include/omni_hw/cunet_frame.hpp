// The shim's frame: one station's owned blocks for one cycle, as carried by the UDP and
// shared-memory links (ROS-free). Layout (little-endian), doc/cunet.md:
//   0  2  magic "CU"          4  4  cycle counter (u32, wraps)
//   2  1  version (1)         8  1  first block
//   3  1  station address     9  1  block count n (1..64)
//  10 8n  the blocks      10+8n 4  CRC-32 (IEEE 802.3) of bytes 0 .. 9+8n
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "omni_hw/cunet_memory.hpp"

namespace omni_hw {
namespace cunet {

constexpr std::uint8_t kFrameVersion = 1;
constexpr std::size_t kFrameHeaderSize = 10;
constexpr std::size_t kFrameCheckSize = 4;
constexpr std::size_t kMinFrameSize = kFrameHeaderSize + kBlockSize + kFrameCheckSize;    // 22
constexpr std::size_t kMaxFrameSize = kFrameHeaderSize + kMemorySize + kFrameCheckSize;   // 526

struct Frame {
  std::uint8_t address = 0;
  std::uint32_t cycle = 0;
  std::uint8_t first_block = 0;
  std::uint8_t block_count = 0;
  std::array<std::uint8_t, kMemorySize> data{};  // the first block_count * 8 bytes are used
};

using FrameBuffer = std::array<std::uint8_t, kMaxFrameSize>;

// What a received datagram came to. Everything but Accepted is counted and dropped.
enum class Verdict {
  Accepted,
  TooShort,        // smaller than the smallest frame
  TooLong,         // larger than the largest frame
  BadMagic,
  BadVersion,
  BadLength,       // the size disagrees with the block count
  BadRange,        // block count 0, or blocks beyond 63
  BadChecksum,
  UnknownStation,  // an address that is not in the network's configuration
  LocalStation,    // claims to be one of our own stations
  NotOwner,        // blocks the station does not own
  OutOfOrder,      // a cycle no newer than the last accepted one from that station
  kCount
};
const char* toString(Verdict verdict);

// Encodes `frame` into `out`; returns the size, or 0 when the frame's block range is invalid.
std::size_t encodeFrame(const Frame& frame, FrameBuffer& out);
// Decodes and checks a datagram; anything but Accepted leaves `out` unspecified. Never
// reads beyond `size`.
Verdict decodeFrame(const std::uint8_t* data, std::size_t size, Frame& out);

// CRC-32 (IEEE 802.3, as zlib) through boost::crc.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

// Serial-number order of 32-bit cycle counters (RFC 1982): true when `a` is after `b`.
inline bool cycleAfter(std::uint32_t a, std::uint32_t b) {
  return a != b && static_cast<std::uint32_t>(a - b) < 0x80000000u;
}

}  // namespace cunet
}  // namespace omni_hw

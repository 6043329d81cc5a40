// CUnet's global memory and station participation, modelled without the chip (ROS-free).
//
// CUnet (StepTechnica MKY43) shares a global memory of 64 blocks of 8 bytes between up to
// 63 stations. Each station owns a contiguous range of blocks that only it writes; every
// cycle every station sees every block, and the chip keeps flags of which stations take
// part. What the public documents leave out (register layout, cycle-time formula) stays
// behind the Link interface (cunet_link.hpp). doc/cunet.md has the protocol on top.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace omni_hw {
namespace cunet {

constexpr std::size_t kBlockCount = 64;
constexpr std::size_t kBlockSize = 8;
constexpr std::size_t kMemorySize = kBlockCount * kBlockSize;  // 512 B
constexpr unsigned kMaxAddress = 63;                            // station addresses 1..63

using Block = std::array<std::uint8_t, kBlockSize>;

// A station: its address and the blocks it owns.
struct StationConfig {
  std::uint8_t address = 0;
  std::uint8_t first_block = 0;
  std::uint8_t block_count = 0;
  bool owns(std::size_t first, std::size_t count) const {
    return count > 0 && first >= first_block && first + count <= std::size_t(first_block) + block_count;
  }
};

// Empty when the stations form a valid network: addresses in 1..63 and unique, ranges
// non-empty, inside the 64 blocks and not overlapping. Otherwise says what is wrong.
std::string validate(const std::vector<StationConfig>& stations);

// The 512-byte global memory. Writes go through a station and only into its own blocks.
class GlobalMemory {
 public:
  // Throws std::invalid_argument with validate()'s message.
  explicit GlobalMemory(std::vector<StationConfig> stations);

  // Copies `count` blocks from `data` into blocks [first, first + count) on behalf of
  // `address`. Returns false and writes nothing unless that station owns all of them.
  bool write(std::uint8_t address, std::size_t first, const std::uint8_t* data, std::size_t count);
  const Block& block(std::size_t index) const { return blocks_.at(index); }
  const std::uint8_t* bytes(std::size_t first_block) const;

  // nullptr for an address that is not a station of this network.
  const StationConfig* station(std::uint8_t address) const;
  const std::vector<StationConfig>& stations() const { return stations_; }

 private:
  std::array<Block, kBlockCount> blocks_{};
  std::vector<StationConfig> stations_;
  std::array<int, kMaxAddress + 1> index_{};  // address -> index in stations_, or -1
};

// Which stations take part, as the chip's participation flags: a station joins when it is
// heard and counts as lost after `lost_after_cycles` local cycles without a valid frame.
class ParticipationMonitor {
 public:
  enum class Status { NeverHeard, Participating, Lost };

  ParticipationMonitor(const std::vector<std::uint8_t>& addresses, unsigned lost_after_cycles);

  // A valid frame from `address` arrived in this cycle.
  void heard(std::uint8_t address);
  // Closes one local cycle: every station not heard in it has missed one more.
  void endCycle();

  Status status(std::uint8_t address) const { return entry(address).status; }
  bool participating(std::uint8_t address) const { return status(address) == Status::Participating; }
  unsigned missedCycles(std::uint8_t address) const { return entry(address).missed; }
  std::uint64_t losses(std::uint8_t address) const { return entry(address).losses; }
  unsigned lostAfterCycles() const { return lost_after_; }

 private:
  struct Entry {
    std::uint8_t address = 0;
    Status status = Status::NeverHeard;
    bool heard = false;
    unsigned missed = 0;
    std::uint64_t losses = 0;
  };
  const Entry& entry(std::uint8_t address) const;
  Entry& entry(std::uint8_t address);

  std::vector<Entry> entries_;
  unsigned lost_after_;
};

const char* toString(ParticipationMonitor::Status status);

}  // namespace cunet
}  // namespace omni_hw

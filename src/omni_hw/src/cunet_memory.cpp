#include "omni_hw/cunet_memory.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace omni_hw {
namespace cunet {

std::string validate(const std::vector<StationConfig>& stations) {
  if (stations.empty()) return "the network has no stations";
  std::array<int, kBlockCount> owner{};
  owner.fill(0);
  std::array<bool, kMaxAddress + 1> seen{};
  for (const StationConfig& s : stations) {
    const std::string name = "station " + std::to_string(s.address);
    if (s.address < 1 || s.address > kMaxAddress)
      return "station address is " + std::to_string(s.address) + "; allowed: 1..63";
    if (seen[s.address]) return name + " is configured twice; allowed: unique addresses";
    seen[s.address] = true;
    if (s.block_count == 0) return name + " owns 0 blocks; allowed: 1..64";
    if (std::size_t(s.first_block) + s.block_count > kBlockCount)
      return name + " owns blocks " + std::to_string(s.first_block) + ".." +
             std::to_string(s.first_block + s.block_count - 1) + "; allowed: blocks 0..63";
    for (std::size_t b = s.first_block; b < std::size_t(s.first_block) + s.block_count; ++b) {
      if (owner[b] != 0)
        return name + " and station " + std::to_string(owner[b]) + " both own block " + std::to_string(b) +
               "; allowed: one owner per block";
      owner[b] = s.address;
    }
  }
  return {};
}

GlobalMemory::GlobalMemory(std::vector<StationConfig> stations) : stations_(std::move(stations)) {
  if (const std::string e = validate(stations_); !e.empty()) throw std::invalid_argument(e);
  index_.fill(-1);
  for (std::size_t i = 0; i < stations_.size(); ++i) index_[stations_[i].address] = static_cast<int>(i);
}

bool GlobalMemory::write(std::uint8_t address, std::size_t first, const std::uint8_t* data, std::size_t count) {
  const StationConfig* s = station(address);
  if (s == nullptr || data == nullptr || !s->owns(first, count)) return false;
  std::memcpy(blocks_[first].data(), data, count * kBlockSize);
  return true;
}

const std::uint8_t* GlobalMemory::bytes(std::size_t first_block) const { return blocks_.at(first_block).data(); }

const StationConfig* GlobalMemory::station(std::uint8_t address) const {
  if (address > kMaxAddress || index_[address] < 0) return nullptr;
  return &stations_[static_cast<std::size_t>(index_[address])];
}

ParticipationMonitor::ParticipationMonitor(const std::vector<std::uint8_t>& addresses, unsigned lost_after_cycles)
    : lost_after_(lost_after_cycles) {
  if (lost_after_cycles == 0) throw std::invalid_argument("lost_after_cycles is 0; allowed: 1 or more");
  for (std::uint8_t a : addresses) {
    Entry e;
    e.address = a;
    entries_.push_back(e);
  }
}

const ParticipationMonitor::Entry& ParticipationMonitor::entry(std::uint8_t address) const {
  for (const Entry& e : entries_)
    if (e.address == address) return e;
  throw std::out_of_range("station " + std::to_string(address) + " is not monitored");
}

ParticipationMonitor::Entry& ParticipationMonitor::entry(std::uint8_t address) {
  return const_cast<Entry&>(static_cast<const ParticipationMonitor*>(this)->entry(address));
}

void ParticipationMonitor::heard(std::uint8_t address) {
  for (Entry& e : entries_)
    if (e.address == address) e.heard = true;
}

void ParticipationMonitor::endCycle() {
  for (Entry& e : entries_) {
    if (e.heard) {
      e.status = Status::Participating;
      e.missed = 0;
    } else if (e.status != Status::NeverHeard) {
      ++e.missed;
      if (e.status == Status::Participating && e.missed >= lost_after_) {
        e.status = Status::Lost;
        ++e.losses;
      }
    }
    e.heard = false;
  }
}

const char* toString(ParticipationMonitor::Status status) {
  switch (status) {
    case ParticipationMonitor::Status::NeverHeard: return "never heard";
    case ParticipationMonitor::Status::Participating: return "participating";
    case ParticipationMonitor::Status::Lost: return "lost";
  }
  return "?";
}

}  // namespace cunet
}  // namespace omni_hw

// One host's view of the CUnet network (ROS-free): its replica of the global memory, the
// stations it owns, the participation of the others, and the checks every received frame
// goes through. A process with several stations (the driver simulator) has one endpoint.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omni_hw/cunet_frame.hpp"
#include "omni_hw/cunet_link.hpp"
#include "omni_hw/cunet_memory.hpp"

namespace omni_hw {
namespace cunet {

struct EndpointConfig {
  std::vector<StationConfig> stations;  // the whole network
  std::vector<std::uint8_t> local;      // the stations this endpoint owns and sends
  unsigned lost_after_cycles = 10;
};

// Empty when valid, else what is wrong.
std::string validate(const EndpointConfig& config);

class Endpoint {
 public:
  // Throws std::invalid_argument with validate()'s message.
  Endpoint(EndpointConfig config, std::unique_ptr<Link> link);

  // One local cycle, receive side: takes every pending frame into the memory and updates
  // the participation of the other stations.
  void receive();
  // Writes into a local station's blocks; false for blocks it does not own.
  bool write(std::uint8_t address, std::size_t first_block, const std::uint8_t* data, std::size_t count);
  // Send side: sends `address`'s blocks with this cycle's counter; nextCycle() then
  // counts the cycle. sendAll() sends every local station and counts the cycle.
  void send(std::uint8_t address);
  void nextCycle() { ++cycle_; }
  void sendAll();

  // Checks a datagram and, when accepted, takes it into the memory (receive() calls this;
  // public for tests and the fuzzer).
  Verdict accept(const std::uint8_t* data, std::size_t size);

  const GlobalMemory& memory() const { return memory_; }
  const ParticipationMonitor& participation() const { return participation_; }
  std::uint64_t count(Verdict verdict) const { return counts_[static_cast<std::size_t>(verdict)]; }
  std::uint64_t rejected() const;  // every verdict but Accepted
  std::uint32_t cycle() const { return cycle_; }
  Link& link() { return *link_; }
  const Link& link() const { return *link_; }
  const EndpointConfig& config() const { return config_; }

 private:
  EndpointConfig config_;
  std::unique_ptr<Link> link_;
  GlobalMemory memory_;
  ParticipationMonitor participation_;
  std::array<std::uint64_t, static_cast<std::size_t>(Verdict::kCount)> counts_{};
  std::array<std::uint32_t, kMaxAddress + 1> last_cycle_{};
  std::uint32_t cycle_ = 0;
  Frame frame_;         // decode scratch
  FrameBuffer buffer_;  // encode scratch
};

}  // namespace cunet
}  // namespace omni_hw

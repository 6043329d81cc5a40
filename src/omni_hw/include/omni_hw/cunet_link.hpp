// How encoded CUnet frames travel between endpoints (ROS-free): the Link interface. The
// links that exist, one file each:
//  - UdpLink (udp_link.hpp): datagrams on loopback (the default), between processes or hosts;
//  - ShmLink (shm_link.hpp): POSIX shared memory between processes of one user on one host,
//    a slot per station that always holds the station's latest frame (CUnet's semantics:
//    state, not a queue);
//  - InProcessBus (in_process_bus.hpp): endpoints in one process (tests, benchmark baselines);
//  - FaultyLink (faulty_link.hpp): wraps any link to drop or corrupt frames;
//  - a CUnet board (MKY43): implement Link over the board vendor's driver, with send()
//    writing the station's owned blocks into the chip's memory and receive() reporting
//    the other stations' blocks once per cycle (build a Frame and encodeFrame() it so the
//    endpoint's checks stay the same). Not written here: no public register map.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace omni_hw {
namespace cunet {

using DatagramHandler = std::function<void(const std::uint8_t* data, std::size_t size)>;

class Link {
 public:
  virtual ~Link() = default;
  // Sends one encoded frame of local station `address` to every other endpoint.
  virtual void send(std::uint8_t address, const std::uint8_t* data, std::size_t size) = 0;
  // Hands every datagram received since the last call to `handler`; never blocks.
  virtual void receive(const DatagramHandler& handler) = 0;
  virtual std::string describe() const = 0;
  // Datagrams the link itself refused (unknown sender, truncated read).
  virtual std::uint64_t refused() const { return 0; }
};

}  // namespace cunet
}  // namespace omni_hw

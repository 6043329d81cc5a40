// How encoded CUnet frames travel between endpoints (ROS-free). One interface, three
// links that exist and one documented place:
//  - UdpLink: datagrams on loopback (the default), between processes or hosts;
//  - ShmLink: POSIX shared memory between processes on one host, a slot per station that
//    always holds the station's latest frame (CUnet's semantics: state, not a queue);
//  - InProcessBus: endpoints in one process (tests, benchmark baselines);
//  - a CUnet board (MKY43): implement Link over the board vendor's driver, with send()
//    writing the station's owned blocks into the chip's memory and receive() reporting
//    the other stations' blocks once per cycle (build a Frame and encodeFrame() it so the
//    endpoint's checks stay the same). Not written here: no public register map.
// FaultyLink wraps any link to drop or corrupt frames, for the driver simulator and tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "omni_hw/cunet_frame.hpp"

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

struct UdpConfig {
  std::string bind_address = "127.0.0.1";  // loopback by default: nothing off-host can command
  int port = 0;                            // 0: any free port (tests)
  std::vector<std::string> peers;          // "host:port" of every other endpoint
};

// Throws std::runtime_error naming the address and the system error.
class UdpLink : public Link {
 public:
  explicit UdpLink(const UdpConfig& config);
  ~UdpLink() override;
  void send(std::uint8_t address, const std::uint8_t* data, std::size_t size) override;
  void receive(const DatagramHandler& handler) override;
  std::string describe() const override;
  std::uint64_t refused() const override { return refused_; }
  // The bound port (useful with port 0).
  int port() const { return port_; }
  // Adds a peer after construction ("host:port"), e.g. once the other side's port is known.
  void addPeer(const std::string& peer);

 private:
  int fd_ = -1;
  int port_ = 0;
  std::string bind_address_;
  struct Peer;
  std::vector<std::unique_ptr<Peer>> peers_;
  std::uint64_t refused_ = 0;
};

// A POSIX shared-memory segment of 64 slots (one per address), each with a sequence
// counter (seqlock) and the station's latest frame. Readers report a slot once per new
// write. Several processes may open the same name; the first creates it.
class ShmLink : public Link {
 public:
  // `local` are the addresses this endpoint writes (it never reports their slots).
  ShmLink(const std::string& name, std::vector<std::uint8_t> local);
  ~ShmLink() override;
  void send(std::uint8_t address, const std::uint8_t* data, std::size_t size) override;
  void receive(const DatagramHandler& handler) override;
  std::string describe() const override;
  // Removes the segment's name (it stays mapped by whoever has it open).
  static void unlink(const std::string& name);

 private:
  struct Segment;
  std::string name_;
  std::vector<std::uint8_t> local_;
  Segment* segment_ = nullptr;
  std::array<std::uint32_t, kMaxAddress + 1> last_seq_{};
  std::vector<std::uint8_t> scratch_;
};

// Endpoints in one process: every datagram sent is queued for every other attached link.
class InProcessBus : public std::enable_shared_from_this<InProcessBus> {
 public:
  std::unique_ptr<Link> attach();

 private:
  class BusLink;
  friend class BusLink;
  std::mutex mutex_;
  std::vector<BusLink*> links_;
};

// Fault injection around a link: drops a fraction of the frames each way, corrupts a
// fraction (one random bit flipped), or mutes everything sent.
class FaultyLink : public Link {
 public:
  FaultyLink(std::unique_ptr<Link> inner, std::uint32_t seed = 1);
  void send(std::uint8_t address, const std::uint8_t* data, std::size_t size) override;
  void receive(const DatagramHandler& handler) override;
  std::string describe() const override;
  std::uint64_t refused() const override { return inner_->refused(); }

  // Fractions in [0, 1]; throw std::invalid_argument otherwise.
  void setDropFraction(double fraction);
  void setCorruptFraction(double fraction);
  double dropFraction() const { return drop_; }
  double corruptFraction() const { return corrupt_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t corrupted() const { return corrupted_; }

 private:
  bool roll(double fraction);
  std::unique_ptr<Link> inner_;
  std::mt19937 rng_;
  double drop_ = 0.0;
  double corrupt_ = 0.0;
  std::uint64_t dropped_ = 0;
  std::uint64_t corrupted_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace cunet
}  // namespace omni_hw

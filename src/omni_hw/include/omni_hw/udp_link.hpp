// CUnet frames as UDP datagrams (ROS-free); loopback by default.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "omni_hw/cunet_link.hpp"

namespace omni_hw {
namespace cunet {

struct UdpConfig {
  std::string bind_address = "127.0.0.1";  // loopback by default: nothing off-host can command
  int port = 0;                            // 0: any free port (tests)
  std::vector<std::string> peers;          // "host:port" of every other endpoint
};

// True for 127.0.0.0/8 and ::1: nothing off this host can reach a socket bound there.
bool isLoopbackAddress(const std::string& address);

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

}  // namespace cunet
}  // namespace omni_hw

#include "omni_hw/udp_link.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace omni_hw {
namespace cunet {

namespace {

std::string systemError(const std::string& what) { return what + ": " + std::strerror(errno); }

sockaddr_in parseEndpoint(const std::string& host, int port, const std::string& what) {
  if (port < 0 || port > 65535)
    throw std::runtime_error(what + " port is " + std::to_string(port) + "; allowed: 0..65535");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1)
    throw std::runtime_error(what + " address is '" + host + "'; allowed: a dotted IPv4 address such as 127.0.0.1");
  return addr;
}

// Sending never blocks the control loop: a full socket buffer drops the frame, as a missed
// cycle would.
constexpr std::size_t kMaxDatagramsPerReceive = 4096;

}  // namespace

bool isLoopbackAddress(const std::string& address) {
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return inet_pton(AF_INET6, address.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

struct UdpLink::Peer {
  std::string text;
  sockaddr_in addr;
};

UdpLink::UdpLink(const UdpConfig& config) : bind_address_(config.bind_address) {
  const sockaddr_in local = parseEndpoint(config.bind_address, config.port, "UDP bind");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(systemError("UDP socket"));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const std::string e = systemError("UDP bind to " + config.bind_address + ":" + std::to_string(config.port));
    ::close(fd_);
    throw std::runtime_error(e);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
  for (const std::string& p : config.peers) addPeer(p);
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpLink::addPeer(const std::string& peer) {
  const auto colon = peer.rfind(':');
  if (colon == std::string::npos)
    throw std::runtime_error("UDP peer is '" + peer + "'; allowed: host:port, such as 127.0.0.1:47101");
  int port = -1;
  try {
    port = std::stoi(peer.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::runtime_error("UDP peer is '" + peer + "'; allowed: host:port with a numeric port");
  }
  auto p = std::make_unique<Peer>();
  p->text = peer;
  p->addr = parseEndpoint(peer.substr(0, colon), port, "UDP peer");
  peers_.push_back(std::move(p));
}

void UdpLink::send(std::uint8_t, const std::uint8_t* data, std::size_t size) {
  for (const auto& p : peers_)
    ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&p->addr), sizeof(p->addr));
}

void UdpLink::receive(const DatagramHandler& handler) {
  // Large enough for any UDP datagram, so an oversized one is seen whole and refused by
  // the decoder instead of being truncated into something plausible.
  static thread_local std::vector<std::uint8_t> buffer(65536);
  for (std::size_t i = 0; i < kMaxDatagramsPerReceive; ++i) {
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return;  // EAGAIN: nothing more this cycle
    const bool known = std::any_of(peers_.begin(), peers_.end(), [&](const auto& p) {
      return p->addr.sin_addr.s_addr == from.sin_addr.s_addr && p->addr.sin_port == from.sin_port;
    });
    if (!known || std::size_t(n) > buffer.size()) {
      ++refused_;
      continue;
    }
    handler(buffer.data(), static_cast<std::size_t>(n));
  }
}

std::string UdpLink::describe() const {
  std::string s = "udp " + bind_address_ + ":" + std::to_string(port_) + " -> ";
  for (std::size_t i = 0; i < peers_.size(); ++i) s += (i ? ", " : "") + peers_[i]->text;
  return s;
}

}  // namespace cunet
}  // namespace omni_hw

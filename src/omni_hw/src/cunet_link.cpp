#include "omni_hw/cunet_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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

// ---------------------------------------------------------------------------------- UDP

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

// ------------------------------------------------------------------------ shared memory

namespace {
constexpr std::uint32_t kShmMagic = 0x43554e54;  // "CUNT"
constexpr std::uint32_t kShmVersion = 1;

struct ShmSlot {
  std::atomic<std::uint32_t> seq;  // odd while the owner writes
  std::uint32_t size;
  std::uint8_t data[kMaxFrameSize];
};
}  // namespace

struct ShmLink::Segment {
  std::atomic<std::uint32_t> magic;
  std::uint32_t version;
  std::uint32_t slot_size;
  std::uint32_t reserved;
  ShmSlot slots[kMaxAddress + 1];
};

ShmLink::ShmLink(const std::string& name, std::vector<std::uint8_t> local)
    : name_(name), local_(std::move(local)), scratch_(kMaxFrameSize) {
  if (name.size() < 2 || name[0] != '/' || name.find('/', 1) != std::string::npos)
    throw std::runtime_error("shared memory name is '" + name + "'; allowed: '/name' with no other '/'");
  for (std::uint8_t a : local_)
    if (a > kMaxAddress) throw std::runtime_error("local station " + std::to_string(a) + " is not in 1..63");
  const int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error(systemError("shm_open " + name));
  struct stat st{};
  if (::fstat(fd, &st) != 0 ||
      (st.st_size != 0 && st.st_size != static_cast<off_t>(sizeof(Segment))) ||
      (st.st_size == 0 && ::ftruncate(fd, sizeof(Segment)) != 0)) {
    const std::string e = st.st_size != 0 && st.st_size != static_cast<off_t>(sizeof(Segment))
                              ? "shared memory " + name + " has " + std::to_string(st.st_size) +
                                    " bytes, not the " + std::to_string(sizeof(Segment)) + " of this version"
                              : systemError("sizing shared memory " + name);
    ::close(fd);
    throw std::runtime_error(e);
  }
  void* p = ::mmap(nullptr, sizeof(Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) throw std::runtime_error(systemError("mmap " + name));
  segment_ = static_cast<Segment*>(p);
  std::uint32_t expected = 0;
  if (segment_->magic.compare_exchange_strong(expected, kShmMagic)) {
    segment_->version = kShmVersion;
    segment_->slot_size = sizeof(ShmSlot);
  } else if (expected != kShmMagic || segment_->version != kShmVersion || segment_->slot_size != sizeof(ShmSlot)) {
    ::munmap(segment_, sizeof(Segment));
    throw std::runtime_error("shared memory " + name + " is not a CUnet segment of this version");
  }
  for (std::size_t a = 0; a <= kMaxAddress; ++a) last_seq_[a] = segment_->slots[a].seq.load(std::memory_order_acquire);
}

ShmLink::~ShmLink() {
  if (segment_ != nullptr) ::munmap(segment_, sizeof(Segment));
}

void ShmLink::unlink(const std::string& name) { ::shm_unlink(name.c_str()); }

void ShmLink::send(std::uint8_t address, const std::uint8_t* data, std::size_t size) {
  if (address > kMaxAddress || size > kMaxFrameSize) return;
  ShmSlot& slot = segment_->slots[address];
  const std::uint32_t s = slot.seq.load(std::memory_order_relaxed);
  const std::uint32_t writing = (s | 1u) + ((s & 1u) ? 2u : 0u);  // odd; recovers from a writer that died mid-write
  slot.seq.store(writing, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  slot.size = static_cast<std::uint32_t>(size);
  std::memcpy(slot.data, data, size);
  slot.seq.store(writing + 1, std::memory_order_release);
}

void ShmLink::receive(const DatagramHandler& handler) {
  for (std::size_t a = 1; a <= kMaxAddress; ++a) {
    if (std::find(local_.begin(), local_.end(), a) != local_.end()) continue;
    ShmSlot& slot = segment_->slots[a];
    for (int attempt = 0; attempt < 3; ++attempt) {
      const std::uint32_t s1 = slot.seq.load(std::memory_order_acquire);
      if (s1 == last_seq_[a] || (s1 & 1u)) break;  // nothing new, or being written: next cycle
      const std::size_t size = std::min<std::size_t>(slot.size, kMaxFrameSize);
      std::memcpy(scratch_.data(), slot.data, size);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (slot.seq.load(std::memory_order_relaxed) != s1) continue;  // torn: read again
      last_seq_[a] = s1;
      handler(scratch_.data(), size);
      break;
    }
  }
}

std::string ShmLink::describe() const { return "shm " + name_; }

// --------------------------------------------------------------------------- in-process

class InProcessBus::BusLink : public Link {
 public:
  explicit BusLink(std::shared_ptr<InProcessBus> bus) : bus_(std::move(bus)) {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    bus_->links_.push_back(this);
  }
  ~BusLink() override {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    bus_->links_.erase(std::remove(bus_->links_.begin(), bus_->links_.end(), this), bus_->links_.end());
  }
  void send(std::uint8_t, const std::uint8_t* data, std::size_t size) override {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    for (BusLink* other : bus_->links_)
      if (other != this) other->inbox_.emplace_back(data, data + size);
  }
  void receive(const DatagramHandler& handler) override {
    std::deque<std::vector<std::uint8_t>> inbox;
    {
      std::lock_guard<std::mutex> lock(bus_->mutex_);
      inbox.swap(inbox_);
    }
    for (const auto& d : inbox) handler(d.data(), d.size());
  }
  std::string describe() const override { return "in-process bus"; }

 private:
  std::shared_ptr<InProcessBus> bus_;
  std::deque<std::vector<std::uint8_t>> inbox_;  // guarded by bus_->mutex_
};

std::unique_ptr<Link> InProcessBus::attach() { return std::make_unique<BusLink>(shared_from_this()); }

// -------------------------------------------------------------------------------- faults

FaultyLink::FaultyLink(std::unique_ptr<Link> inner, std::uint32_t seed)
    : inner_(std::move(inner)), rng_(seed), scratch_(65536) {}

bool FaultyLink::roll(double fraction) {
  return fraction > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < fraction;
}

void FaultyLink::setDropFraction(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw std::invalid_argument("drop fraction is " + std::to_string(fraction) + "; allowed: a number in [0, 1]");
  drop_ = fraction;
}

void FaultyLink::setCorruptFraction(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw std::invalid_argument("corrupt fraction is " + std::to_string(fraction) + "; allowed: a number in [0, 1]");
  corrupt_ = fraction;
}

void FaultyLink::send(std::uint8_t address, const std::uint8_t* data, std::size_t size) {
  if (roll(drop_)) {
    ++dropped_;
    return;
  }
  if (size > 0 && size <= scratch_.size() && roll(corrupt_)) {
    std::memcpy(scratch_.data(), data, size);
    const std::size_t bit = std::uniform_int_distribution<std::size_t>(0, size * 8 - 1)(rng_);
    scratch_[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    ++corrupted_;
    inner_->send(address, scratch_.data(), size);
    return;
  }
  inner_->send(address, data, size);
}

void FaultyLink::receive(const DatagramHandler& handler) {
  inner_->receive([&](const std::uint8_t* data, std::size_t size) {
    if (roll(drop_)) {
      ++dropped_;
      return;
    }
    if (size > 0 && size <= scratch_.size() && roll(corrupt_)) {
      std::vector<std::uint8_t> copy(data, data + size);
      const std::size_t bit = std::uniform_int_distribution<std::size_t>(0, size * 8 - 1)(rng_);
      copy[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      ++corrupted_;
      handler(copy.data(), size);
      return;
    }
    handler(data, size);
  });
}

std::string FaultyLink::describe() const { return inner_->describe() + " (with fault injection)"; }

}  // namespace cunet
}  // namespace omni_hw

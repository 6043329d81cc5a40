// Authenticated, replay-proof station blocks in CUnet's memory (ROS-free). The receiver
// of a real CUnet board reads the chip's memory and never sees a frame, so the proof sits
// in the memory itself: the last four blocks a station owns are its auth trailer
//   +0  8  the station's session nonce (random; a new one per session and renewal)
//   +8  4  counter, u32 LE, +1 per sealed update
//   +12 4  reserved, 0
//   +16 16 tag: the first 16 bytes of HMAC-SHA-256 with the bus key over
//          kAuthDomain, the station address (1 byte), the station's owned bytes up to the
//          tag, then the peers' nonces (the order is the caller's: doc/cunet.md)
// SecureSession is one station's side of it: it seals its own blocks and decides, by the
// same rule on the PC and on every driver, whether a peer's blocks are new, authentic data.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "omni_hw/cunet_key.hpp"
#include "omni_hw/cunet_memory.hpp"

namespace omni_hw {
namespace cunet {

constexpr char kAuthDomain[] = "omni-cunet-auth-v1";  // hashed without its terminating 0
constexpr std::size_t kAuthBlocks = 4;
constexpr std::size_t kAuthTrailerSize = kAuthBlocks * kBlockSize;  // 32
constexpr std::size_t kNonceSize = 8;
constexpr std::size_t kTagSize = 16;
constexpr std::size_t kNonceOffset = 0, kCounterOffset = 8, kReservedOffset = 12, kTagOffset = 16;  // in the trailer

using Nonce = std::array<std::uint8_t, kNonceSize>;
using Tag = std::array<std::uint8_t, kTagSize>;

// The tag over `covered` (a station's owned bytes up to its tag) and `peer_nonces`.
Tag computeTag(const Key& key, std::uint8_t address, const std::uint8_t* covered, std::size_t covered_size,
               const Nonce* peer_nonces, std::size_t peer_count);

// The trailer's fields in a station's owned bytes (`owned_size` >= kAuthTrailerSize).
Nonce trailerNonce(const std::uint8_t* owned, std::size_t owned_size);
std::uint32_t trailerCounter(const std::uint8_t* owned, std::size_t owned_size);

class SecureSession {
 public:
  enum class Result {
    Fresh,       // authentic and newer than anything accepted from that peer: use it
    NotNew,      // authentic, the same counter as last time: nothing new (not a fault)
    BadTag,      // does not verify with the key over my current nonce
    Replayed,    // authentic but older: an earlier counter or an earlier sender session
    OldNonce,    // authentic over my previous nonce (or none): the peer has not seen my renewal yet
    kCount
  };

  struct Options {
    std::size_t retired_per_peer = 8;       // earlier sender nonces remembered per peer in one epoch
    std::uint32_t counter_limit = 1u << 31;  // renew before my counter reaches this
  };

  // `peers`: the addresses this session verifies. Draws its first nonce.
  SecureSession(std::shared_ptr<const Key> key, std::uint8_t address, std::vector<std::uint8_t> peers, Options options);
  SecureSession(std::shared_ptr<const Key> key, std::uint8_t address, std::vector<std::uint8_t> peers)
      : SecureSession(std::move(key), address, std::move(peers), Options{}) {}

  // My side. The nonce is my sender session and my epoch: renew() draws a new one,
  // restarts my counter and forgets everything I tracked of my peers.
  std::uint8_t address() const { return address_; }
  const Nonce& nonce() const { return nonce_; }
  void renew();
  std::uint64_t renewals() const { return renewals_; }
  std::uint32_t nextCounter() const { return counter_; }
  // Writes my trailer into the last kAuthTrailerSize bytes of `owned` (my whole owned
  // range, payload first): nonce, counter, reserved zero and the tag over `peer_nonces`.
  void seal(std::uint8_t* owned, std::size_t owned_size, const Nonce* peer_nonces, std::size_t peer_count);

  // A peer's side: `owned` is the peer's whole owned range as read from memory;
  // `peer_nonces` the nonces its tag covers, as I know them, with slot `my_slot` mine (it
  // is taken from nonce(), whatever the caller put there).
  Result verify(std::uint8_t peer, const std::uint8_t* owned, std::size_t owned_size, const Nonce* peer_nonces,
                std::size_t peer_count, std::size_t my_slot);
  std::uint64_t count(std::uint8_t peer, Result result) const;

 private:
  struct Peer {
    std::uint8_t address = 0;
    bool tracking = false;  // a sender session of this peer is known in my epoch
    Nonce sender{};
    std::uint32_t last = 0;
    std::vector<Nonce> retired;
    // Nonce slots as last passed in, the value before and when it changed (in verify()
    // calls), to tell a peer one step behind from a forgery.
    std::vector<Nonce> slot_now, slot_before;
    std::vector<std::uint64_t> slot_changed;
    std::array<std::uint64_t, static_cast<std::size_t>(Result::kCount)> counts{};
  };
  Peer& peer(std::uint8_t address);
  const Peer& peer(std::uint8_t address) const;
  bool behind(const Peer& p, const std::uint8_t* owned, std::size_t owned_size, std::size_t count, std::size_t my_slot);
  bool tagMatches(std::uint8_t peer, const std::uint8_t* owned, std::size_t owned_size, const Nonce* nonces,
                  std::size_t count) const;
  Result check(Peer& p, const std::uint8_t* owned, std::size_t owned_size, const Nonce* peer_nonces,
               std::size_t peer_count, std::size_t my_slot);

  std::shared_ptr<const Key> key_;
  std::uint8_t address_;
  Options options_;
  Nonce nonce_{}, previous_{};  // previous_: the nonce before the last renewal (zeros at first)
  std::uint64_t verifies_ = 0, renewed_at_ = 0;
  std::uint32_t counter_ = 0;
  std::uint64_t renewals_ = 0;
  std::vector<Peer> peers_;
  std::vector<Nonce> scratch_;
};

const char* toString(SecureSession::Result result);

}  // namespace cunet
}  // namespace omni_hw

#include "omni_hw/secure_session.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include <sodium.h>

#include "omni_hw/little_endian.hpp"

namespace omni_hw {
namespace cunet {
namespace {

const Nonce kNoNonce{};
// A nonce replaced within this many verify() calls may still be in a peer's tag; and at
// most this many combinations are tried to find out (only for a tag that failed).
constexpr std::uint64_t kRecentVerifies = 256;
constexpr std::size_t kMaxBehindTries = 128;

Nonce randomNonce() {
  Nonce n;
  do randombytes_buf(n.data(), n.size());
  while (n == kNoNonce);  // zeros mean "never seen" in a peer's tag
  return n;
}

}  // namespace

Tag computeTag(const Key& key, std::uint8_t address, const std::uint8_t* covered, std::size_t covered_size,
               const Nonce* peer_nonces, std::size_t peer_count) {
  crypto_auth_hmacsha256_state st;
  crypto_auth_hmacsha256_init(&st, key.data(), kKeySize);
  crypto_auth_hmacsha256_update(&st, reinterpret_cast<const unsigned char*>(kAuthDomain), sizeof(kAuthDomain) - 1);
  crypto_auth_hmacsha256_update(&st, &address, 1);
  crypto_auth_hmacsha256_update(&st, covered, covered_size);
  for (std::size_t i = 0; i < peer_count; ++i) crypto_auth_hmacsha256_update(&st, peer_nonces[i].data(), kNonceSize);
  unsigned char full[crypto_auth_hmacsha256_BYTES];
  crypto_auth_hmacsha256_final(&st, full);
  Tag tag;
  std::memcpy(tag.data(), full, kTagSize);
  sodium_memzero(full, sizeof full);
  sodium_memzero(&st, sizeof st);
  return tag;
}

Nonce trailerNonce(const std::uint8_t* owned, std::size_t owned_size) {
  Nonce n;
  std::memcpy(n.data(), owned + owned_size - kAuthTrailerSize + kNonceOffset, kNonceSize);
  return n;
}

std::uint32_t trailerCounter(const std::uint8_t* owned, std::size_t owned_size) {
  return little_endian::getU32(owned + owned_size - kAuthTrailerSize + kCounterOffset);
}

const char* toString(SecureSession::Result result) {
  switch (result) {
    case SecureSession::Result::Fresh: return "fresh";
    case SecureSession::Result::NotNew: return "not new";
    case SecureSession::Result::BadTag: return "bad tag";
    case SecureSession::Result::Replayed: return "replayed";
    case SecureSession::Result::OldNonce: return "made for an old nonce";
    case SecureSession::Result::kCount: break;
  }
  return "?";
}

SecureSession::SecureSession(std::shared_ptr<const Key> key, std::uint8_t address, std::vector<std::uint8_t> peers,
                             Options options)
    : key_(std::move(key)), address_(address), options_(options) {
  if (!key_) throw std::invalid_argument("secure session without a key");
  if (options_.counter_limit < 2) throw std::invalid_argument("counter_limit is below 2");
  initCrypto();
  for (std::uint8_t a : peers) {
    Peer p;
    p.address = a;
    peers_.push_back(p);
  }
  nonce_ = randomNonce();
}

void SecureSession::renew() {
  previous_ = nonce_;
  nonce_ = randomNonce();
  counter_ = 0;
  ++renewals_;
  renewed_at_ = verifies_;
  for (Peer& p : peers_) {
    p.tracking = false;
    p.last = 0;
    p.retired.clear();
  }
}

void SecureSession::seal(std::uint8_t* owned, std::size_t owned_size, const Nonce* peer_nonces,
                         std::size_t peer_count) {
  if (owned_size < kAuthTrailerSize) throw std::invalid_argument("owned range smaller than the auth trailer");
  if (counter_ >= options_.counter_limit) renew();  // never let a peer see the counter wrap
  std::uint8_t* t = owned + owned_size - kAuthTrailerSize;
  std::memcpy(t + kNonceOffset, nonce_.data(), kNonceSize);
  little_endian::putU32(t + kCounterOffset, counter_++);
  little_endian::putU32(t + kReservedOffset, 0);
  const Tag tag = computeTag(*key_, address_, owned, owned_size - kTagSize, peer_nonces, peer_count);
  std::memcpy(t + kTagOffset, tag.data(), kTagSize);
}

SecureSession::Peer& SecureSession::peer(std::uint8_t address) {
  return const_cast<Peer&>(static_cast<const SecureSession*>(this)->peer(address));
}

const SecureSession::Peer& SecureSession::peer(std::uint8_t address) const {
  for (const Peer& p : peers_)
    if (p.address == address) return p;
  throw std::out_of_range("station " + std::to_string(address) + " is not a peer of station " +
                          std::to_string(address_));
}

std::uint64_t SecureSession::count(std::uint8_t address, Result result) const {
  return peer(address).counts[static_cast<std::size_t>(result)];
}

// Authentic over nonces just replaced (mine before my renewal, others' before theirs, or
// zeros: not yet known to the sender) is a peer that is one step behind, not a forgery;
// several may have changed at once (every driver renews when the PC is lost). Nothing is
// accepted either way.
bool SecureSession::behind(const Peer& p, const std::uint8_t* owned, std::size_t owned_size, std::size_t count,
                           std::size_t my_slot) {
  std::vector<std::array<Nonce, 3>> options(count);
  std::vector<std::size_t> n(count, 1);
  for (std::size_t s = 0; s < count; ++s) {
    options[s][0] = scratch_[s];
    const bool mine = s == my_slot;
    const Nonce before = mine ? previous_ : p.slot_before[s];
    const bool recent = verifies_ - (mine ? renewed_at_ : p.slot_changed[s]) <= kRecentVerifies;
    if (recent && before != scratch_[s] && before != kNoNonce) options[s][n[s]++] = before;
    if (scratch_[s] != kNoNonce) options[s][n[s]++] = kNoNonce;
  }
  std::vector<std::size_t> pick(count, 0);
  const std::vector<Nonce> current = scratch_;
  for (std::size_t tries = 0; tries < kMaxBehindTries; ++tries) {
    std::size_t s = 0;  // next combination, mixed radix; the first (all current) already failed
    while (s < count && ++pick[s] == n[s]) pick[s++] = 0;
    if (s == count) break;
    for (std::size_t k = 0; k < count; ++k) scratch_[k] = options[k][pick[k]];
    if (tagMatches(p.address, owned, owned_size, scratch_.data(), count)) {
      scratch_ = current;
      return true;
    }
  }
  scratch_ = current;
  return false;
}

bool SecureSession::tagMatches(std::uint8_t address, const std::uint8_t* owned, std::size_t owned_size,
                               const Nonce* nonces, std::size_t count) const {
  const Tag want = computeTag(*key_, address, owned, owned_size - kTagSize, nonces, count);
  return sodium_memcmp(want.data(), owned + owned_size - kTagSize, kTagSize) == 0;
}

SecureSession::Result SecureSession::verify(std::uint8_t address, const std::uint8_t* owned, std::size_t owned_size,
                                            const Nonce* peer_nonces, std::size_t peer_count, std::size_t my_slot) {
  Peer& p = peer(address);
  ++verifies_;
  const Result r = check(p, owned, owned_size, peer_nonces, peer_count, my_slot);
  ++p.counts[static_cast<std::size_t>(r)];
  return r;
}

SecureSession::Result SecureSession::check(Peer& p, const std::uint8_t* owned, std::size_t owned_size,
                                           const Nonce* peer_nonces, std::size_t peer_count, std::size_t my_slot) {
  if (owned == nullptr || owned_size < kAuthTrailerSize || my_slot >= peer_count) return Result::BadTag;
  scratch_.assign(peer_nonces, peer_nonces + peer_count);
  scratch_[my_slot] = nonce_;
  // Remember each slot's value and the one before it (only to classify a failure).
  p.slot_now.resize(peer_count);
  p.slot_before.resize(peer_count);
  p.slot_changed.resize(peer_count, 0);
  for (std::size_t s = 0; s < peer_count; ++s)
    if (scratch_[s] != p.slot_now[s]) {
      p.slot_before[s] = p.slot_now[s];
      p.slot_now[s] = scratch_[s];
      p.slot_changed[s] = verifies_;
    }
  if (!tagMatches(p.address, owned, owned_size, scratch_.data(), peer_count))
    return behind(p, owned, owned_size, peer_count, my_slot) ? Result::OldNonce : Result::BadTag;

  const Nonce sender = trailerNonce(owned, owned_size);
  const std::uint32_t counter = trailerCounter(owned, owned_size);
  if (p.tracking && sender == p.sender) {
    if (counter == p.last) return Result::NotNew;
    if (counter < p.last) return Result::Replayed;
    p.last = counter;
    return Result::Fresh;
  }
  if (std::find(p.retired.begin(), p.retired.end(), sender) != p.retired.end()) return Result::Replayed;
  // A sender session not seen in my epoch: the peer restarted or renewed.
  if (p.tracking) {
    if (p.retired.size() >= options_.retired_per_peer) {
      renew();  // cannot remember more: start an epoch in which all of them are invalid
      return Result::OldNonce;
    }
    p.retired.push_back(p.sender);
  }
  p.tracking = true;
  p.sender = sender;
  p.last = counter;
  return Result::Fresh;
}

}  // namespace cunet
}  // namespace omni_hw

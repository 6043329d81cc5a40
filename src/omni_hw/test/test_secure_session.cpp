// Authenticated, replay-proof blocks: the tag (a test vector for driver firmware), MAC
// refusal, replay refusal within a session and across restarts and renewals, counter wrap.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "omni_hw/secure_session.hpp"

using namespace omni_hw::cunet;
using Result = SecureSession::Result;

namespace {

std::shared_ptr<const Key> fixedKey(std::uint8_t first = 0) {
  std::uint8_t k[kKeySize];
  for (std::size_t i = 0; i < kKeySize; ++i) k[i] = static_cast<std::uint8_t>(first + i);
  return std::make_shared<const Key>(k);
}

Nonce nonceOf(std::uint8_t fill) {
  Nonce n;
  for (std::size_t i = 0; i < kNonceSize; ++i) n[i] = static_cast<std::uint8_t>(fill + i);
  return n;
}

std::string hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

// A PC (address 1, 4 command blocks) and two drivers (addresses 2, 3, 2 status blocks).
constexpr std::size_t kPcSize = (4 + kAuthBlocks) * kBlockSize;      // 64
constexpr std::size_t kDriverSize = (2 + kAuthBlocks) * kBlockSize;  // 48

struct Net {
  std::shared_ptr<const Key> key = fixedKey();
  SecureSession pc{key, 1, {2, 3}};
  SecureSession d2{key, 2, {1}};
  SecureSession d3{key, 3, {1}};
  std::vector<std::uint8_t> pc_blocks = std::vector<std::uint8_t>(kPcSize, 0x11);
  std::vector<std::uint8_t> d2_blocks = std::vector<std::uint8_t>(kDriverSize, 0x22);

  // The PC seals over the drivers' nonces as it last verified them: here, their current.
  std::vector<std::uint8_t> pcUpdate() {
    const Nonce n[2] = {d2.nonce(), d3.nonce()};
    pc.seal(pc_blocks.data(), pc_blocks.size(), n, 2);
    return pc_blocks;
  }
  std::vector<std::uint8_t> d2Update() {
    const Nonce n = pc.nonce();
    d2.seal(d2_blocks.data(), d2_blocks.size(), &n, 1);
    return d2_blocks;
  }
  Result atD2(const std::vector<std::uint8_t>& b) {
    const Nonce n[2] = {d2.nonce(), d3.nonce()};
    return d2.verify(1, b.data(), b.size(), n, 2, 0);
  }
  Result atPc(const std::vector<std::uint8_t>& b) {
    const Nonce n = pc.nonce();
    return pc.verify(2, b.data(), b.size(), &n, 1, 0);
  }
};

}  // namespace

// The vector of doc/cunet.md, for driver firmware: key 00..1f, driver 2 (blocks 8..13),
// status bytes 00..0f, its nonce a0..a7, counter 7, the PC's nonce 10..17.
TEST(CunetAuth, TestVectorOfTheDocumentation) {
  const auto key = fixedKey();
  std::vector<std::uint8_t> owned(kDriverSize, 0);
  for (std::size_t i = 0; i < 16; ++i) owned[i] = static_cast<std::uint8_t>(i);
  const Nonce mine = nonceOf(0xa0), pc = nonceOf(0x10);
  std::copy(mine.begin(), mine.end(), owned.begin() + 16);
  owned[24] = 7;  // counter 7, LE; reserved stays 0
  const Tag tag = computeTag(*key, 2, owned.data(), kDriverSize - kTagSize, &pc, 1);
  EXPECT_EQ(hex(tag.data(), tag.size()), "cdf3f54fa218c640835104839c3d5972");
  EXPECT_EQ(hex(owned.data(), kDriverSize - kTagSize),
            "000102030405060708090a0b0c0d0e0fa0a1a2a3a4a5a6a70700000000000000");
}

TEST(CunetAuth, SealedBlocksVerifyThenRepeatAsNotNew) {
  Net n;
  const auto b = n.pcUpdate();
  EXPECT_EQ(n.atD2(b), Result::Fresh);
  EXPECT_EQ(n.atD2(b), Result::NotNew);  // the 1 kHz driver sees each 500 Hz update twice
  EXPECT_EQ(n.atD2(n.pcUpdate()), Result::Fresh);
  EXPECT_EQ(n.atPc(n.d2Update()), Result::Fresh);
  EXPECT_EQ(trailerCounter(n.pc_blocks.data(), kPcSize), 1u);
  EXPECT_EQ(trailerNonce(n.pc_blocks.data(), kPcSize), n.pc.nonce());
  EXPECT_EQ(n.d2.count(1, Result::Fresh), 2u);
  EXPECT_EQ(n.d2.count(1, Result::NotNew), 1u);
}

TEST(CunetAuth, AFlippedBitInAnyCoveredByteIsRefused) {
  Net n;
  const auto good = n.pcUpdate();
  for (std::size_t bit = 0; bit < good.size() * 8; ++bit) {
    auto bad = good;
    bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_EQ(n.atD2(bad), Result::BadTag) << "bit " << bit;
  }
  const auto status = n.d2Update();
  for (std::size_t bit = 0; bit < status.size() * 8; ++bit) {
    auto bad = status;
    bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_EQ(n.atPc(bad), Result::BadTag) << "bit " << bit;
  }
  EXPECT_EQ(n.atD2(good), Result::Fresh);  // nothing of the above counted
}

TEST(CunetAuth, AWrongKeyOrAnotherPeersNonceIsRefused) {
  Net n;
  SecureSession forger(fixedKey(1), 1, {2, 3});
  std::vector<std::uint8_t> b(kPcSize, 0x33);
  const Nonce right[2] = {n.d2.nonce(), n.d3.nonce()};
  forger.seal(b.data(), b.size(), right, 2);
  EXPECT_EQ(n.atD2(b), Result::BadTag);
  // The right key, but made for a nonce driver 2 never had (another peer's, a guess).
  const Nonce other[2] = {n.d3.nonce(), n.d3.nonce()};
  n.pc.seal(b.data(), b.size(), other, 2);
  EXPECT_EQ(n.atD2(b), Result::BadTag);
  const Nonce guess[2] = {nonceOf(0x55), n.d3.nonce()};
  n.pc.seal(b.data(), b.size(), guess, 2);
  EXPECT_EQ(n.atD2(b), Result::BadTag);
  // Driver 3's status replayed as driver 2's: the address is covered.
  std::vector<std::uint8_t> s(kDriverSize, 0x44);
  const Nonce pcn = n.pc.nonce();
  n.d3.seal(s.data(), s.size(), &pcn, 1);
  EXPECT_EQ(n.atPc(s), Result::BadTag);
  EXPECT_EQ(n.d2.count(1, Result::BadTag), 3u);
}

TEST(CunetAuth, AnOldUpdateWithinTheSessionIsReplayed) {
  Net n;
  const auto old = n.pcUpdate();
  EXPECT_EQ(n.atD2(old), Result::Fresh);
  const auto now = n.pcUpdate();
  EXPECT_EQ(n.atD2(now), Result::Fresh);
  EXPECT_EQ(n.atD2(old), Result::Replayed);
  EXPECT_EQ(n.atD2(now), Result::NotNew);
}

TEST(CunetAuth, ThePcRestartsQuicklyAndItsOldSessionIsRefused) {
  Net n;
  const auto old = n.pcUpdate();
  EXPECT_EQ(n.atD2(old), Result::Fresh);
  // A new PC process: a new nonce, counter from 0. The drivers take it as a new session.
  SecureSession pc2(n.key, 1, {2, 3});
  std::vector<std::uint8_t> b(kPcSize, 0x66);
  const Nonce nn[2] = {n.d2.nonce(), n.d3.nonce()};
  pc2.seal(b.data(), b.size(), nn, 2);
  EXPECT_EQ(n.atD2(b), Result::Fresh);
  EXPECT_EQ(n.atD2(old), Result::Replayed);  // even with its higher counter
}

TEST(CunetAuth, AfterTheDriversRenewAPreviousPcSessionIsRefused) {
  Net n;
  std::vector<std::vector<std::uint8_t>> recorded;
  for (int i = 0; i < 5; ++i) {
    recorded.push_back(n.pcUpdate());
    EXPECT_EQ(n.atD2(recorded.back()), Result::Fresh);
  }
  // The PC dies; the driver's watchdog trips and it renews. Nothing recorded passes again,
  // as an old nonce of the driver's (one step back) or a bad tag (further back).
  n.d2.renew();
  for (const auto& r : recorded) EXPECT_NE(n.atD2(r), Result::Fresh);
  n.d2.renew();
  for (const auto& r : recorded) EXPECT_EQ(n.atD2(r), Result::BadTag);
  // The restarted PC, once it has verified the driver's new nonce, gets through.
  SecureSession pc2(n.key, 1, {2, 3});
  std::vector<std::uint8_t> b(kPcSize, 0x77);
  const Nonce nn[2] = {n.d2.nonce(), n.d3.nonce()};
  pc2.seal(b.data(), b.size(), nn, 2);
  EXPECT_EQ(n.atD2(b), Result::Fresh);
}

TEST(CunetAuth, ReplayedStatusAfterThePcDeclaredTheDriverLostIsRefused) {
  Net n;
  const auto alive = n.d2Update();
  EXPECT_EQ(n.atPc(alive), Result::Fresh);
  n.pc.renew();  // the PC declares driver 2 lost
  EXPECT_EQ(n.atPc(alive), Result::OldNonce);
  n.pc.renew();
  EXPECT_EQ(n.atPc(alive), Result::BadTag);
  // The driver, alive again, seals over the PC's new nonce: a new sender session? No, the
  // same sender nonce, but the PC forgot its tracking with the renewal: accepted fresh.
  EXPECT_EQ(n.atPc(n.d2Update()), Result::Fresh);
}

TEST(CunetAuth, ARetiredSenderSessionIsRefusedAndAFullListRenewsTheEpoch) {
  auto key = fixedKey();
  SecureSession::Options o;
  o.retired_per_peer = 2;
  SecureSession d(key, 2, {1}, o);
  auto update = [&](SecureSession& pc) {
    std::vector<std::uint8_t> b(kPcSize, 0x01);
    const Nonce nn[2] = {d.nonce(), nonceOf(9)};
    pc.seal(b.data(), b.size(), nn, 2);
    return b;
  };
  auto at = [&](const std::vector<std::uint8_t>& b) {
    const Nonce nn[2] = {d.nonce(), nonceOf(9)};
    return d.verify(1, b.data(), b.size(), nn, 2, 0);
  };
  SecureSession a(key, 1, {2}), b(key, 1, {2}), c(key, 1, {2}), e(key, 1, {2});
  const auto fa = update(a), fb = update(b), fc = update(c), fe = update(e);
  EXPECT_EQ(at(fa), Result::Fresh);
  EXPECT_EQ(at(fb), Result::Fresh);
  EXPECT_EQ(at(fa), Result::Replayed);  // a is retired
  EXPECT_EQ(at(fc), Result::Fresh);     // retired: a, b (full)
  EXPECT_EQ(at(fb), Result::Replayed);
  const auto renewals = d.renewals();
  EXPECT_EQ(at(fe), Result::OldNonce);  // no room to remember c: a new epoch instead
  EXPECT_EQ(d.renewals(), renewals + 1);
  for (const auto& f : {fa, fb, fc, fe}) EXPECT_NE(at(f), Result::Fresh);
  EXPECT_EQ(at(update(e)), Result::Fresh);  // made for the new nonce
}

TEST(CunetAuth, TheCounterRenewsTheSessionBeforeItCouldWrap) {
  auto key = fixedKey();
  SecureSession::Options o;
  o.counter_limit = 4;  // 2^31 in service
  SecureSession pc(key, 1, {2}, o);
  SecureSession d(key, 2, {1});
  std::vector<std::uint8_t> b(kPcSize, 0);
  auto update = [&] {
    const Nonce nn = d.nonce();
    pc.seal(b.data(), b.size(), &nn, 1);
    return b;
  };
  auto at = [&](const std::vector<std::uint8_t>& f) {
    const Nonce nn = d.nonce();
    return d.verify(1, f.data(), f.size(), &nn, 1, 0);
  };
  std::vector<std::vector<std::uint8_t>> first;
  for (std::uint32_t k = 0; k < 4; ++k) {
    first.push_back(update());
    EXPECT_EQ(trailerCounter(b.data(), b.size()), k);
    EXPECT_EQ(at(b), Result::Fresh);
  }
  const Nonce before = pc.nonce();
  EXPECT_EQ(pc.renewals(), 0u);
  const auto wrapped = update();  // the limit: a new nonce and counter 0
  EXPECT_EQ(pc.renewals(), 1u);
  EXPECT_NE(pc.nonce(), before);
  EXPECT_EQ(trailerCounter(wrapped.data(), wrapped.size()), 0u);
  EXPECT_EQ(at(wrapped), Result::Fresh);  // a new sender session at the driver
  for (const auto& f : first) EXPECT_EQ(at(f), Result::Replayed);
  EXPECT_THROW(SecureSession(key, 1, {2}, SecureSession::Options{8, 1}), std::invalid_argument);
}

TEST(CunetAuth, APeerOneStepBehindIsNotAForgery) {
  Net n;
  // The PC has not verified driver 2 yet: it seals over zeros for it.
  std::vector<std::uint8_t> b(kPcSize, 0);
  const Nonce none[2] = {Nonce{}, n.d3.nonce()};
  n.pc.seal(b.data(), b.size(), none, 2);
  EXPECT_EQ(n.atD2(b), Result::OldNonce);
  // Driver 3 renewed; driver 2 sees its new nonce before the PC's update reflects it.
  const auto made = n.pcUpdate();
  n.d3.renew();
  EXPECT_EQ(n.atD2(made), Result::OldNonce);
  EXPECT_EQ(n.atD2(n.pcUpdate()), Result::Fresh);
}

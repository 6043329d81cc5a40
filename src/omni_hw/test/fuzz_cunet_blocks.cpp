// libFuzzer target: arbitrary bytes into the PC's and a driver's memory blocks, then
// verification as the drivers and the PC do it. Built only with -Domni_hw_FUZZ=ON and
// clang (`make fuzz`). Aborts on a crash, a sanitizer report, or anything accepted that was
// not sealed with the key: without the key nothing may be Fresh or NotNew.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "omni_hw/cunet_bus.hpp"
#include "omni_hw/motor_protocol.hpp"
#include "omni_hw/secure_session.hpp"

namespace {

using namespace omni_hw;
using Result = cunet::SecureSession::Result;

struct Rig {
  CunetBusConfig bus;
  std::shared_ptr<const cunet::Key> key = std::make_shared<const cunet::Key>(cunet::Key::random());
  std::unique_ptr<cunet::SecureSession> pc, driver;
  Rig() {
    for (int i = 0; i < 4; ++i) {
      CunetDriverConfig d;
      d.joint = "wheel_" + std::to_string(i) + "_joint";
      d.address = static_cast<std::uint8_t>(2 + i);
      d.first_block = static_cast<std::uint8_t>(8 + 6 * i);
      bus.drivers.push_back(d);
    }
    pc = std::make_unique<cunet::SecureSession>(key, 1, std::vector<std::uint8_t>{2, 3, 4, 5});
    driver = std::make_unique<cunet::SecureSession>(key, 2, std::vector<std::uint8_t>{1});
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

bool accepted(Result r) { return r == Result::Fresh || r == Result::NotNew; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Rig& r = rig();
  const std::size_t pc_size = r.bus.pcBlocks() * cunet::kBlockSize;               // 64
  const std::size_t drv_size = CunetBusConfig::driverBlocks() * cunet::kBlockSize;  // 48
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  ++data;
  --size;
  std::vector<cunet::Nonce> nonces(4);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t k = 0; k < cunet::kNonceSize; ++k)
      nonces[i][k] = size > i * 8 + k ? data[(i * 8 + k) % size] : 0;

  // 1. Arbitrary bytes as the PC's blocks at a driver, and as a driver's blocks at the PC,
  //    with arbitrary (fuzzed) nonce slots and a short or long range: never accepted.
  std::vector<std::uint8_t> pc_blocks(pc_size, 0), drv_blocks(drv_size, 0);
  std::memcpy(pc_blocks.data(), data, std::min(size, pc_size));
  std::memcpy(drv_blocks.data(), data, std::min(size, drv_size));
  const std::size_t slot = mode % 4;
  if (accepted(r.driver->verify(1, pc_blocks.data(), pc_size, nonces.data(), 4, slot))) std::abort();
  const cunet::Nonce mine = r.pc->nonce();
  if (accepted(r.pc->verify(2, drv_blocks.data(), drv_size, &mine, 1, 0))) std::abort();
  if (accepted(r.pc->verify(3, data, std::min(size, drv_size), &mine, 1, 0))) std::abort();  // short: refused

  // 2. A genuinely sealed update, XORed with the input: accepted only while unchanged.
  std::vector<std::uint8_t> sealed(pc_size, 0);
  for (std::size_t i = 0; i < 4; ++i) {
    const cunet::Block b = motor_protocol::encodeCommand({1.5, true, static_cast<std::uint8_t>(i)});
    std::memcpy(sealed.data() + 8 * i, b.data(), b.size());
  }
  cunet::SecureSession sender(r.key, 1, {2});
  cunet::SecureSession receiver(r.key, 2, {1});
  const cunet::Nonce peer = receiver.nonce();
  sender.seal(sealed.data(), pc_size, &peer, 1);
  bool changed = false;
  for (std::size_t i = 0; i < pc_size && i < size; ++i) {
    sealed[i] ^= data[i];
    changed |= data[i] != 0;
  }
  const Result got = receiver.verify(1, sealed.data(), pc_size, &peer, 1, 0);
  if (changed == accepted(got)) std::abort();

  if (mode & 0x80) {  // now and then a renewal, so the epoch and retired paths are fuzzed too
    r.driver->renew();
    r.pc->renew();
  }
  return 0;
}

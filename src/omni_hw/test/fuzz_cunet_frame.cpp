// libFuzzer target: any datagram into the CUnet frame decoder, the endpoint's checks and
// the motor-protocol block decoders. Built only with -Domni_hw_FUZZ=ON and clang
// (`make fuzz`). A crash, a sanitizer report or a broken invariant aborts.
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "omni_hw/cunet_endpoint.hpp"
#include "omni_hw/motor_protocol.hpp"

namespace {

class NullLink : public omni_hw::cunet::Link {
 public:
  void send(std::uint8_t, const std::uint8_t*, std::size_t) override {}
  void receive(const omni_hw::cunet::DatagramHandler&) override {}
  std::string describe() const override { return "null"; }
};

omni_hw::cunet::Endpoint& endpoint() {
  using namespace omni_hw::cunet;
  static Endpoint e(EndpointConfig{{{1, 0, 4}, {2, 8, 2}, {3, 10, 2}, {4, 12, 2}, {5, 14, 2}}, {1}, 10},
                    std::make_unique<NullLink>());
  return e;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omni_hw;
  cunet::Frame frame;
  const cunet::Verdict v = cunet::decodeFrame(data, size, frame);
  if (v == cunet::Verdict::Accepted) {
    // What was accepted must be a frame the encoder would produce byte for byte.
    cunet::FrameBuffer again;
    const std::size_t n = cunet::encodeFrame(frame, again);
    if (n != size || !std::equal(again.begin(), again.begin() + static_cast<long>(n), data)) std::abort();
  }
  cunet::Endpoint& e = endpoint();
  const std::array<std::uint8_t, 8> before_pc = e.memory().block(0);
  e.accept(data, size);
  if (e.memory().block(0) != before_pc) std::abort();  // nobody writes the local station's blocks
  e.receive();

  if (size >= cunet::kBlockSize) {
    cunet::Block b;
    std::copy(data, data + cunet::kBlockSize, b.begin());
    motor_protocol::Command c;
    if (motor_protocol::decodeCommand(b, c) && !(std::abs(c.wheel_speed) <= motor_protocol::kMaxSpeed)) std::abort();
  }
  if (size >= 16) {
    motor_protocol::Status s;
    motor_protocol::decodeStatus(data, s);
  }
  return 0;
}

// CUnet shim costs.
// 0. One station's frame, sealed and verified (HMAC-SHA-256 trailer), beside the named
//    baseline of the same frame with the CRC only (BM_Baseline_CrcFrame_*): the PC's
//    (4 command blocks + trailer, 64 B) and a driver's (2 status blocks + trailer, 48 B).
// 1. Encode and decode per cycle, for the PC's side of one cycle (four command blocks into
//    one frame; four status frames checked, taken in and decoded), beside the named
//    baseline: copying the whole 512-byte memory once (BM_Baseline_Memcpy512).
// 2. A 1 kHz cycle with five stations (the PC and four drivers, two threads) on UDP
//    loopback: p99 of the PC cycle's start jitter, and command -> status latency (a
//    heartbeat written by the PC until the PC reads its echo from driver 0), beside the
//    baseline of the same loop over the in-process bus (no sockets).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "omni_hw/cunet_endpoint.hpp"
#include "omni_sim/driver_station.hpp"
#include "omni_hw/in_process_bus.hpp"
#include "omni_hw/udp_link.hpp"
#include "omni_hw/loop_timing.hpp"
#include "omni_hw/motor_protocol.hpp"
#include "omni_hw/secure_session.hpp"
#include "cunet_test_bus.hpp"

using namespace omni_hw;
using namespace omni_sim;
using omni_hw::cunet::SecureSession;

namespace {

CunetBusConfig bus() { return test::fourDriverBus(); }

std::shared_ptr<const cunet::Key> benchKey() {
  static const auto k = std::make_shared<const cunet::Key>(cunet::Key::random());
  return k;
}

// Keeps the last datagram sent; hands it back on receive (decode benchmarks feed it).
class CaptureLink : public cunet::Link {
 public:
  void send(std::uint8_t, const std::uint8_t* data, std::size_t size) override { last.assign(data, data + size); }
  void receive(const cunet::DatagramHandler&) override {}
  std::string describe() const override { return "capture"; }
  std::vector<std::uint8_t> last;
};

void BM_Baseline_Memcpy512(benchmark::State& state) {
  std::array<std::uint8_t, cunet::kMemorySize> a{}, b{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(a.data());
    std::memcpy(b.data(), a.data(), a.size());
    benchmark::DoNotOptimize(b.data());
    benchmark::ClobberMemory();
  }
}

// One frame of `blocks` blocks from station `address`: encoded and decoded (CRC-32 only).
void crcFrame(benchmark::State& state, std::uint8_t address, std::size_t blocks) {
  cunet::Frame f, g;
  f.address = address;
  f.block_count = static_cast<std::uint8_t>(blocks);
  cunet::FrameBuffer buf;
  std::uint32_t cycle = 0;
  for (auto _ : state) {
    f.cycle = ++cycle;
    f.data[0] = static_cast<std::uint8_t>(cycle);
    const std::size_t n = cunet::encodeFrame(f, buf);
    if (cunet::decodeFrame(buf.data(), n, g) != cunet::Verdict::Accepted) state.SkipWithError("refused");
    benchmark::DoNotOptimize(g.data.data());
  }
}

// The same frame, its blocks sealed by the sender and verified by the receiver from the
// decoded copy (as from memory), each tag over `nonces` peer nonces.
void sealedFrame(benchmark::State& state, std::uint8_t address, std::size_t blocks, std::size_t nonces) {
  SecureSession sender(benchKey(), address, {}), receiver(benchKey(), 99, {address});
  std::vector<cunet::Nonce> peer(nonces);
  peer[0] = receiver.nonce();
  cunet::Frame f, g;
  f.address = address;
  f.block_count = static_cast<std::uint8_t>(blocks);
  const std::size_t size = blocks * cunet::kBlockSize;
  cunet::FrameBuffer buf;
  std::uint32_t cycle = 0;
  for (auto _ : state) {
    f.cycle = ++cycle;
    f.data[0] = static_cast<std::uint8_t>(cycle);
    sender.seal(f.data.data(), size, peer.data(), peer.size());
    const std::size_t n = cunet::encodeFrame(f, buf);
    if (cunet::decodeFrame(buf.data(), n, g) != cunet::Verdict::Accepted ||
        receiver.verify(address, g.data.data(), size, peer.data(), peer.size(), 0) != SecureSession::Result::Fresh)
      state.SkipWithError("refused");
  }
}

void BM_Baseline_CrcFrame_Pc(benchmark::State& state) { crcFrame(state, 1, 8); }
void BM_SealedFrame_Pc(benchmark::State& state) { sealedFrame(state, 1, 8, 4); }
void BM_Baseline_CrcFrame_Driver(benchmark::State& state) { crcFrame(state, 2, 6); }
void BM_SealedFrame_Driver(benchmark::State& state) { sealedFrame(state, 2, 6, 1); }

void BM_EncodeCycle_Pc(benchmark::State& state) {
  const CunetBusConfig b = bus();
  auto link = std::make_unique<CaptureLink>();
  cunet::Endpoint pc(b.pcEndpoint(), std::move(link));
  std::uint8_t hb = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < 4; ++i) {
      const cunet::Block blk = motor_protocol::encodeCommand({1.25 * static_cast<double>(i), true, hb});
      pc.write(b.pc_address, b.commandBlock(i), blk.data(), 1);
    }
    pc.sendAll();
    ++hb;
    benchmark::ClobberMemory();
  }
}

void BM_DecodeCycle_Pc(benchmark::State& state) {
  const CunetBusConfig b = bus();
  // The four drivers' status frames for kCycles cycles, made beforehand: the endpoint
  // rightly refuses a repeated cycle counter.
  constexpr std::size_t kCycles = 4096;
  std::vector<std::vector<std::uint8_t>> frames;
  {
    auto cap = std::make_unique<CaptureLink>();
    CaptureLink* c = cap.get();
    cunet::Endpoint drv(b.driverEndpoint(), std::move(cap));
    for (std::size_t k = 0; k < kCycles; ++k) {
      for (std::size_t i = 0; i < 4; ++i) {
        motor_protocol::Status s;
        s.encoder_count = static_cast<std::int32_t>(1000 * k + i);
        s.measured_speed = 3.5;
        const auto bytes = motor_protocol::encodeStatus(s);
        drv.write(b.drivers[i].address, b.drivers[i].first_block, bytes.data(), 2);
        drv.send(b.drivers[i].address);
        frames.push_back(c->last);
      }
      drv.nextCycle();
    }
  }
  auto pc = std::make_unique<cunet::Endpoint>(b.pcEndpoint(), std::make_unique<CaptureLink>());
  std::size_t k = 0;
  std::int64_t sum = 0;
  for (auto _ : state) {
    if (k == kCycles) {  // start over with a fresh endpoint, untimed
      state.PauseTiming();
      if (pc->rejected() != 0) state.SkipWithError("frames were rejected");
      pc = std::make_unique<cunet::Endpoint>(b.pcEndpoint(), std::make_unique<CaptureLink>());
      k = 0;
      state.ResumeTiming();
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const auto& f = frames[4 * k + i];
      pc->accept(f.data(), f.size());
    }
    for (std::size_t i = 0; i < 4; ++i) {
      motor_protocol::Status s;
      motor_protocol::decodeStatus(pc->memory().bytes(b.drivers[i].first_block), s);
      sum += s.encoder_count;
    }
    ++k;
  }
  benchmark::DoNotOptimize(sum);
  if (pc->rejected() != 0) state.SkipWithError("frames were rejected");
}

// The five-station loop. The drivers' thread runs the DriverSimulator at 1 kHz; the PC's
// thread writes commands with a heartbeat at 1 kHz and watches driver 0's echo.
template <typename MakeLinks>
void cycleLoop(benchmark::State& state, MakeLinks make_links) {
  constexpr double kRate = 1000.0;
  constexpr int kCycles = 3000;
  for (auto _ : state) {
    const CunetBusConfig b = bus();
    auto [pc_link, drv_link] = make_links();
    cunet::Endpoint pc(b.pcEndpoint(), std::move(pc_link));
    // The PC's side of the authentication, as CunetRobotHW does it.
    std::vector<std::uint8_t> addresses;
    for (const auto& d : b.drivers) addresses.push_back(d.address);
    SecureSession session(benchKey(), b.pc_address, addresses);
    std::vector<cunet::Nonce> verified(b.drivers.size());
    std::vector<std::uint8_t> owned(b.pcBlocks() * cunet::kBlockSize);
    const std::size_t driver_size = CunetBusConfig::driverBlocks() * cunet::kBlockSize;
    DriverSimulator sim(b, MotorParams{}, DriverParams{}, DriverStationParams{}, std::move(drv_link), benchKey());
    std::atomic<bool> run{true};
    std::thread drivers([&] {
      MonotonicRate rate(kRate);
      const double t0 = monotonicNow();
      while (run) {
        sim.cycle(monotonicNow() - t0, 1.0 / kRate);
        rate.sleep();
      }
    });
    LoopTimingStats stats(1.0 / kRate, kCycles);
    std::vector<double> sent_at(256, -1.0), latency;
    std::uint8_t hb = 0, last_echo = 0;
    bool have_echo = false;
    MonotonicRate rate(kRate);
    for (int k = 0; k < kCycles; ++k) {
      pc.receive();
      const double now = monotonicNow();
      bool fresh0 = false;
      for (std::size_t i = 0; i < b.drivers.size(); ++i) {
        const std::uint8_t* st = pc.memory().bytes(b.drivers[i].first_block);
        const cunet::Nonce mine = session.nonce();
        if (session.verify(b.drivers[i].address, st, driver_size, &mine, 1, 0) == SecureSession::Result::Fresh) {
          verified[i] = cunet::trailerNonce(st, driver_size);
          fresh0 |= i == 0;
        }
      }
      motor_protocol::Status s;
      if (fresh0 && motor_protocol::decodeStatus(pc.memory().bytes(b.drivers[0].first_block), s) &&
          (!have_echo || s.heartbeat_echo != last_echo)) {
        if (have_echo && sent_at[s.heartbeat_echo] > 0.0) latency.push_back(now - sent_at[s.heartbeat_echo]);
        last_echo = s.heartbeat_echo;
        have_echo = true;
      }
      for (std::size_t i = 0; i < 4; ++i) {
        const cunet::Block blk = motor_protocol::encodeCommand({1.0, true, hb});
        std::copy(blk.begin(), blk.end(), owned.begin() + static_cast<long>(i * cunet::kBlockSize));
      }
      session.seal(owned.data(), owned.size(), verified.data(), verified.size());
      pc.write(b.pc_address, b.pc_first_block, owned.data(), b.pcBlocks());
      sent_at[hb] = monotonicNow();
      pc.sendAll();
      ++hb;
      stats.addCycle(rate.sleep(), 0.0);
    }
    run = false;
    drivers.join();
    std::sort(latency.begin(), latency.end());
    auto q = [&](double p) {
      return latency.empty() ? -1.0 : latency[std::min(latency.size() - 1, static_cast<std::size_t>(p * latency.size()))];
    };
    state.counters["jitter_p50_us"] = stats.jitterQuantile(0.50) * 1e6;
    state.counters["jitter_p99_us"] = stats.jitterQuantile(0.99) * 1e6;
    state.counters["latency_p50_us"] = q(0.50) * 1e6;
    state.counters["latency_p99_us"] = q(0.99) * 1e6;
    state.counters["echoes"] = static_cast<double>(latency.size());
    state.counters["rejected"] = static_cast<double>(pc.rejected());
  }
}

void BM_Cycle1kHz_FiveStations_Udp(benchmark::State& state) {
  cycleLoop(state, [] {
    auto a = std::make_unique<cunet::UdpLink>(cunet::UdpConfig{"127.0.0.1", 0, {}});
    auto d = std::make_unique<cunet::UdpLink>(cunet::UdpConfig{"127.0.0.1", 0, {}});
    a->addPeer("127.0.0.1:" + std::to_string(d->port()));
    d->addPeer("127.0.0.1:" + std::to_string(a->port()));
    return std::pair<std::unique_ptr<cunet::Link>, std::unique_ptr<cunet::Link>>(std::move(a), std::move(d));
  });
}

void BM_Baseline_Cycle1kHz_FiveStations_InProcess(benchmark::State& state) {
  cycleLoop(state, [] {
    auto shared = std::make_shared<cunet::InProcessBus>();
    return std::pair<std::unique_ptr<cunet::Link>, std::unique_ptr<cunet::Link>>(shared->attach(), shared->attach());
  });
}

}  // namespace

BENCHMARK(BM_Baseline_CrcFrame_Pc);
BENCHMARK(BM_SealedFrame_Pc);
BENCHMARK(BM_Baseline_CrcFrame_Driver);
BENCHMARK(BM_SealedFrame_Driver);
BENCHMARK(BM_Baseline_Memcpy512);
BENCHMARK(BM_EncodeCycle_Pc);
BENCHMARK(BM_DecodeCycle_Pc);
BENCHMARK(BM_Baseline_Cycle1kHz_FiveStations_InProcess)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Cycle1kHz_FiveStations_Udp)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();

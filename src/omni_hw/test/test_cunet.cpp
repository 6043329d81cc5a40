// The CUnet shim: memory ownership, participation, the frame codec, links, the endpoint's
// checks, the motor-driver protocol and its fixed point, and both watchdogs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <set>

#include "omni_hw/cunet_endpoint.hpp"
#include "omni_hw/cunet_frame.hpp"
#include "omni_hw/cunet_link.hpp"
#include "omni_hw/faulty_link.hpp"
#include "omni_hw/in_process_bus.hpp"
#include "omni_hw/shm_link.hpp"
#include "omni_hw/udp_link.hpp"
#include "omni_hw/cunet_memory.hpp"
#include "omni_hw/motor_protocol.hpp"

using namespace omni_hw;
using namespace omni_hw::cunet;

namespace {

std::vector<StationConfig> network() { return {{1, 0, 4}, {2, 8, 2}, {3, 10, 2}}; }

Frame frameOf(std::uint8_t address, std::uint32_t cycle, std::uint8_t first, std::uint8_t count, std::uint8_t fill) {
  Frame f;
  f.address = address;
  f.cycle = cycle;
  f.first_block = first;
  f.block_count = count;
  for (std::size_t i = 0; i < std::size_t(count) * kBlockSize; ++i) f.data[i] = static_cast<std::uint8_t>(fill + i);
  return f;
}

std::vector<std::uint8_t> encoded(const Frame& f) {
  FrameBuffer b;
  const std::size_t n = encodeFrame(f, b);
  return {b.begin(), b.begin() + static_cast<long>(n)};
}

}  // namespace

// ------------------------------------------------------------------------------ memory

TEST(CunetMemory, StationWritesOnlyItsOwnBlocks) {
  GlobalMemory m(network());
  const std::uint8_t data[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  EXPECT_TRUE(m.write(2, 8, data, 2));
  EXPECT_EQ(m.block(9)[7], 16);
  // Station 2 may not write station 3's blocks, nor station 1's, nor straddle its end.
  EXPECT_FALSE(m.write(2, 10, data, 1));
  EXPECT_FALSE(m.write(2, 0, data, 1));
  EXPECT_FALSE(m.write(2, 9, data, 2));
  EXPECT_FALSE(m.write(4, 20, data, 1));  // not a station
  EXPECT_FALSE(m.write(2, 8, data, 0));
  EXPECT_EQ(m.block(10)[0], 0);
  EXPECT_EQ(m.block(0)[0], 0);
}

TEST(CunetMemory, ValidatesTheNetwork) {
  auto check = [](std::vector<StationConfig> s) { return validate(s); };
  EXPECT_EQ(check(network()), "");
  EXPECT_NE(check({}), "");
  EXPECT_NE(check({{0, 0, 1}}).find("allowed: 1..63"), std::string::npos);
  EXPECT_NE(check({{64, 0, 1}}).find("allowed: 1..63"), std::string::npos);
  EXPECT_NE(check({{1, 0, 1}, {1, 2, 1}}).find("twice"), std::string::npos);
  EXPECT_NE(check({{1, 0, 4}, {2, 3, 2}}).find("both own block 3"), std::string::npos);
  EXPECT_NE(check({{1, 60, 8}}).find("blocks 0..63"), std::string::npos);
  EXPECT_NE(check({{1, 0, 0}}).find("0 blocks"), std::string::npos);
  EXPECT_THROW(GlobalMemory({{1, 0, 4}, {2, 3, 2}}), std::invalid_argument);
}

TEST(CunetParticipation, JoinsLosesAfterNCyclesAndRejoins) {
  ParticipationMonitor p({2, 3}, 3);
  EXPECT_EQ(p.status(2), ParticipationMonitor::Status::NeverHeard);
  p.endCycle();
  EXPECT_EQ(p.status(2), ParticipationMonitor::Status::NeverHeard);  // silence before joining is not a loss
  p.heard(2);
  p.endCycle();
  EXPECT_TRUE(p.participating(2));
  EXPECT_FALSE(p.participating(3));
  p.endCycle();
  p.endCycle();
  EXPECT_TRUE(p.participating(2));  // two missed cycles: still in
  EXPECT_EQ(p.missedCycles(2), 2u);
  p.endCycle();
  EXPECT_EQ(p.status(2), ParticipationMonitor::Status::Lost);  // the third
  EXPECT_EQ(p.losses(2), 1u);
  p.heard(2);
  p.endCycle();
  EXPECT_TRUE(p.participating(2));
  EXPECT_EQ(p.missedCycles(2), 0u);
  EXPECT_THROW(p.status(9), std::out_of_range);
  EXPECT_THROW(ParticipationMonitor({2}, 0), std::invalid_argument);
}

// ------------------------------------------------------------------------------- codec

TEST(CunetFrame, RoundTrips) {
  const Frame f = frameOf(3, 0xfffffffe, 10, 2, 7);
  const auto bytes = encoded(f);
  ASSERT_EQ(bytes.size(), kFrameHeaderSize + 16 + kFrameCheckSize);
  Frame g;
  ASSERT_EQ(decodeFrame(bytes.data(), bytes.size(), g), Verdict::Accepted);
  EXPECT_EQ(g.address, 3);
  EXPECT_EQ(g.cycle, 0xfffffffeu);
  EXPECT_EQ(g.first_block, 10);
  EXPECT_EQ(g.block_count, 2);
  EXPECT_TRUE(std::equal(f.data.begin(), f.data.begin() + 16, g.data.begin()));
  // The whole memory in one frame is the largest.
  EXPECT_EQ(encoded(frameOf(1, 0, 0, 64, 0)).size(), kMaxFrameSize);
  // A range beyond the memory cannot be encoded.
  FrameBuffer b;
  EXPECT_EQ(encodeFrame(frameOf(1, 0, 60, 8, 0), b), 0u);
  EXPECT_EQ(encodeFrame(frameOf(1, 0, 0, 0, 0), b), 0u);
}

TEST(CunetFrame, RejectsEveryMalformedShape) {
  const auto good = encoded(frameOf(2, 5, 8, 2, 1));
  Frame out;
  EXPECT_EQ(decodeFrame(nullptr, 0, out), Verdict::TooShort);
  for (std::size_t n = 0; n < good.size(); ++n)  // every truncation
    EXPECT_NE(decodeFrame(good.data(), n, out), Verdict::Accepted) << n;
  std::vector<std::uint8_t> big(kMaxFrameSize + 1, 0);
  EXPECT_EQ(decodeFrame(big.data(), big.size(), out), Verdict::TooLong);
  auto bad = good;
  bad[0] = 'X';
  EXPECT_EQ(decodeFrame(bad.data(), bad.size(), out), Verdict::BadMagic);
  bad = good;
  bad[2] = 2;
  EXPECT_EQ(decodeFrame(bad.data(), bad.size(), out), Verdict::BadVersion);
  bad = good;
  bad[9] = 0;
  EXPECT_EQ(decodeFrame(bad.data(), bad.size(), out), Verdict::BadRange);
  bad = good;
  bad[8] = 63;  // 63 + 2 blocks > 64
  EXPECT_EQ(decodeFrame(bad.data(), bad.size(), out), Verdict::BadRange);
  bad = good;
  bad[9] = 3;  // says three blocks, carries two
  EXPECT_EQ(decodeFrame(bad.data(), bad.size(), out), Verdict::BadLength);
  bad = good;
  bad.push_back(0);  // one byte of trailing garbage
  EXPECT_EQ(decodeFrame(bad.data(), bad.size(), out), Verdict::BadLength);
}

TEST(CunetFrame, EverySingleBitFlipIsCaught) {
  const auto good = encoded(frameOf(2, 77, 8, 2, 3));
  Frame out;
  for (std::size_t bit = 0; bit < good.size() * 8; ++bit) {
    auto bad = good;
    bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_NE(decodeFrame(bad.data(), bad.size(), out), Verdict::Accepted) << "bit " << bit;
  }
}

TEST(CunetFrame, CycleOrderAcrossTheWrap) {
  EXPECT_TRUE(cycleAfter(1, 0));
  EXPECT_FALSE(cycleAfter(0, 0));
  EXPECT_FALSE(cycleAfter(0, 1));
  EXPECT_TRUE(cycleAfter(0, 0xffffffffu));
  EXPECT_TRUE(cycleAfter(5, 0xfffffff0u));
  EXPECT_FALSE(cycleAfter(0xfffffff0u, 5));
}

// ---------------------------------------------------------------------------- endpoint

namespace {
struct Pair {
  std::shared_ptr<InProcessBus> bus = std::make_shared<InProcessBus>();
  Endpoint pc{EndpointConfig{network(), {1}, 3}, bus->attach()};
  Endpoint drivers{EndpointConfig{network(), {2, 3}, 3}, bus->attach()};
};
}  // namespace

TEST(CunetEndpoint, EveryStationSeesEveryBlock) {
  Pair p;
  const std::uint8_t cmd[8] = {9, 9, 9, 9, 9, 9, 9, 9};
  ASSERT_TRUE(p.pc.write(1, 2, cmd, 1));
  EXPECT_FALSE(p.pc.write(2, 8, cmd, 1));  // not a local station
  EXPECT_FALSE(p.pc.write(1, 4, cmd, 1));  // not owned
  const std::uint8_t st[16] = {5};
  ASSERT_TRUE(p.drivers.write(3, 10, st, 2));
  p.pc.sendAll();
  p.drivers.sendAll();
  p.pc.receive();
  p.drivers.receive();
  EXPECT_EQ(p.drivers.memory().block(2)[0], 9);
  EXPECT_EQ(p.pc.memory().block(10)[0], 5);
  EXPECT_TRUE(p.pc.participation().participating(2));
  EXPECT_TRUE(p.pc.participation().participating(3));
  EXPECT_TRUE(p.drivers.participation().participating(1));
  EXPECT_EQ(p.pc.count(Verdict::Accepted), 2u);
  EXPECT_EQ(p.pc.rejected(), 0u);
}

TEST(CunetEndpoint, RefusesForeignSpoofedStaleAndUnownedFrames) {
  Pair p;
  auto feed = [&](const Frame& f) {
    const auto b = encoded(f);
    return p.pc.accept(b.data(), b.size());
  };
  EXPECT_EQ(feed(frameOf(9, 1, 20, 1, 0)), Verdict::UnknownStation);
  EXPECT_EQ(feed(frameOf(1, 1, 0, 1, 0)), Verdict::LocalStation);
  EXPECT_EQ(feed(frameOf(2, 1, 10, 2, 0)), Verdict::NotOwner);  // station 3's blocks
  EXPECT_EQ(feed(frameOf(2, 1, 0, 1, 0)), Verdict::NotOwner);   // the PC's blocks
  EXPECT_EQ(p.pc.memory().block(10)[0], 0);
  EXPECT_EQ(p.pc.memory().block(0)[0], 0);

  EXPECT_EQ(feed(frameOf(2, 100, 8, 2, 1)), Verdict::Accepted);
  p.pc.receive();  // joins
  EXPECT_EQ(feed(frameOf(2, 100, 8, 2, 2)), Verdict::OutOfOrder);  // duplicate
  EXPECT_EQ(feed(frameOf(2, 99, 8, 2, 3)), Verdict::OutOfOrder);   // older
  EXPECT_EQ(p.pc.memory().block(8)[0], 1);
  EXPECT_EQ(feed(frameOf(2, 101, 8, 2, 4)), Verdict::Accepted);
  EXPECT_EQ(p.pc.memory().block(8)[0], 4);
  // A driver that restarts counts from 0 again: accepted once it has been declared lost.
  for (int i = 0; i < 4; ++i) p.pc.receive();  // the cycle that heard 101, then three silent
  EXPECT_EQ(p.pc.participation().status(2), ParticipationMonitor::Status::Lost);
  EXPECT_EQ(feed(frameOf(2, 0, 8, 2, 5)), Verdict::Accepted);
  EXPECT_EQ(p.pc.count(Verdict::OutOfOrder), 2u);
  EXPECT_EQ(p.pc.rejected(), 6u);
}

TEST(CunetEndpoint, ValidatesItsConfiguration) {
  auto bus = std::make_shared<InProcessBus>();
  EXPECT_THROW(Endpoint(EndpointConfig{network(), {}, 3}, bus->attach()), std::invalid_argument);
  EXPECT_THROW(Endpoint(EndpointConfig{network(), {7}, 3}, bus->attach()), std::invalid_argument);
  EXPECT_THROW(Endpoint(EndpointConfig{network(), {1}, 0}, bus->attach()), std::invalid_argument);
  EXPECT_THROW(Endpoint(EndpointConfig{network(), {1}, 3}, nullptr), std::invalid_argument);
}

// ------------------------------------------------------------------------------- links

TEST(CunetLinks, UdpLoopbackCarriesFramesAndRefusesStrangers) {
  UdpLink a(UdpConfig{"127.0.0.1", 0, {}});
  UdpLink b(UdpConfig{"127.0.0.1", 0, {}});
  UdpLink stranger(UdpConfig{"127.0.0.1", 0, {}});
  a.addPeer("127.0.0.1:" + std::to_string(b.port()));
  b.addPeer("127.0.0.1:" + std::to_string(a.port()));
  stranger.addPeer("127.0.0.1:" + std::to_string(b.port()));
  const auto f = encoded(frameOf(1, 3, 0, 4, 1));
  a.send(1, f.data(), f.size());
  stranger.send(1, f.data(), f.size());
  std::vector<std::vector<std::uint8_t>> got;
  for (int i = 0; i < 200 && got.empty(); ++i) {
    usleep(1000);
    b.receive([&](const std::uint8_t* d, std::size_t n) { got.emplace_back(d, d + n); });
  }
  usleep(5000);
  b.receive([&](const std::uint8_t* d, std::size_t n) { got.emplace_back(d, d + n); });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], f);
  EXPECT_EQ(b.refused(), 1u);
  // Bad configuration names the value.
  EXPECT_THROW(UdpLink(UdpConfig{"localhost", 0, {}}), std::runtime_error);
  EXPECT_TRUE(isLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(isLoopbackAddress("127.200.3.4"));
  EXPECT_TRUE(isLoopbackAddress("::1"));
  EXPECT_FALSE(isLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(isLoopbackAddress("192.168.1.5"));
  EXPECT_FALSE(isLoopbackAddress("128.0.0.1"));
  EXPECT_FALSE(isLoopbackAddress("localhost"));
  EXPECT_THROW(a.addPeer("127.0.0.1"), std::runtime_error);
  EXPECT_THROW(a.addPeer("127.0.0.1:70000"), std::runtime_error);
}

TEST(CunetLinks, UdpOversizedDatagramIsSeenWholeAndRejected) {
  auto a = std::make_unique<UdpLink>(UdpConfig{"127.0.0.1", 0, {}});
  auto b = std::make_unique<UdpLink>(UdpConfig{"127.0.0.1", 0, {}});
  a->addPeer("127.0.0.1:" + std::to_string(b->port()));
  b->addPeer("127.0.0.1:" + std::to_string(a->port()));
  UdpLink* sender = a.get();
  Endpoint pc(EndpointConfig{network(), {1}, 3}, std::move(b));
  std::vector<std::uint8_t> huge(4000, 'C');
  sender->send(2, huge.data(), huge.size());
  std::vector<std::uint8_t> tiny(3, 'C');
  sender->send(2, tiny.data(), tiny.size());
  for (int i = 0; i < 200 && pc.rejected() < 2; ++i) {
    usleep(1000);
    pc.receive();
  }
  EXPECT_EQ(pc.count(Verdict::TooLong), 1u);
  EXPECT_EQ(pc.count(Verdict::TooShort), 1u);
}

TEST(CunetLinks, SharedMemoryBetweenTwoMappings) {
  const std::string name = "/omni_cunet_test_" + std::to_string(getpid());
  ShmLink::unlink(name);
  {
    ShmLink pc(name, {1});
    ShmLink drivers(name, {2, 3});
    const auto f = encoded(frameOf(2, 1, 8, 2, 4));
    drivers.send(2, f.data(), f.size());
    int seen = 0;
    std::vector<std::uint8_t> got;
    pc.receive([&](const std::uint8_t* d, std::size_t n) {
      ++seen;
      got.assign(d, d + n);
    });
    EXPECT_EQ(seen, 1);
    EXPECT_EQ(got, f);
    pc.receive([&](const std::uint8_t*, std::size_t) { ++seen; });
    EXPECT_EQ(seen, 1);  // a slot is reported once per write
    drivers.receive([&](const std::uint8_t*, std::size_t) { ++seen; });
    EXPECT_EQ(seen, 1);  // never one's own slots
    // Latest value, not a queue: two writes before a read are one report.
    const auto g = encoded(frameOf(2, 2, 8, 2, 5));
    drivers.send(2, f.data(), f.size());
    drivers.send(2, g.data(), g.size());
    pc.receive([&](const std::uint8_t* d, std::size_t n) {
      ++seen;
      got.assign(d, d + n);
    });
    EXPECT_EQ(seen, 2);
    EXPECT_EQ(got, g);
  }
  ShmLink::unlink(name);
  EXPECT_THROW(ShmLink("no_slash", {1}), std::runtime_error);
}

TEST(CunetLinks, FaultyLinkDropsAndCorruptsTheRequestedFractions) {
  auto bus = std::make_shared<InProcessBus>();
  auto faulty = std::make_unique<FaultyLink>(bus->attach(), 42);
  FaultyLink* f = faulty.get();
  Endpoint rx(EndpointConfig{network(), {1}, 3}, bus->attach());
  f->setDropFraction(0.1);
  const auto frame = frameOf(2, 0, 8, 2, 0);
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Frame fr = frame;
    fr.cycle = static_cast<std::uint32_t>(i + 1);
    const auto b = encoded(fr);
    f->send(2, b.data(), b.size());
  }
  rx.receive();
  // 10 % of 20000: binomial sigma 42; 5 sigma either way.
  EXPECT_NEAR(static_cast<double>(f->dropped()), 2000.0, 212.0);
  EXPECT_EQ(rx.count(Verdict::Accepted), n - f->dropped());
  f->setDropFraction(0.0);
  f->setCorruptFraction(1.0);
  for (int i = 0; i < 100; ++i) {
    Frame fr = frame;
    fr.cycle = static_cast<std::uint32_t>(n + i + 1);
    const auto b = encoded(fr);
    f->send(2, b.data(), b.size());
  }
  rx.receive();
  EXPECT_EQ(f->corrupted(), 100u);
  EXPECT_EQ(rx.count(Verdict::Accepted), n - f->dropped());  // none of the corrupted got in
  EXPECT_THROW(f->setDropFraction(1.5), std::invalid_argument);
  EXPECT_THROW(f->setCorruptFraction(std::nan("")), std::invalid_argument);
}

// ---------------------------------------------------------------------------- protocol

TEST(MotorProtocol, SpeedFixedPointRoundTripsWithinHalfAnLsb) {
  using namespace motor_protocol;
  for (double v = -kMaxSpeed; v <= kMaxSpeed; v += 0.123457)
    EXPECT_NEAR(speedFromFixed(speedToFixed(v)), v, kSpeedLsb / 2 + 1e-12) << v;
  EXPECT_EQ(speedToFixed(0.0), 0);
  EXPECT_EQ(speedToFixed(kSpeedLsb), 1);
  EXPECT_EQ(speedToFixed(-kSpeedLsb), -1);
  EXPECT_EQ(speedToFixed(1e9), speedToFixed(kMaxSpeed));  // clamps
  EXPECT_EQ(speedToFixed(-1e9), speedToFixed(-kMaxSpeed));
  EXPECT_EQ(speedToFixed(std::nan("")), 0);
  EXPECT_EQ(speedToFixed(INFINITY), 0);
  EXPECT_NEAR(voltageFromFixed(voltageToFixed(11.9996)), 12.0, 1e-9);
  EXPECT_NEAR(voltageFromFixed(voltageToFixed(-3.2104)), -3.210, 1e-9);
  EXPECT_EQ(voltageToFixed(1e6), 32767);
}

TEST(MotorProtocol, CommandAndStatusRoundTrip) {
  using namespace motor_protocol;
  const Command c{-12.3456, true, 201};
  Command d;
  ASSERT_TRUE(decodeCommand(encodeCommand(c), d));
  EXPECT_NEAR(d.wheel_speed, c.wheel_speed, kSpeedLsb / 2);
  EXPECT_TRUE(d.enable);
  EXPECT_EQ(d.heartbeat, 201);
  EXPECT_FALSE(d.bench_current);
  // The bench current flag (bit 1) travels on its own, beside enable.
  const Command bench{0.5, false, 3, true};
  ASSERT_TRUE(decodeCommand(encodeCommand(bench), d));
  EXPECT_TRUE(d.bench_current);
  EXPECT_FALSE(d.enable);
  EXPECT_EQ(encodeCommand(bench)[4], kFlagBenchCurrent);

  Status s;
  s.encoder_count = -2147483000;
  s.measured_speed = 23.9;
  s.faults = kFaultStall | kFaultWatchdog;
  s.heartbeat_echo = 7;
  s.heartbeat = 250;
  s.voltage = -11.5;
  Status t;
  const auto bytes = encodeStatus(s);
  ASSERT_TRUE(decodeStatus(bytes.data(), t));
  EXPECT_EQ(t.encoder_count, s.encoder_count);
  EXPECT_NEAR(t.measured_speed, 23.9, kSpeedLsb / 2);
  EXPECT_EQ(t.faults, s.faults);
  EXPECT_EQ(t.heartbeat_echo, 7);
  EXPECT_EQ(t.heartbeat, 250);
  EXPECT_NEAR(t.voltage, -11.5, kVoltageLsb / 2);
}

TEST(MotorProtocol, BlocksThatFailTheirCheckAreRefused) {
  using namespace motor_protocol;
  Command d{1.0, true, 9};
  EXPECT_FALSE(decodeCommand(Block{}, d));  // never written
  EXPECT_EQ(d.heartbeat, 9);                // untouched
  const Block good = encodeCommand({5.0, true, 3});
  for (std::size_t bit = 0; bit < 64; ++bit) {
    Block bad = good;
    bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_FALSE(decodeCommand(bad, d)) << bit;
  }
  // A correct check on a speed beyond the wire's limit is refused, not clamped.
  Block over{};
  const std::int32_t fixed = static_cast<std::int32_t>(kMaxSpeed / kSpeedLsb) + 1;
  for (int i = 0; i < 4; ++i) over[i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(fixed) >> (8 * i));
  const std::uint16_t crc = crc16(over.data(), 6);
  over[6] = static_cast<std::uint8_t>(crc);
  over[7] = static_cast<std::uint8_t>(crc >> 8);
  EXPECT_FALSE(decodeCommand(over, d));
  Status t;
  std::array<std::uint8_t, 16> zeros{};
  EXPECT_FALSE(decodeStatus(zeros.data(), t));
}

TEST(MotorProtocol, HeartbeatWatchdogGoesStaleWhenTheCounterStops) {
  motor_protocol::HeartbeatWatchdog w(0.05);
  EXPECT_TRUE(w.stale(0.0));  // never seen
  w.observe(1, 1.0);
  EXPECT_FALSE(w.stale(1.04));
  w.observe(1, 1.04);  // the same value again is not a heartbeat
  EXPECT_TRUE(w.stale(1.051));
  w.observe(2, 1.06);
  EXPECT_FALSE(w.stale(1.1));
  EXPECT_NEAR(w.age(1.1), 0.04, 1e-12);
  EXPECT_THROW(motor_protocol::HeartbeatWatchdog(0.0), std::invalid_argument);
}

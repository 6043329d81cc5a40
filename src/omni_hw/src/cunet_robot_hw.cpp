#include "omni_hw/cunet_robot_hw.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omni_hw {
namespace {

std::vector<std::string> jointsOf(const CunetBusConfig& bus) {
  if (const std::string e = validate(bus); !e.empty()) throw std::invalid_argument(e);
  std::vector<std::string> names;
  for (const auto& d : bus.drivers) names.push_back(d.joint);
  return names;
}

// Any wheel faster than this between two reads is an encoder glitch, not motion: twice
// the wire's speed limit, plus a few counts of quantisation.
constexpr double kGlitchSpeedFactor = 2.0;
constexpr double kGlitchWarnFor = 1.0;  // s the warning stays up after a glitch
// s a stall stays an error after the driver reports it: the driver re-arms as soon as it is
// told zero, and the stop must stay visible on /diagnostics and on the floor for a while.
constexpr double kStallHold = 1.0;
// A driver's condition, the bits health_ is built from.
// A driver that reports the PC's heartbeat stale or a refused command is no longer following
// the PC: the other wheels must not drive on without it.
constexpr std::uint8_t kLost = 0x80, kStalled = 0x01, kPcHeartbeatStale = 0x02, kBadCommand = 0x04,
                       kGlitch = 0x08, kStopsAll = kLost | kStalled | kPcHeartbeatStale | kBadCommand;
constexpr std::uint8_t kNotYetBuilt = 0xff;

std::vector<std::uint8_t> driverAddresses(const CunetBusConfig& bus) {
  std::vector<std::uint8_t> a;
  for (const auto& d : bus.drivers) a.push_back(d.address);
  return a;
}

}  // namespace

const char* toString(CunetRobotHW::DriverLink link) {
  switch (link) {
    case CunetRobotHW::DriverLink::NeverHeard: return "never heard";
    case CunetRobotHW::DriverLink::Ok: return "ok";
    case CunetRobotHW::DriverLink::Lost: return "lost";
  }
  return "?";
}

CunetRobotHW::CunetRobotHW(const CunetBusConfig& bus, MotorParams motor, std::unique_ptr<cunet::Link> link,
                           std::shared_ptr<const cunet::Key> key, cunet::SecureSession::Options auth)
    : RobotHW(jointsOf(bus)),
      bus_(bus),
      motor_(motor),
      endpoint_(bus.pcEndpoint(), std::move(link)),
      session_(std::move(key), bus.pc_address, driverAddresses(bus), auth) {
  verified_nonces_.resize(bus.drivers.size());
  owned_.resize(bus.pcBlocks() * cunet::kBlockSize);
  for (std::size_t i = 0; i < bus.drivers.size(); ++i)
    drivers_.emplace_back(bus.heartbeat_timeout);
  heartbeat_sent_at_.assign(256, -1.0);
  for (std::size_t i = 0; i < bus.drivers.size(); ++i) names_.push_back(bus.describe(i));
  conditions_.assign(bus.drivers.size(), kNotYetBuilt);
  updateHealth(0.0);
}

void CunetRobotHW::read(double time, double period) {
  using Result = cunet::SecureSession::Result;
  if (period > 0.0) last_period_ = period;
  endpoint_.receive();
  const auto& participation = endpoint_.participation();
  const std::size_t owned_size = CunetBusConfig::driverBlocks() * cunet::kBlockSize;
  for (std::size_t i = 0; i < drivers_.size(); ++i) {
    Driver& d = drivers_[i];
    const CunetDriverConfig& c = bus_.drivers[i];
    const bool participating = participation.participating(c.address);
    // Verified where it is read: the driver's whole range in memory, tag over my nonce.
    const std::uint8_t* owned = endpoint_.memory().bytes(c.first_block);
    const cunet::Nonce mine = session_.nonce();
    const Result r = participating ? session_.verify(c.address, owned, owned_size, &mine, 1, 0) : Result::NotNew;
    motor_protocol::Status s;
    if (r == Result::Fresh) {
      d.refused = Result::Fresh;
      verified_nonces_[i] = cunet::trailerNonce(owned, owned_size);
      d.bad_check = !motor_protocol::decodeStatus(owned, s);
      if (!d.bad_check) {
        d.trusted = true;
        d.heartbeat.observe(s.heartbeat, time);
      }
    } else if (r != Result::NotNew) {
      d.refused = r;  // as if not heard: the heartbeat is not refreshed, the last trusted state stays
    }
    const bool alive = participating && d.trusted && !d.bad_check && !d.heartbeat.stale(time);

    if (!alive) {
      if (d.link == DriverLink::Ok) {
        d.link = DriverLink::Lost;
        // A new nonce: status recorded before this moment can never again pass for this driver.
        session_.renew();
      }
      d.tracking = false;  // a driver that comes back may have restarted its count
      velocity_[i] = 0.0;
      effort_[i] = 0.0;
      std::ostringstream why;
      if (participation.status(c.address) == cunet::ParticipationMonitor::Status::NeverHeard)
        why << "never heard on the bus";
      else if (!participating)
        why << "not participating (" << participation.missedCycles(c.address) << " cycles silent)";
      else if (d.bad_check)
        why << "status block fails its check";
      else if (!d.trusted)
        why << "no authentic status yet";
      else
        why << "heartbeat stale for " << d.heartbeat.age(time) << " s";
      if (participating && d.refused != Result::Fresh) why << " (status refused: " << cunet::toString(d.refused) << ")";
      d.problem = why.str();
      continue;
    }
    d.link = DriverLink::Ok;
    if (r != Result::Fresh) continue;  // nothing new: keep the last trusted state
    d.status = s;
    if (s.faults & motor_protocol::kFaultStall) d.stall_time = time;
    d.problem.clear();

    const double counts_per_rad = c.encoder_cpr * c.pulley_ratio / (2.0 * M_PI);
    if (d.tracking) {
      // Differences of the 32-bit count are exact across its wrap.
      const auto delta = static_cast<std::int32_t>(static_cast<std::uint32_t>(s.encoder_count) -
                                                   static_cast<std::uint32_t>(d.last_count));
      const double plausible = kGlitchSpeedFactor * motor_protocol::kMaxSpeed * last_period_ * counts_per_rad + 4.0;
      if (std::fabs(static_cast<double>(delta)) > plausible) {
        ++d.glitches;
        d.glitch_time = time;
      } else {
        position_[i] += c.direction * delta / counts_per_rad;
      }
    }
    d.tracking = true;
    d.last_count = s.encoder_count;
    velocity_[i] = c.direction * s.measured_speed;
    effort_[i] = c.direction * motorWheelTorque(motor_, s.voltage, s.measured_speed);
    const double sent = heartbeat_sent_at_[s.heartbeat_echo];
    if (sent >= 0.0) d.echo_cycles = static_cast<int>(static_cast<double>(cycles_) - sent);
  }
  updateHealth(time);
}

void CunetRobotHW::updateHealth(double time) {
  // Runs every read (500 Hz): the message is rebuilt only when a condition changes, or
  // while a driver is lost (its reason counts the silent cycles).
  bool changed = false, lost = false;
  stop_all_ = false;
  for (std::size_t i = 0; i < drivers_.size(); ++i) {
    const Driver& d = drivers_[i];
    std::uint8_t c = 0;
    if (d.link != DriverLink::Ok) {
      c = kLost;
      lost = true;
    } else {
      if (time - d.stall_time < kStallHold) c |= kStalled;
      if (d.status.faults & motor_protocol::kFaultWatchdog) c |= kPcHeartbeatStale;
      if (d.status.faults & motor_protocol::kFaultBadCommand) c |= kBadCommand;
      if (time - d.glitch_time < kGlitchWarnFor) c |= kGlitch;
    }
    if (c & kStopsAll) stop_all_ = true;
    if (c != conditions_[i]) changed = true;
    conditions_[i] = c;
  }
  if (stop_all_) hold_zero_ = true;
  if (!lost && !changed) return;

  std::string errors, warnings;
  auto add = [](std::string& list, const std::string& item) { list += (list.empty() ? "" : "; ") + item; };
  for (std::size_t i = 0; i < drivers_.size(); ++i) {
    const std::string& who = names_[i];
    const std::uint8_t c = conditions_[i];
    if (c & kLost) add(errors, who + " " + toString(drivers_[i].link) + ": " + drivers_[i].problem);
    if (c & kStalled) add(errors, who + " motor stalled (driver output off; an error for 1 s after the report)");
    if (c & kPcHeartbeatStale) add(errors, who + " reports fault 0x02: PC heartbeat stale (every wheel stopped)");
    if (c & kBadCommand) add(errors, who + " reports fault 0x04: bad command refused (every wheel stopped)");
    if (c & kGlitch) add(warnings, who + " encoder glitch ignored");
  }
  HardwareHealth h;
  if (!errors.empty()) {
    h.level = HardwareHealth::Level::Error;
    h.message = errors;
  } else if (!warnings.empty()) {
    h.level = HardwareHealth::Level::Warn;
    h.message = warnings;
  } else {
    h.message = "all " + std::to_string(drivers_.size()) + " drivers on CUnet ok";
  }
  health_ = std::move(h);
}

DiagnosticValues CunetRobotHW::diagnosticValues() const {
  DiagnosticValues v;
  for (std::size_t i = 0; i < drivers_.size(); ++i) {
    const Driver& d = drivers_[i];
    const std::string& p = names_[i];
    v.emplace_back(p + " link", toString(d.link));
    v.emplace_back(p + " faults", std::to_string(d.status.faults));
    v.emplace_back(p + " encoder glitches", std::to_string(d.glitches));
    v.emplace_back(p + " echo latency (cycles)", std::to_string(d.echo_cycles));
    v.emplace_back(p + " times lost", std::to_string(endpoint_.participation().losses(bus_.drivers[i].address)));
    for (auto r : {cunet::SecureSession::Result::BadTag, cunet::SecureSession::Result::Replayed,
                   cunet::SecureSession::Result::OldNonce})
      v.emplace_back(p + " status refused: " + cunet::toString(r), std::to_string(statusCount(i, r)));
  }
  v.emplace_back("PC nonce renewals", std::to_string(session_.renewals()));
  v.emplace_back("frames accepted", std::to_string(endpoint_.count(cunet::Verdict::Accepted)));
  for (std::size_t k = 1; k < static_cast<std::size_t>(cunet::Verdict::kCount); ++k) {
    const auto verdict = static_cast<cunet::Verdict>(k);
    v.emplace_back(std::string("frames rejected: ") + cunet::toString(verdict), std::to_string(endpoint_.count(verdict)));
  }
  v.emplace_back("datagrams refused by the link", std::to_string(endpoint_.link().refused()));
  v.emplace_back("transport", endpoint_.link().describe());
  return v;
}

void CunetRobotHW::write(double, double) {
  bool all_zero = true;
  for (std::size_t i = 0; i < drivers_.size(); ++i)
    if (!std::isfinite(command_[i]) || command_[i] != 0.0) all_zero = false;
  if (!stop_all_ && all_zero) hold_zero_ = false;  // the stop has been acknowledged
  const bool zero = stop_all_ || hold_zero_;

  for (std::size_t i = 0; i < drivers_.size(); ++i) {
    motor_protocol::Command c;
    const double joint = std::isfinite(command_[i]) ? command_[i] : 0.0;
    c.wheel_speed = zero || !drive_enabled_[i] ? 0.0 : bus_.drivers[i].direction * joint;
    c.enable = drive_enabled_[i];  // enabled at zero: the drivers hold the wheels actively
    c.bench_current = bench_current_;
    c.heartbeat = heartbeat_;
    const cunet::Block b = motor_protocol::encodeCommand(c);
    std::copy(b.begin(), b.end(), owned_.begin() + static_cast<long>(i * cunet::kBlockSize));
  }
  // One write of the whole range: the commands and their trailer are one update.
  session_.seal(owned_.data(), owned_.size(), verified_nonces_.data(), verified_nonces_.size());
  endpoint_.write(bus_.pc_address, bus_.pc_first_block, owned_.data(), bus_.pcBlocks());
  heartbeat_sent_at_[heartbeat_] = static_cast<double>(cycles_);
  endpoint_.sendAll();
  ++heartbeat_;
  ++cycles_;
}

}  // namespace omni_hw

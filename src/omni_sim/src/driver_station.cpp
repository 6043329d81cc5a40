#include "omni_sim/driver_station.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni_description/validation.hpp"

using omni_description::checkRange;
using omni_description::firstError;

namespace omni_sim {

std::string validate(const DriverStationParams& p) {
  if (p.substeps < 1 || p.substeps > 100)
    return "driver_sim/substeps is " + std::to_string(p.substeps) + "; allowed: 1..100";
  return firstError({checkRange("driver_sim/load_inertia", p.load_inertia, 0.0, 1.0, false),
                     checkRange("driver_sim/stall_time", p.stall_time, 0.0, 60.0),
                     checkRange("driver_sim/stall_speed", p.stall_speed, 0.0, 100.0)});
}

DriverStation::DriverStation(MotorParams motor, DriverParams driver, DriverStationParams params,
                             double watchdog_timeout, cunet::SecureSession session)
    : driver_(motor, driver), params_(params), pc_watchdog_(watchdog_timeout), session_(std::move(session)) {
  if (const std::string e = validate(params); !e.empty()) throw std::invalid_argument(e);
  inertia_ = params.load_inertia + reflectedInertia(motor);
  if (!(inertia_ > 0.0)) throw std::invalid_argument("driver_sim: the wheel has no inertia");
}

motor_protocol::Status DriverStation::step(double now, double dt, const CommandInput& input) {
  using namespace motor_protocol;
  faults_ = 0;
  Command fresh;
  if (input.kind == CommandInput::Kind::Refused ||
      (input.kind == CommandInput::Kind::Fresh && !decodeCommand(input.block, fresh))) {
    // Ignored: the last valid command holds until the watchdog. Each frame is checked once,
    // so the fault is held long enough for the PC, reading at its own rate, to see it.
    bad_command_until_ = now + kBadCommandHold;
  } else if (input.kind == CommandInput::Kind::Fresh) {
    command_ = fresh;
    pc_watchdog_.observe(fresh.heartbeat, now);
  }
  if (now < bad_command_until_) faults_ |= kFaultBadCommand;
  const bool tripped = pc_watchdog_.stale(now);
  if (tripped) faults_ |= kFaultWatchdog;
  // The PC is lost: a new nonce, so that nothing the PC (or anyone) sent before counts again.
  if (tripped && !tripped_) session_.renew();
  tripped_ = tripped;

  // Stall protection: turned off after being held still while commanded to turn; re-armed
  // once the PC commands zero (it does so as soon as it sees the fault).
  const bool wants_motion = command_.enable && std::fabs(command_.wheel_speed) > params_.stall_speed;
  if (stall_latched_ && (!command_.enable || std::fabs(command_.wheel_speed) < 1e-3)) stall_latched_ = false;
  if (!tripped && wants_motion && std::fabs(speed_) < params_.stall_speed)
    held_for_ += dt;
  else
    held_for_ = 0.0;
  if (held_for_ >= params_.stall_time) stall_latched_ = true;
  if (stall_latched_) faults_ |= kFaultStall;

  // The watchdog brakes actively to zero; disable and stall protection cut the output.
  driver_.setEnabled(command_.enable && !stall_latched_);
  driver_.setBenchCurrent(command_.bench_current);
  driver_.setTarget(tripped ? 0.0 : command_.wheel_speed);

  const double h = dt / params_.substeps;
  for (int k = 0; k < params_.substeps; ++k) {
    const double voltage = driver_.update(h, angle_);
    if (driver_.stalled()) {
      speed_ = 0.0;
      continue;
    }
    const double torque = driver_.wheelTorque(voltage, speed_);
    speed_ += h * torque / inertia_;
    angle_ += h * speed_;
  }

  Status s;
  // The wire carries 32 bits of the count; the PC unwraps differences.
  s.encoder_count = static_cast<std::int32_t>(static_cast<std::uint32_t>(driver_.encoderCount()));
  s.measured_speed = driver_.measuredSpeed();
  s.faults = faults_;
  s.heartbeat_echo = command_.heartbeat;
  s.heartbeat = ++heartbeat_;
  s.voltage = driver_.voltage();
  return s;
}

void DriverStation::exchangeUnit(DriverStation& other) {
  std::swap(driver_, other.driver_);
  std::swap(inertia_, other.inertia_);
  std::swap(speed_, other.speed_);
  std::swap(angle_, other.angle_);
}

DriverSimulator::DriverSimulator(const CunetBusConfig& bus, MotorParams motor, DriverParams driver,
                                 DriverStationParams params, std::unique_ptr<cunet::Link> link,
                                 std::shared_ptr<const cunet::Key> key, std::uint32_t seed,
                                 cunet::SecureSession::Options auth)
    : bus_(bus),
      faulty_(new cunet::FaultyLink(std::move(link), seed)),
      endpoint_(bus.driverEndpoint(), std::unique_ptr<cunet::Link>(faulty_)),
      wiring_(bus.drivers.size()) {
  if (const std::string e = validate(bus); !e.empty()) throw std::invalid_argument(e);
  for (std::size_t i = 0; i < bus.drivers.size(); ++i)
    stations_.emplace_back(motor, driver, params, bus.heartbeat_timeout,
                           cunet::SecureSession(key, bus.drivers[i].address, {bus.pc_address}, auth));
  dropped_.assign(bus.drivers.size(), false);
  deaf_.assign(bus.drivers.size(), false);
  nonces_.resize(bus.drivers.size());
  pc_nonce_.resize(bus.drivers.size());
  checked_pc_.resize(bus.drivers.size());
  owned_.resize(CunetBusConfig::driverBlocks() * cunet::kBlockSize);
}

void DriverSimulator::swapUnits(std::size_t i, std::size_t j) {
  for (const auto& [a, b] : wiring_.swap(i, j)) stations_.at(a).exchangeUnit(stations_.at(b));
}

std::size_t DriverSimulator::indexOf(std::uint8_t address) const {
  for (std::size_t i = 0; i < bus_.drivers.size(); ++i)
    if (bus_.drivers[i].address == address) return i;
  throw std::out_of_range("station " + std::to_string(address) + " is not a driver of this bus");
}

void DriverSimulator::cycle(double now, double dt) {
  using Result = cunet::SecureSession::Result;
  endpoint_.receive();
  const cunet::GlobalMemory& memory = endpoint_.memory();
  const std::uint8_t* pc = memory.bytes(bus_.pc_first_block);
  const std::size_t pc_size = bus_.pcBlocks() * cunet::kBlockSize;
  for (std::size_t i = 0; i < stations_.size(); ++i) {
    // The PC's tag covers every driver's nonce: this driver's own, the others' as in memory.
    for (std::size_t j = 0; j < stations_.size(); ++j)
      std::copy_n(memory.bytes(bus_.driverNonceBlock(j)), cunet::kNonceSize, nonces_[j].begin());
    CommandInput input;
    std::vector<std::uint8_t>& checked = checked_pc_[i];
    if (deaf_[i] || (checked.size() == pc_size && std::equal(pc, pc + pc_size, checked.begin()))) {
      input.kind = CommandInput::Kind::NotNew;
    } else {
      checked.assign(pc, pc + pc_size);
      std::copy_n(memory.bytes(bus_.pcNonceBlock()), cunet::kNonceSize, pc_nonce_[i].begin());
      switch (stations_[i].session().verify(bus_.pc_address, pc, pc_size, nonces_.data(), nonces_.size(), i)) {
        case Result::Fresh:
          input.kind = CommandInput::Kind::Fresh;
          input.block = memory.block(bus_.commandBlock(i));
          break;
        case Result::NotNew: input.kind = CommandInput::Kind::NotNew; break;
        case Result::BadTag: input.kind = CommandInput::Kind::Refused; break;
        default: input.kind = CommandInput::Kind::Ignored; break;
      }
    }
    const auto status = stations_[i].step(now, dt, input);
    const auto bytes = motor_protocol::encodeStatus(status);
    std::copy(bytes.begin(), bytes.end(), owned_.begin());
    stations_[i].session().seal(owned_.data(), owned_.size(), &pc_nonce_[i], 1);
    const auto& d = bus_.drivers[i];
    endpoint_.write(d.address, d.first_block, owned_.data(), CunetBusConfig::driverBlocks());
    if (!dropped_[i]) endpoint_.send(d.address);
  }
  endpoint_.nextCycle();
}

}  // namespace omni_sim

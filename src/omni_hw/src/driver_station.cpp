#include "omni_hw/driver_station.hpp"

#include <cmath>
#include <stdexcept>

#include "omni_hw/validation.hpp"

namespace omni_hw {

std::string validate(const DriverStationParams& p) {
  if (p.substeps < 1 || p.substeps > 100)
    return "driver_sim/substeps is " + std::to_string(p.substeps) + "; allowed: 1..100";
  return firstError({checkRange("driver_sim/load_inertia", p.load_inertia, 0.0, 1.0, false),
                     checkRange("driver_sim/stall_time", p.stall_time, 0.0, 60.0),
                     checkRange("driver_sim/stall_speed", p.stall_speed, 0.0, 100.0)});
}

DriverStation::DriverStation(MotorParams motor, DriverParams driver, DriverStationParams params,
                             double watchdog_timeout)
    : driver_(motor, driver), params_(params), pc_watchdog_(watchdog_timeout) {
  if (const std::string e = validate(params); !e.empty()) throw std::invalid_argument(e);
  inertia_ = params.load_inertia + reflectedInertia(motor);
  if (!(inertia_ > 0.0)) throw std::invalid_argument("driver_sim: the wheel has no inertia");
}

motor_protocol::Status DriverStation::step(double now, double dt, const cunet::Block& block) {
  using namespace motor_protocol;
  faults_ = 0;
  Command fresh;
  if (decodeCommand(block, fresh)) {
    command_ = fresh;
    pc_watchdog_.observe(fresh.heartbeat, now);
  } else {
    faults_ |= kFaultBadCommand;  // ignored: the last valid command holds until the watchdog
  }
  const bool tripped = pc_watchdog_.stale(now);
  if (tripped) faults_ |= kFaultWatchdog;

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
  driver_.setTarget(tripped ? 0.0 : command_.wheel_speed);

  const double h = dt / params_.substeps;
  for (int k = 0; k < params_.substeps; ++k) {
    const double voltage = driver_.update(h, angle_);
    if (driver_.stalled()) {
      speed_ = 0.0;
      continue;
    }
    const double torque = motorWheelTorque(driver_.motor(), voltage, speed_);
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

DriverSimulator::DriverSimulator(const CunetBusConfig& bus, MotorParams motor, DriverParams driver,
                                 DriverStationParams params, std::unique_ptr<cunet::Link> link, std::uint32_t seed)
    : bus_(bus),
      faulty_(new cunet::FaultyLink(std::move(link), seed)),
      endpoint_(bus.driverEndpoint(), std::unique_ptr<cunet::Link>(faulty_)) {
  if (const std::string e = validate(bus); !e.empty()) throw std::invalid_argument(e);
  for (std::size_t i = 0; i < bus.drivers.size(); ++i)
    stations_.emplace_back(motor, driver, params, bus.heartbeat_timeout);
  dropped_.assign(bus.drivers.size(), false);
}

std::size_t DriverSimulator::indexOf(std::uint8_t address) const {
  for (std::size_t i = 0; i < bus_.drivers.size(); ++i)
    if (bus_.drivers[i].address == address) return i;
  throw std::out_of_range("station " + std::to_string(address) + " is not a driver of this bus");
}

void DriverSimulator::cycle(double now, double dt) {
  endpoint_.receive();
  for (std::size_t i = 0; i < stations_.size(); ++i) {
    const auto status = stations_[i].step(now, dt, endpoint_.memory().block(bus_.commandBlock(i)));
    const auto bytes = motor_protocol::encodeStatus(status);
    const auto& d = bus_.drivers[i];
    endpoint_.write(d.address, d.first_block, bytes.data(), motor_protocol::kStatusBlocks);
    if (!dropped_[i]) endpoint_.send(d.address);
  }
  endpoint_.nextCycle();
}

}  // namespace omni_hw

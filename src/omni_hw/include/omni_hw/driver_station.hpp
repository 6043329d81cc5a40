// Simulated motor-driver stations (ROS-free): each runs the same MotorDriver as the Bullet
// fake hardware, on a wheel with a lumped load, behind the CUnet protocol, with the
// driver-side watchdog and stall protection and the faults a test wants to inject.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omni_hw/cunet_bus.hpp"
#include "omni_hw/cunet_endpoint.hpp"
#include "omni_hw/motor_model.hpp"
#include "omni_hw/motor_protocol.hpp"

namespace omni_hw {

struct DriverStationParams {
  // Wheel plus a quarter of the robot's mass at the rim (4 kg, r = 0.05 m), kg·m² at the wheel.
  double load_inertia = 2.8e-3;
  double stall_time = 0.3;   // s commanded to turn while held still before the output goes off
  double stall_speed = 0.5;  // rad/s: below this the wheel counts as held
  int substeps = 4;          // plant integration steps per driver cycle
};

std::string validate(const DriverStationParams& p);

// One driver: decodes its command block, keeps the PC watchdog, runs the motor.
class DriverStation {
 public:
  DriverStation(MotorParams motor, DriverParams driver, DriverStationParams params, double watchdog_timeout);

  // One driver cycle ending at `now`, `dt` long, with the PC's command block as last seen.
  motor_protocol::Status step(double now, double dt, const cunet::Block& command);

  MotorDriver& driver() { return driver_; }
  const MotorDriver& driver() const { return driver_; }
  double wheelSpeed() const { return speed_; }
  double wheelAngle() const { return angle_; }
  std::uint8_t faults() const { return faults_; }

 private:
  MotorDriver driver_;
  DriverStationParams params_;
  motor_protocol::HeartbeatWatchdog pc_watchdog_;
  motor_protocol::Command command_;  // the last valid one
  double inertia_;
  double speed_ = 0.0, angle_ = 0.0;
  double held_for_ = 0.0;
  bool stall_latched_ = false;
  std::uint8_t faults_ = 0;
  std::uint8_t heartbeat_ = 0;
};

// The four driver stations on one endpoint, as the driver_sim node runs them.
class DriverSimulator {
 public:
  DriverSimulator(const CunetBusConfig& bus, MotorParams motor, DriverParams driver, DriverStationParams params,
                  std::unique_ptr<cunet::Link> link, std::uint32_t seed = 1);

  // One cycle: receive the PC's commands, step every driver, send the statuses.
  void cycle(double now, double dt);

  std::size_t size() const { return stations_.size(); }
  DriverStation& station(std::size_t i) { return stations_.at(i); }
  // Throws std::out_of_range for an address that is not a driver.
  std::size_t indexOf(std::uint8_t address) const;
  // A dropped station stops sending, as if unplugged; its motor keeps its own watchdog.
  void setDropped(std::size_t i, bool dropped) { dropped_.at(i) = dropped; }
  bool dropped(std::size_t i) const { return dropped_.at(i); }
  cunet::FaultyLink& faults() { return *faulty_; }
  const cunet::Endpoint& endpoint() const { return endpoint_; }

 private:
  CunetBusConfig bus_;
  cunet::FaultyLink* faulty_;  // owned by endpoint_
  cunet::Endpoint endpoint_;
  std::vector<DriverStation> stations_;
  std::vector<bool> dropped_;
};

}  // namespace omni_hw

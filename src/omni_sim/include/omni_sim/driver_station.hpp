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
#include "omni_hw/faulty_link.hpp"
#include "omni_sim/motor_driver.hpp"
#include "omni_sim/station_wiring.hpp"
#include "omni_hw/motor_protocol.hpp"
#include "omni_hw/secure_session.hpp"

namespace omni_sim {

// The bus and its protocol are the real hardware's (omni_hw).
namespace cunet = omni_hw::cunet;
namespace motor_protocol = omni_hw::motor_protocol;
using omni_hw::CunetBusConfig;

struct DriverStationParams {
  // Wheel plus a quarter of the robot's mass at the rim (4 kg, r = 0.05 m), kg·m² at the wheel.
  double load_inertia = 2.8e-3;
  double stall_time = 0.3;   // s commanded to turn while held still before the output goes off
  double stall_speed = 0.5;  // rad/s: below this the wheel counts as held
  int substeps = 4;          // plant integration steps per driver cycle
};

std::string validate(const DriverStationParams& p);

// What a driver made of the PC's blocks in memory this cycle.
struct CommandInput {
  enum class Kind {
    Fresh,    // authentic and new: `block` is this driver's command block
    NotNew,   // nothing new (the same update again, or nothing heard)
    Refused,  // failed its tag: a bad command (fault 0x04), ignored
    Ignored,  // authentic but replayed, or made before the PC saw this driver's nonce: ignored
  };
  Kind kind = Kind::NotNew;
  cunet::Block block{};
};

// One driver: decodes its command block, keeps the PC watchdog, runs the motor. Its
// session (its nonce and what it tracks of the PC) is renewed whenever the watchdog trips.
class DriverStation {
 public:
  DriverStation(MotorParams motor, DriverParams driver, DriverStationParams params, double watchdog_timeout,
                cunet::SecureSession session);

  // One driver cycle ending at `now`, `dt` long, with what the PC's blocks came to.
  motor_protocol::Status step(double now, double dt, const CommandInput& input);

  MotorDriver& driver() { return driver_; }
  const MotorDriver& driver() const { return driver_; }
  double wheelSpeed() const { return speed_; }
  double wheelAngle() const { return angle_; }
  std::uint8_t faults() const { return faults_; }
  // The last command the driver accepted (zero speed before the first); it holds across a
  // tripped watchdog, so after the PC went silent it tells whether the PC stopped it first.
  const motor_protocol::Command& lastCommand() const { return command_; }
  bool pcHeartbeatStale() const { return tripped_; }
  cunet::SecureSession& session() { return session_; }
  const cunet::SecureSession& session() const { return session_; }
  // Exchanges the motor-and-encoder units (and their wheels) of two stations, as when their
  // cables are swapped: each keeps its bus address, session and watchdog.
  void exchangeUnit(DriverStation& other);

 private:
  MotorDriver driver_;
  DriverStationParams params_;
  motor_protocol::HeartbeatWatchdog pc_watchdog_;
  cunet::SecureSession session_;
  bool tripped_ = true;              // the watchdog starts stale: no renewal for that
  // A refused command is reported (0x04) for this long: five PC cycles at 500 Hz.
  static constexpr double kBadCommandHold = 0.01;
  double bad_command_until_ = -1.0;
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
                  std::unique_ptr<cunet::Link> link, std::shared_ptr<const cunet::Key> key, std::uint32_t seed = 1,
                  cunet::SecureSession::Options auth = {});

  // One cycle: receive the PC's blocks, verify them for each driver, step every driver,
  // seal and send the statuses.
  void cycle(double now, double dt);

  std::size_t size() const { return stations_.size(); }
  DriverStation& station(std::size_t i) { return stations_.at(i); }
  // Throws std::out_of_range for an address that is not a driver.
  std::size_t indexOf(std::uint8_t address) const;
  // A dropped station stops sending, as if unplugged; its motor keeps its own watchdog.
  void setDropped(std::size_t i, bool dropped) { dropped_.at(i) = dropped; }
  bool dropped(std::size_t i) const { return dropped_.at(i); }
  // A deaf station no longer takes in the PC's blocks: it keeps its last command until its
  // watchdog trips (fault 0x02, a new nonce), and it still sends.
  void setDeaf(std::size_t i, bool deaf) { deaf_.at(i) = deaf; }
  bool deaf(std::size_t i) const { return deaf_.at(i); }
  // How driver i judged the PC's blocks, per result.
  std::uint64_t commandCount(std::size_t i, cunet::SecureSession::Result r) const {
    return stations_.at(i).session().count(bus_.pc_address, r);
  }
  // Station i's and station j's units exchanged (i == j: station i back on its own unit).
  void swapUnits(std::size_t i, std::size_t j);
  // Which unit (the wheel at which joint index) station i drives.
  const StationWiring& wiring() const { return wiring_; }
  // The station that drives the unit of joint index `unit`: where that wheel's faults go.
  DriverStation& stationOfUnit(std::size_t unit) { return stations_.at(wiring_.stationOf(unit)); }
  cunet::FaultyLink& faults() { return *faulty_; }
  const cunet::Endpoint& endpoint() const { return endpoint_; }

 private:
  CunetBusConfig bus_;
  cunet::FaultyLink* faulty_;  // owned by endpoint_
  cunet::Endpoint endpoint_;
  std::vector<DriverStation> stations_;
  StationWiring wiring_;
  std::vector<bool> dropped_, deaf_;
  std::vector<cunet::Nonce> nonces_;       // scratch: the drivers' nonces as seen in memory
  std::vector<cunet::Nonce> pc_nonce_;     // the PC's nonce as each driver last took it in
  std::vector<std::uint8_t> owned_;        // scratch: one driver's owned range
  // The PC's blocks as each driver last checked them: the memory holds the PC's latest frame
  // until the next arrives, and a driver checks each frame once (a silent PC is not a forger).
  std::vector<std::vector<std::uint8_t>> checked_pc_;
};

}  // namespace omni_sim

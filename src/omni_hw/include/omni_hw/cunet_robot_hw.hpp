// The real robot's hardware interface (ROS-free): the PC's station on CUnet, speaking the
// motor-driver protocol (motor_protocol.hpp) to one driver per wheel. Same RobotHW shape
// as the fakes, so the control loop cannot tell them apart.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omni_hw/cunet_bus.hpp"
#include "omni_hw/cunet_endpoint.hpp"
#include "omni_hw/motor_model.hpp"
#include "omni_hw/motor_protocol.hpp"
#include "omni_hw/robot_hw.hpp"
#include "omni_hw/secure_session.hpp"

namespace omni_hw {

class CunetRobotHW : public RobotHW {
 public:
  enum class DriverLink { NeverHeard, Ok, Lost };

  // The joints are the drivers' joints, in the config's order. `motor` turns the reported
  // bridge voltage and speed into the effort (wheel torque) of /joint_states. `key` is the
  // bus key; `auth` the session's limits (tests shrink them). Throws std::invalid_argument
  // naming a bad value.
  CunetRobotHW(const CunetBusConfig& bus, MotorParams motor, std::unique_ptr<cunet::Link> link,
               std::shared_ptr<const cunet::Key> key, cunet::SecureSession::Options auth = {});

  // Receives the drivers' statuses, verifies each in memory (tag and counter: a refused
  // one is as if not heard), and updates positions, speeds, efforts and each link's health.
  void read(double time, double period) override;
  // Sends the commands, sealed. While any driver is lost, stalled, or reports the PC's
  // heartbeat stale or a bad command, every wheel is commanded to zero, and after that the
  // wheels stay at zero until the commands have been zero once.
  void write(double time, double period) override;
  HardwareHealth health() const override { return health_; }
  DiagnosticValues diagnosticValues() const override;

  DriverLink link(std::size_t i) const { return drivers_.at(i).link; }
  std::uint8_t faults(std::size_t i) const { return drivers_.at(i).status.faults; }
  std::uint64_t encoderGlitches(std::size_t i) const { return drivers_.at(i).glitches; }
  // Cycles from sending a heartbeat to seeing it echoed, last measured (-1: none yet).
  int echoLatencyCycles(std::size_t i) const { return drivers_.at(i).echo_cycles; }
  const cunet::Endpoint& endpoint() const { return endpoint_; }
  const cunet::SecureSession& session() const { return session_; }
  // How driver i's status updates were judged, per result.
  std::uint64_t statusCount(std::size_t i, cunet::SecureSession::Result r) const {
    return session_.count(bus_.drivers.at(i).address, r);
  }
  bool holdingZero() const { return hold_zero_; }

 private:
  struct Driver {
    explicit Driver(double heartbeat_timeout) : heartbeat(heartbeat_timeout) {}
    DriverLink link = DriverLink::NeverHeard;
    motor_protocol::HeartbeatWatchdog heartbeat;
    motor_protocol::Status status;
    bool tracking = false;  // encoder reference taken since (re)joining
    std::int32_t last_count = 0;
    std::uint64_t glitches = 0;
    double glitch_time = -1e9;
    double stall_time = -1e9;  // last report of a stall
    int echo_cycles = -1;
    bool trusted = false;     // a fresh, authentic status with a good check has been taken in
    bool bad_check = false;   // the last fresh one failed its check
    cunet::SecureSession::Result refused = cunet::SecureSession::Result::Fresh;  // the last refusal
    std::string problem;
  };
  void updateHealth(double time);

  CunetBusConfig bus_;
  MotorParams motor_;
  cunet::Endpoint endpoint_;
  cunet::SecureSession session_;
  std::vector<cunet::Nonce> verified_nonces_;  // each driver's nonce as last verified (zeros: never)
  std::vector<std::uint8_t> owned_;            // scratch: the PC's owned range
  std::vector<Driver> drivers_;
  std::uint8_t heartbeat_ = 0;
  std::vector<double> heartbeat_sent_at_;  // cycle index each heartbeat value was sent in
  std::uint64_t cycles_ = 0;
  double last_period_ = 0.002;
  bool stop_all_ = true;   // some driver is not fit to drive
  bool hold_zero_ = true;  // wait for a zero command before moving again
  HardwareHealth health_;
  std::vector<std::string> names_;           // "station 3 (wheel_1_joint)", made once
  std::vector<std::uint8_t> conditions_;     // each driver's condition bits health_ was built from
};

const char* toString(CunetRobotHW::DriverLink link);

}  // namespace omni_hw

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

namespace omni_hw {

class CunetRobotHW : public RobotHW {
 public:
  enum class DriverLink { NeverHeard, Ok, Lost };

  // The joints are the drivers' joints, in the config's order. `motor` turns the reported
  // bridge voltage and speed into the effort (wheel torque) of /joint_states. Throws
  // std::invalid_argument naming a bad value.
  CunetRobotHW(const CunetBusConfig& bus, MotorParams motor, std::unique_ptr<cunet::Link> link);

  // Receives the drivers' statuses: positions, speeds, efforts, and each link's health.
  void read(double time, double period) override;
  // Sends the commands. While any driver is lost or faulted every wheel is commanded to
  // zero, and after that the wheels stay at zero until the commands have been zero once.
  void write(double time, double period) override;
  HardwareHealth health() const override { return health_; }
  DiagnosticValues diagnosticValues() const override;

  DriverLink link(std::size_t i) const { return drivers_.at(i).link; }
  std::uint8_t faults(std::size_t i) const { return drivers_.at(i).status.faults; }
  std::uint64_t encoderGlitches(std::size_t i) const { return drivers_.at(i).glitches; }
  // Cycles from sending a heartbeat to seeing it echoed, last measured (-1: none yet).
  int echoLatencyCycles(std::size_t i) const { return drivers_.at(i).echo_cycles; }
  const cunet::Endpoint& endpoint() const { return endpoint_; }
  bool holdingZero() const { return hold_zero_; }

 private:
  struct Driver {
    DriverLink link = DriverLink::NeverHeard;
    motor_protocol::HeartbeatWatchdog heartbeat;
    motor_protocol::Status status;
    bool tracking = false;  // encoder reference taken since (re)joining
    std::int32_t last_count = 0;
    std::uint64_t glitches = 0;
    double glitch_time = -1e9;
    double stall_time = -1e9;  // last report of a stall
    int echo_cycles = -1;
    std::string problem;
  };
  void updateHealth(double time);

  CunetBusConfig bus_;
  MotorParams motor_;
  cunet::Endpoint endpoint_;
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

// The motor driver's digital PI velocity loop on the geared DC motor (ROS-free). The Bullet
// world and the simulated CUnet driver stations run this same component with the same
// parameters, so simulated wheels lag and saturate the way real ones do.
#pragma once

#include <cstdint>
#include <string>

#include "omni_hw/motor_model.hpp"

namespace omni_sim {

using omni_hw::MotorParams;

struct DriverParams {
  double rate = 1000.0;            // Hz, the microcontroller's loop
  double kp = 2.0;                 // V per rad/s of wheel-speed error
  double ki = 40.0;                // V per rad of integrated wheel-speed error
  double encoder_cpr = 4096.0;     // counts per motor-output revolution (1024 lines, ×4)
  double speed_filter = 0.005;     // s, first-order filter on the counted speed
};

// Empty when valid; otherwise names the parameter, the value and what is allowed.
std::string validate(const DriverParams& p);

// One motor driver: counts the encoder, filters the speed and runs the PI loop at its own
// rate. Faults are injectable for the CUnet driver simulator.
class MotorDriver {
 public:
  MotorDriver(MotorParams motor, DriverParams driver);

  // A non-finite target is refused and becomes zero.
  void setTarget(double wheel_speed);
  void setEnabled(bool enabled);
  // Advances by dt with the wheel's true angle (rad); returns the bridge voltage.
  double update(double dt, double wheel_angle);

  double target() const { return target_; }
  double measuredSpeed() const { return measured_speed_; }   // rad/s at the wheel
  std::int64_t encoderCount() const { return count_; }        // motor-shaft counts
  double voltage() const { return voltage_; }
  bool enabled() const { return enabled_; }
  double countsPerWheelRadian() const;
  const MotorParams& motor() const { return motor_; }

  // Fault injection. A stalled motor is blocked mechanically: whoever integrates the wheel
  // (physics or the driver simulator) holds it still. A glitch adds counts once.
  void setStalled(bool stalled) { stalled_ = stalled; }
  bool stalled() const { return stalled_; }
  void injectEncoderGlitch(std::int64_t counts) { glitch_ += counts; }

 private:
  MotorParams motor_;
  DriverParams driver_;
  double period_;
  double since_tick_ = 0.0;
  double target_ = 0.0;
  bool enabled_ = true;
  bool stalled_ = false;
  bool initialised_ = false;
  std::int64_t count_ = 0;
  std::int64_t last_tick_count_ = 0;
  std::int64_t glitch_ = 0;
  double angle_offset_ = 0.0;
  double measured_speed_ = 0.0;
  double integral_ = 0.0;
  double voltage_ = 0.0;
};

}  // namespace omni_sim

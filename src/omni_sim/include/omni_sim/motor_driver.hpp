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
  double bench_current_limit = 0.3;  // A, the current limit while a lifted wheel is tested alone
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
  // The bench current limit (DriverParams::bench_current_limit) instead of the motor's.
  void setBenchCurrent(bool on) { bench_current_ = on; }
  bool benchCurrent() const { return bench_current_; }
  // Advances by dt with the wheel's true angle (rad); returns the bridge voltage.
  double update(double dt, double wheel_angle);

  double target() const { return target_; }
  double measuredSpeed() const { return measured_speed_; }   // rad/s at the wheel
  std::int64_t encoderCount() const { return count_; }        // motor-shaft counts
  double voltage() const { return voltage_; }
  bool enabled() const { return enabled_; }
  double countsPerWheelRadian() const;
  const MotorParams& motor() const { return motor_; }

  // Wheel-side torque of this motor for a bridge voltage at a wheel speed (rad/s, joint
  // convention): a mirrored unit pushes the wheel the other way and is turned the other way.
  double wheelTorque(double voltage, double wheel_speed) const;
  // What the encoder says of the wheel, in wheel radians as configured (counts over the
  // configured counts per radian, without whole-count rounding): the true angle and speed
  // unless a fault reverses or rescales them. What a hardware interface reports.
  double sensedAngle(double wheel_angle) const { return sensed_base_ + encoderFactor() * (wheel_angle - sensed_ref_); }
  double sensedSpeed(double wheel_speed) const { return encoderFactor() * wheel_speed; }

  // Fault injection. A stalled motor is blocked mechanically: whoever integrates the wheel
  // (physics or the driver simulator) holds it still. A glitch adds counts once.
  void setStalled(bool stalled) { stalled_ = stalled; }
  bool stalled() const { return stalled_; }
  void injectEncoderGlitch(std::int64_t counts) { glitch_ += counts; }
  // The encoder alone counts backwards (its channels swapped): the driver's own speed loop
  // becomes positive feedback and the wheel runs away.
  void setEncoderReversed(bool reversed);
  bool encoderReversed() const { return encoder_reversed_; }
  // Motor and encoder mounted mirrored together: healthy to the driver, backwards for the robot.
  void setMirrored(bool mirrored);
  bool mirrored() const { return mirrored_; }
  // True counts per turn over the configured ones (> 0): the driver regulates and reports a
  // speed this much too high, which shows as a wheel-radius error. Throws on a bad value.
  void setCprScale(double scale);
  double cprScale() const { return cpr_scale_; }

 private:
  MotorParams motor_;
  MotorParams bench_motor_;  // the same motor under the bench current limit
  DriverParams driver_;
  bool bench_current_ = false;
  double period_;
  double since_tick_ = 0.0;
  double target_ = 0.0;
  bool enabled_ = true;
  bool stalled_ = false;
  bool initialised_ = false;
  std::int64_t count_ = 0;
  std::int64_t last_tick_count_ = 0;
  std::int64_t glitch_ = 0;
  double angle_offset_ = 0.0;  // sensed angle at the first update: count zero
  // Sensed angle = sensed_base_ + encoderFactor() * (true angle - sensed_ref_); rebased on a
  // fault change so that the count stays continuous (faults are wired, not sudden jumps).
  double encoderFactor() const;
  void rebaseEncoder();
  double sensed_base_ = 0.0, sensed_ref_ = 0.0;
  double last_angle_ = 0.0;
  bool encoder_reversed_ = false, mirrored_ = false;
  double cpr_scale_ = 1.0;
  double measured_speed_ = 0.0;
  double integral_ = 0.0;
  double voltage_ = 0.0;
};

}  // namespace omni_sim

// Geared DC motor behind the 1:5 toothed-belt pulley, and its motor driver's digital PI
// velocity loop (ROS-free). The Bullet fake hardware and the CUnet driver simulator use
// this same component with the same parameters, so simulated wheels lag and saturate
// the way real ones do.
#pragma once

#include <cstdint>
#include <string>

namespace omni_hw {

struct MotorParams {
  // Geared motor, at its output shaft (the small pulley).
  double supply_voltage = 12.0;    // V, the driver's bridge saturates here
  double resistance = 2.0;         // Ω, armature
  double back_emf = 0.1;           // V·s/rad: no-load output speed 120 rad/s at 12 V
  double torque_constant = 0.1;    // N·m/A (= back_emf in SI units)
  double current_limit = 3.0;      // A, the driver's limit: 0.3 N·m at the motor, 1.5 N·m at the wheel
  double rotor_inertia = 2.0e-5;   // kg·m² at the motor output shaft
  double viscous_friction = 1.0e-4;  // N·m·s/rad at the motor output shaft
  double pulley_ratio = 5.0;       // motor turns per wheel turn (paper: about 1:5)
};

struct DriverParams {
  double rate = 1000.0;            // Hz, the microcontroller's loop
  double kp = 2.0;                 // V per rad/s of wheel-speed error
  double ki = 40.0;                // V per rad of integrated wheel-speed error
  double encoder_cpr = 4096.0;     // counts per motor-output revolution (1024 lines, ×4)
  double speed_filter = 0.005;     // s, first-order filter on the counted speed
};

// Empty when valid; otherwise names the parameter, the value and what is allowed.
std::string validate(const MotorParams& p);
std::string validate(const DriverParams& p);

// Wheel-side torque of the motor for a bridge voltage and a wheel speed (rad/s): back-EMF
// limits the speed, the driver's current limit the torque.
double motorWheelTorque(const MotorParams& p, double voltage, double wheel_speed);
// Inertia the motor adds at the wheel: rotor inertia times the pulley ratio squared.
double reflectedInertia(const MotorParams& p);
// Highest wheel speed the supply allows with no load (rad/s).
double noLoadWheelSpeed(const MotorParams& p);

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

}  // namespace omni_hw

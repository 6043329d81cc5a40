// Geared DC motor behind the 1:5 toothed-belt pulley (ROS-free): its parameters and the torque
// it gives. The CUnet hardware estimates wheel effort with it; the simulated motor drivers
// (omni_sim's MotorDriver) run it.
#pragma once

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

// Empty when valid; otherwise names the parameter, the value and what is allowed.
std::string validate(const MotorParams& p);

// Wheel-side torque of the motor for a bridge voltage and a wheel speed (rad/s): back-EMF
// limits the speed, the driver's current limit the torque.
double motorWheelTorque(const MotorParams& p, double voltage, double wheel_speed);
// Inertia the motor adds at the wheel: rotor inertia times the pulley ratio squared.
double reflectedInertia(const MotorParams& p);
// Highest wheel speed the supply allows with no load (rad/s).
double noLoadWheelSpeed(const MotorParams& p);

}  // namespace omni_hw

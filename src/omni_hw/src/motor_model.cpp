#include "omni_hw/motor_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni_description/validation.hpp"

using omni_description::checkPositive;
using omni_description::checkAtLeast;
using omni_description::firstError;

namespace omni_hw {
namespace {
std::string positive(const std::string& name, double value) {
  return checkPositive("parameter '" + name + "'", value);
}
std::string nonNegative(const std::string& name, double value) {
  return checkAtLeast("parameter '" + name + "'", value, 0.0);
}
}  // namespace

std::string validate(const MotorParams& p) {
  return firstError({positive("motor/supply_voltage", p.supply_voltage),
                     positive("motor/resistance", p.resistance),
                     positive("motor/back_emf", p.back_emf),
                     positive("motor/torque_constant", p.torque_constant),
                     positive("motor/current_limit", p.current_limit),
                     nonNegative("motor/rotor_inertia", p.rotor_inertia),
                     nonNegative("motor/viscous_friction", p.viscous_friction),
                     positive("motor/pulley_ratio", p.pulley_ratio)});
}

double motorWheelTorque(const MotorParams& p, double voltage, double wheel_speed) {
  const double motor_speed = wheel_speed * p.pulley_ratio;
  voltage = std::clamp(voltage, -p.supply_voltage, p.supply_voltage);
  // The electrical time constant (L/R, well under a millisecond) is neglected.
  const double current =
      std::clamp((voltage - p.back_emf * motor_speed) / p.resistance, -p.current_limit, p.current_limit);
  const double motor_torque = p.torque_constant * current - p.viscous_friction * motor_speed;
  return motor_torque * p.pulley_ratio;
}

double reflectedInertia(const MotorParams& p) {
  return p.rotor_inertia * p.pulley_ratio * p.pulley_ratio;
}

double noLoadWheelSpeed(const MotorParams& p) {
  return p.supply_voltage / p.back_emf / p.pulley_ratio;
}

}  // namespace omni_hw

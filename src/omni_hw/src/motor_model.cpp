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

std::string validate(const DriverParams& p) {
  return firstError({positive("driver/rate", p.rate), nonNegative("driver/kp", p.kp),
                     nonNegative("driver/ki", p.ki), positive("driver/encoder_cpr", p.encoder_cpr),
                     nonNegative("driver/speed_filter", p.speed_filter)});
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

MotorDriver::MotorDriver(MotorParams motor, DriverParams driver)
    : motor_(motor), driver_(driver) {
  for (const std::string& e : {validate(motor_), validate(driver_)})
    if (!e.empty()) throw std::invalid_argument(e);
  period_ = 1.0 / driver_.rate;
}

void MotorDriver::setTarget(double wheel_speed) {
  target_ = std::isfinite(wheel_speed) ? wheel_speed : 0.0;
}

void MotorDriver::setEnabled(bool enabled) {
  if (enabled && !enabled_) integral_ = 0.0;  // no stored push after a stop
  enabled_ = enabled;
}

double MotorDriver::countsPerWheelRadian() const {
  return driver_.encoder_cpr * motor_.pulley_ratio / (2.0 * M_PI);
}

double MotorDriver::update(double dt, double wheel_angle) {
  if (!initialised_) {
    angle_offset_ = wheel_angle;
    initialised_ = true;
  }
  // The encoder sees whole counts of the motor shaft.
  count_ = static_cast<std::int64_t>(std::floor((wheel_angle - angle_offset_) * countsPerWheelRadian())) +
           glitch_;
  since_tick_ += dt;
  if (since_tick_ + 1e-12 < period_) return voltage_;
  const double tick = since_tick_;
  since_tick_ = 0.0;

  const double raw_speed =
      static_cast<double>(count_ - last_tick_count_) / countsPerWheelRadian() / tick;
  last_tick_count_ = count_;
  const double alpha = driver_.speed_filter > 0.0 ? tick / (driver_.speed_filter + tick) : 1.0;
  measured_speed_ += alpha * (raw_speed - measured_speed_);

  if (!enabled_) {
    integral_ = 0.0;
    voltage_ = 0.0;
  } else {
    const double error = target_ - measured_speed_;
    const double unclamped = driver_.kp * error + driver_.ki * (integral_ + error * tick);
    voltage_ = std::clamp(unclamped, -motor_.supply_voltage, motor_.supply_voltage);
    // Anti-windup: integrate only while the bridge is not saturated in the same direction.
    if (unclamped == voltage_ || (unclamped > voltage_) != (error > 0.0)) integral_ += error * tick;
  }
  return voltage_;
}

}  // namespace omni_hw

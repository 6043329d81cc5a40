#include "omni_sim/motor_driver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni_description/validation.hpp"

using omni_description::checkAtLeast;
using omni_description::checkPositive;
using omni_description::firstError;

namespace omni_sim {

std::string validate(const DriverParams& p) {
  auto name = [](const char* n) { return std::string("parameter 'driver/") + n + "'"; };
  return firstError({checkPositive(name("rate"), p.rate), checkAtLeast(name("kp"), p.kp, 0.0),
                     checkAtLeast(name("ki"), p.ki, 0.0), checkPositive(name("encoder_cpr"), p.encoder_cpr),
                     checkAtLeast(name("speed_filter"), p.speed_filter, 0.0),
                     checkPositive(name("bench_current_limit"), p.bench_current_limit)});
}

MotorDriver::MotorDriver(MotorParams motor, DriverParams driver)
    : motor_(motor), driver_(driver) {
  for (const std::string& e : {omni_hw::validate(motor_), validate(driver_)})
    if (!e.empty()) throw std::invalid_argument(e);
  period_ = 1.0 / driver_.rate;
  bench_motor_ = motor_;
  bench_motor_.current_limit = std::min(motor_.current_limit, driver_.bench_current_limit);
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

double MotorDriver::wheelTorque(double voltage, double wheel_speed) const {
  // The motor sees the wheel through its own mounting.
  // The driver's current loop limits the current whatever the encoder says.
  const MotorParams& m = bench_current_ ? bench_motor_ : motor_;
  return mirrored_ ? -motorWheelTorque(m, voltage, -wheel_speed) : motorWheelTorque(m, voltage, wheel_speed);
}

double MotorDriver::encoderFactor() const {
  const double sign = (mirrored_ != encoder_reversed_) ? -1.0 : 1.0;
  return sign * cpr_scale_;
}

void MotorDriver::rebaseEncoder() {
  sensed_base_ = sensedAngle(last_angle_);
  sensed_ref_ = last_angle_;
}

void MotorDriver::setEncoderReversed(bool reversed) {
  rebaseEncoder();
  encoder_reversed_ = reversed;
}

void MotorDriver::setMirrored(bool mirrored) {
  rebaseEncoder();
  mirrored_ = mirrored;
}

void MotorDriver::setCprScale(double scale) {
  if (!(std::isfinite(scale) && scale > 0.0 && scale <= 100.0))
    throw std::invalid_argument("cpr_scale is " + std::to_string(scale) + "; allowed: (0, 100]");
  rebaseEncoder();
  cpr_scale_ = scale;
}

double MotorDriver::update(double dt, double wheel_angle) {
  last_angle_ = wheel_angle;
  if (!initialised_) {
    angle_offset_ = sensedAngle(wheel_angle);
    initialised_ = true;
  }
  // The encoder sees whole counts of the motor shaft.
  count_ = static_cast<std::int64_t>(
               std::floor((sensedAngle(wheel_angle) - angle_offset_) * countsPerWheelRadian())) +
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

}  // namespace omni_sim

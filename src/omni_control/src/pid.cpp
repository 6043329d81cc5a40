#include "omni_control/pid.hpp"

#include <algorithm>
#include <cmath>

#include "omni_description/validation.hpp"

namespace omni_control {

std::string validate(const PidGains& g, const std::string& prefix) {
  using omni_description::checkAtLeast;
  return omni_description::firstError({checkAtLeast(prefix + "kp", g.kp, 0.0), checkAtLeast(prefix + "ki", g.ki, 0.0),
                                       checkAtLeast(prefix + "kd", g.kd, 0.0),
                                       checkAtLeast(prefix + "integral_limit", g.integral_limit, 0.0),
                                       checkAtLeast(prefix + "output_limit", g.output_limit, 0.0),
                                       checkAtLeast(prefix + "derivative_filter", g.derivative_filter, 0.0)});
}

PidAxis::PidAxis(PidGains gains) : gains_(gains) {}

void PidAxis::setGains(const PidGains& gains) {
  // Keep the integral's contribution, not its raw sum, across a change of Ki (bumpless).
  if (gains.ki > 0.0 && gains_.ki > 0.0) integral_ *= gains_.ki / gains.ki;
  else if (gains.ki <= 0.0) integral_ = 0.0;
  gains_ = gains;
}

void PidAxis::reset() {
  integral_ = 0.0;
  derivative_ = 0.0;
  last_error_ = 0.0;
  have_last_ = false;
  saturated_ = false;
}

double PidAxis::limitOutput(double u) const {
  return gains_.output_limit > 0.0 ? std::clamp(u, -gains_.output_limit, gains_.output_limit) : u;
}

double PidAxis::proportional(double error) const { return limitOutput(gains_.kp * error); }

double PidAxis::update(double error, double dt) {
  if (!std::isfinite(error) || !std::isfinite(dt) || dt <= 0.0) return 0.0;
  if (have_last_) {
    const double raw = (error - last_error_) / dt;
    const double alpha = gains_.derivative_filter > 0.0 ? dt / (gains_.derivative_filter + dt) : 1.0;
    derivative_ += alpha * (raw - derivative_);
  }
  last_error_ = error;
  have_last_ = true;

  const double p_and_d = gains_.kp * error + gains_.kd * derivative_;
  // The integral term if this step is integrated, within its clamp; it is kept only if that
  // does not push the output further into saturation (conditional integration).
  double integral_term = gains_.ki * (integral_ + error * dt);
  if (gains_.integral_limit > 0.0) integral_term = std::clamp(integral_term, -gains_.integral_limit, gains_.integral_limit);
  const double trial = p_and_d + integral_term;
  const bool pushing_out = gains_.output_limit > 0.0 && std::abs(trial) > gains_.output_limit && trial * error > 0.0;
  if (!pushing_out && gains_.ki > 0.0) integral_ = integral_term / gains_.ki;
  const double u = p_and_d + gains_.ki * integral_;
  saturated_ = gains_.output_limit > 0.0 && std::abs(u) > gains_.output_limit;
  return limitOutput(u);
}

}  // namespace omni_control

#include "omni_control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace omni_control {

std::string validate(const PidGains& g, const std::string& prefix) {
  const std::pair<const char*, double> fields[] = {
      {"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"integral_limit", g.integral_limit},
      {"output_limit", g.output_limit}, {"derivative_filter", g.derivative_filter}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value < 0.0) {
      std::ostringstream s;
      s << prefix << name << " is " << value << "; allowed: a number >= 0";
      return s.str();
    }
  }
  return "";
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

double PidAxis::update(double error, double dt) {
  if (!std::isfinite(error) || !std::isfinite(dt) || dt <= 0.0) return 0.0;
  if (have_last_) {
    const double raw = (error - last_error_) / dt;
    const double alpha = gains_.derivative_filter > 0.0 ? dt / (gains_.derivative_filter + dt) : 1.0;
    derivative_ += alpha * (raw - derivative_);
  }
  last_error_ = error;
  have_last_ = true;

  const auto clampOutput = [this](double u) {
    return gains_.output_limit > 0.0 ? std::clamp(u, -gains_.output_limit, gains_.output_limit) : u;
  };
  // Integrate only if that does not push further into saturation (conditional integration).
  const double trial_integral = integral_ + error * dt;
  double integral_term = gains_.ki * trial_integral;
  if (gains_.integral_limit > 0.0) integral_term = std::clamp(integral_term, -gains_.integral_limit, gains_.integral_limit);
  const double unclamped = gains_.kp * error + integral_term + gains_.kd * derivative_;
  const bool pushing_out = gains_.output_limit > 0.0 && std::abs(unclamped) > gains_.output_limit &&
                           unclamped * error > 0.0;
  if (!pushing_out && gains_.ki > 0.0) integral_ = integral_term / gains_.ki;
  integral_term = gains_.ki * integral_;
  const double u = gains_.kp * error + integral_term + gains_.kd * derivative_;
  saturated_ = gains_.output_limit > 0.0 && std::abs(u) > gains_.output_limit;
  return clampOutput(u);
}

}  // namespace omni_control

// One axis of the paper's eq. 2 feedback: u = Kp·e + Ki·∫e + Kd·ė (ROS-free).
//
// The derivative is of the error, low-pass filtered (first order, time constant
// derivative_filter), because the measured pose carries pixel noise. Anti-windup is
// two-fold: the integral term is clamped to ±integral_limit, and it stops integrating while
// the output is saturated at ±output_limit in the direction of the error.
#pragma once

#include <string>

namespace omni_control {

struct PidGains {
  double kp = 0.0;                 // 1/s
  double ki = 0.0;                 // 1/s²
  double kd = 0.0;                 // dimensionless (s · 1/s)
  double integral_limit = 0.0;     // bound on |Ki·∫e| (output units)
  double output_limit = 0.0;       // bound on |u| (output units); 0 = none
  double derivative_filter = 0.0;  // s; 0 = unfiltered
};
// Empty when valid; otherwise names `prefix`'s bad field, its value and what is allowed.
std::string validate(const PidGains& gains, const std::string& prefix);

class PidAxis {
 public:
  explicit PidAxis(PidGains gains = {});
  void setGains(const PidGains& gains);
  const PidGains& gains() const { return gains_; }
  void reset();
  // One step of `dt` > 0 seconds for error `error`; returns u. Non-finite input returns 0
  // and leaves the state as it was.
  double update(double error, double dt);
  // Kp·e within the output limit, touching no state: a first step, before any dt is known.
  double proportional(double error) const;

  double integralTerm() const { return gains_.ki * integral_; }
  double derivative() const { return derivative_; }
  bool saturated() const { return saturated_; }

 private:
  double limitOutput(double u) const;

  PidGains gains_;
  double integral_ = 0.0;  // ∫e dt
  double derivative_ = 0.0;
  double last_error_ = 0.0;
  bool have_last_ = false;
  bool saturated_ = false;
};

}  // namespace omni_control

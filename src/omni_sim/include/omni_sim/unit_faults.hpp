// The faults of one motor-and-encoder unit (ROS-free), as /sim/set_wheel_fault and
// /driver_sim/set_fault both set them, applied the same way to the shared MotorDriver.
#pragma once

#include <cstdint>
#include <string>

#include "omni_sim/motor_driver.hpp"

namespace omni_sim {

struct UnitFaults {
  bool stalled = false;             // blocked mechanically
  std::int64_t encoder_glitch = 0;  // counts added once (0: none)
  bool reverse_encoder = false;     // the encoder alone backwards: the speed loop runs away
  bool mirrored = false;            // motor and encoder together backwards
  double cpr_scale = 0.0;           // true counts per turn over the configured ones; 0: unchanged
};

// From a request with these fields (omni_msgs' SetWheelFault and SetDriverFault alike).
template <class Request>
UnitFaults unitFaultsOf(const Request& r) {
  UnitFaults f;
  f.stalled = r.stalled;
  f.encoder_glitch = r.encoder_glitch;
  f.reverse_encoder = r.reverse_encoder;
  f.mirrored = r.mirrored;
  f.cpr_scale = r.cpr_scale;
  return f;
}

// Empty when valid; otherwise names the field, the value and what is allowed.
std::string validate(const UnitFaults& f);
// Sets every fault of `f` on `driver` (cpr_scale only when not 0). Throws std::invalid_argument
// for an invalid `f`.
void apply(const UnitFaults& f, MotorDriver& driver);
// "stalled, encoder reversed, cpr x1.03" or "healthy", for the log.
std::string describe(const MotorDriver& driver);

}  // namespace omni_sim

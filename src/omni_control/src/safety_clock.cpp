#include "omni_control/safety_clock.hpp"

namespace omni_control {

std::string checkClockSetting(const std::string& hardware, bool hardware_simulated, bool use_sim_time,
                              const std::string& use_sim_time_name) {
  if (hardware_simulated || !use_sim_time) return {};
  return "parameter '" + use_sim_time_name + "' is true, but hardware '" + hardware +
         "' is real: its stamps must be wall time and its safety timing must not depend on /clock; set '" + use_sim_time_name + "' false (robot.launch does), or use hardware:=bullet "
         "for a simulation";
}

}  // namespace omni_control

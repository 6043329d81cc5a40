#include "omni_hw/motor_params_ros.hpp"

#include "omni_description/ros_params.hpp"

using omni_description::readRange;

namespace omni_hw {

MotorParams readMotorParams(const ros::NodeHandle& nh) {
  MotorParams p;
  p.supply_voltage = readRange(nh, "motor/supply_voltage", p.supply_voltage, 0.0, 100.0);
  p.resistance = readRange(nh, "motor/resistance", p.resistance, 0.0, 100.0);
  p.back_emf = readRange(nh, "motor/back_emf", p.back_emf, 0.0, 10.0);
  p.torque_constant = readRange(nh, "motor/torque_constant", p.torque_constant, 0.0, 10.0);
  p.current_limit = readRange(nh, "motor/current_limit", p.current_limit, 0.0, 100.0);
  p.rotor_inertia = readRange(nh, "motor/rotor_inertia", p.rotor_inertia, 0.0, 1.0, false);
  p.viscous_friction = readRange(nh, "motor/viscous_friction", p.viscous_friction, 0.0, 1.0, false);
  p.pulley_ratio = readRange(nh, "motor/pulley_ratio", p.pulley_ratio, 0.0, 100.0);
  return p;
}

}  // namespace omni_hw

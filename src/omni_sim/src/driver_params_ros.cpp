#include "omni_sim/driver_params_ros.hpp"

#include "omni_description/ros_params.hpp"

using omni_description::readRange;

namespace omni_sim {

DriverParams readDriverParams(const ros::NodeHandle& nh) {
  DriverParams p;
  p.rate = readRange(nh, "driver/rate", p.rate, 0.0, 100000.0);
  p.kp = readRange(nh, "driver/kp", p.kp, 0.0, 1000.0, false);
  p.ki = readRange(nh, "driver/ki", p.ki, 0.0, 100000.0, false);
  p.encoder_cpr = readRange(nh, "driver/encoder_cpr", p.encoder_cpr, 0.0, 1e7);
  p.speed_filter = readRange(nh, "driver/speed_filter", p.speed_filter, 0.0, 1.0, false);
  p.bench_current_limit = readRange(nh, "driver/bench_current_limit", p.bench_current_limit, 0.0, 100.0);
  return p;
}

}  // namespace omni_sim

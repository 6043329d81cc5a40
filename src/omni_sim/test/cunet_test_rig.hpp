// The CUnet hardware interface and the simulated driver stations in one process over the
// in-process bus, the PC at 500 Hz and the drivers at 1 kHz, for the CUnet gtests.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "omni_hw/cunet_robot_hw.hpp"
#include "omni_hw/in_process_bus.hpp"
#include "omni_sim/driver_station.hpp"

namespace omni_sim {
namespace test {

inline std::shared_ptr<const omni_hw::cunet::Key> key() {
  static const auto k = std::make_shared<const omni_hw::cunet::Key>(omni_hw::cunet::Key::random());
  return k;
}

struct CunetRig {
  explicit CunetRig(omni_hw::CunetBusConfig config, omni_hw::cunet::SecureSession::Options auth = {},
                    DriverStationParams stations = {})
      : config(config) {
    shared = std::make_shared<omni_hw::cunet::InProcessBus>();
    pc = std::make_unique<omni_hw::CunetRobotHW>(config, MotorParams{}, shared->attach(), key(), auth);
    sim = std::make_unique<DriverSimulator>(config, MotorParams{}, DriverParams{}, stations, shared->attach(), key(), 1,
                                            auth);
    for (const auto& d : config.drivers) handles.push_back(pc->velocityHandle(d.joint));
  }
  // Runs for `seconds` with the joint commands `cmd`; `drivers_on` false silences the whole
  // simulator. `between` runs in every PC cycle, between read and write.
  void run(double seconds, const std::vector<double>& cmd, bool drivers_on = true,
           const std::function<void()>& between = {}) {
    const int steps = static_cast<int>(std::lround(seconds / 0.001));
    for (int k = 0; k < steps; ++k) {
      t += 0.001;
      if (drivers_on) sim->cycle(t, 0.001);
      if (++tick % 2 == 0) {
        pc->read(t, 0.002);
        for (std::size_t i = 0; i < handles.size(); ++i) handles[i].setCommand(cmd[i]);
        if (between) between();
        pc->write(t, 0.002);
        if (pc->health().level == omni_hw::HardwareHealth::Level::Error && first_error < 0) {
          first_error = t;
          first_error_message = pc->health().message;
        }
      }
    }
  }
  omni_hw::CunetBusConfig config;
  std::shared_ptr<omni_hw::cunet::InProcessBus> shared;
  std::unique_ptr<omni_hw::CunetRobotHW> pc;
  std::unique_ptr<DriverSimulator> sim;
  std::vector<omni_hw::VelocityJointHandle> handles;
  double t = 0.0;
  long tick = 0;
  double first_error = -1.0;
  std::string first_error_message;
};

}  // namespace test
}  // namespace omni_sim

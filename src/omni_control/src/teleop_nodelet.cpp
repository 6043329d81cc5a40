// Nodelet shell around TeleopRos: Joy on `joy` -> Twist on `teleop/cmd_vel`.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "omni_control/teleop_ros.hpp"

namespace omni_control {

class TeleopNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      teleop_ = std::make_unique<TeleopRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      NODELET_FATAL("teleop not started: %s", e.what());
      throw;
    }
  }

  std::unique_ptr<TeleopRos> teleop_;
};

}  // namespace omni_control

PLUGINLIB_EXPORT_CLASS(omni_control::TeleopNodelet, nodelet::Nodelet)

// Nodelet shell around ControlLoop: reads parameters, starts the loop thread.
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "omni_control/control_loop.hpp"

namespace omni_control {

class ControlLoopNodelet : public nodelet::Nodelet {
 public:
  ~ControlLoopNodelet() override {
    if (loop_) loop_->stop();
  }

 private:
  void onInit() override {
    try {
      loop_ = std::make_unique<ControlLoop>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("control loop not started: %s", e.what());
      throw;
    }
    loop_->start();
  }

  std::unique_ptr<ControlLoop> loop_;
};

}  // namespace omni_control

PLUGINLIB_EXPORT_CLASS(omni_control::ControlLoopNodelet, nodelet::Nodelet)

// Nodelet shell around FollowerRos (omni_control/Follower).
#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "omni_control/follower_ros.hpp"

namespace omni_control {

class FollowerNodelet : public nodelet::Nodelet {
 public:
  ~FollowerNodelet() override {
    if (follower_) follower_->stop();
  }

 private:
  void onInit() override {
    try {
      follower_ = std::make_unique<FollowerRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      NODELET_FATAL("follower not started: %s", e.what());
      throw;
    }
    follower_->start();
  }

  std::unique_ptr<FollowerRos> follower_;
};

}  // namespace omni_control

PLUGINLIB_EXPORT_CLASS(omni_control::FollowerNodelet, nodelet::Nodelet)

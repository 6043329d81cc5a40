// The joystick driver of joy_node: reads Linux js_event records from `dev` (a /dev/input/js*
// device or a FIFO of such records) and publishes sensor_msgs/Joy on `joy` as the ROS joy
// node does. A lost device is closed and reopened every 0.5 s (wall time); while it is lost
// nothing is published and /diagnostics reports the loss at once.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include "omni_control/joy_publishing.hpp"
#include "omni_control/joystick.hpp"

namespace omni_control {

class JoyDriver {
 public:
  // Reads and validates the parameters (dev, deadzone, autorepeat_rate, coalesce_interval);
  // throws omni_description::ParameterError on a bad one.
  JoyDriver(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~JoyDriver();

  void start();  // the reading thread
  void stop();

 private:
  void run();
  void tryOpen();
  // Reads what the device has; false when it is gone (error or end of stream).
  bool readAvailable(double now);
  void markConnected(double now);
  void deviceLost(const std::string& why);
  void closeDevice();
  // A FIFO that is waiting for its writer may have been replaced at `dev` meanwhile.
  bool pathStillOurs() const;
  void publish(double now);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  std::string dev_;
  double deadzone_;
  double autorepeat_rate_;
  double coalesce_interval_;

  ros::Publisher joy_pub_;
  diagnostic_updater::Updater diagnostics_;  // only touched by the reading thread

  JsEventParser parser_;
  JoyState state_;
  JoyPublishTiming timing_;
  int fd_ = -1;
  bool is_fifo_ = false;
  dev_t st_dev_ = 0;
  ino_t st_ino_ = 0;
  bool connected_ = false;       // events can arrive (a FIFO: once its writer sent data)
  bool ever_connected_ = false;  // lost (not merely "not yet open") when this is true
  std::string last_error_;
  std::uint64_t events_ = 0, publications_ = 0, connections_ = 0;

  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace omni_control

#include "omni_control/teleop_ros.hpp"

#include <algorithm>
#include <sstream>
#include <type_traits>

#include <geometry_msgs/Twist.h>

#include "omni_description/ros_params.hpp"

namespace omni_control {

using omni_description::ParameterError;
using omni_description::readParam;

namespace {

std::string shown(const XmlRpc::XmlRpcValue& value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

// teleop_twist_joy's two forms: a map {x: 1, y: 0}, or one number for `scalar_key` alone.
template <typename T>
std::map<std::string, T> readMap(const ros::NodeHandle& pnh, const std::string& name,
                                 const std::map<std::string, T>& fallback, const std::string& scalar_key) {
  XmlRpc::XmlRpcValue raw;
  if (!pnh.getParam(name, raw)) return fallback;
  constexpr bool kIndex = std::is_same_v<T, int>;
  const std::string allowed = kIndex ? "a map of axis indices such as {" + scalar_key + ": 1}, or one index"
                                     : "a map of numbers such as {" + scalar_key + ": 0.5}, or one number";
  auto number = [&](const XmlRpc::XmlRpcValue& v, const std::string& what) -> T {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    if (!kIndex && v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<T>(static_cast<double>(v));
    throw ParameterError("parameter '" + pnh.resolveName(what) + "' is " + shown(v) + "; allowed: " + allowed);
  };
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeStruct) return {{scalar_key, number(raw, name)}};
  std::map<std::string, T> values;
  for (const auto& [key, value] : static_cast<const XmlRpc::XmlRpcValue&>(raw))
    values[key] = number(value, name + "/" + key);
  return values;
}

// The default scales, for the axes that the (possibly user-given) axis map has.
std::map<std::string, double> defaultScales(const std::map<std::string, double>& defaults,
                                            const std::map<std::string, int>& axes) {
  std::map<std::string, double> scales;
  for (const auto& axis : axes) {
    const auto d = defaults.find(axis.first);
    scales[axis.first] = d != defaults.end() ? d->second : 1.0;
  }
  return scales;
}

}  // namespace

TeleopConfig readTeleopConfig(const ros::NodeHandle& pnh) {
  TeleopConfig c;
  c.enable_button = readParam(pnh, "enable_button", c.enable_button);
  c.enable_turbo_button = readParam(pnh, "enable_turbo_button", c.enable_turbo_button);
  c.require_enable_button = readParam(pnh, "require_enable_button", c.require_enable_button);
  c.axis_linear = readMap(pnh, "axis_linear", c.axis_linear, "x");
  c.scale_linear = readMap(pnh, "scale_linear", defaultScales(c.scale_linear, c.axis_linear), "x");
  c.scale_linear_turbo =
      readMap(pnh, "scale_linear_turbo", defaultScales(c.scale_linear_turbo, c.axis_linear), "x");
  c.axis_angular = readMap(pnh, "axis_angular", c.axis_angular, "yaw");
  c.scale_angular = readMap(pnh, "scale_angular", defaultScales(c.scale_angular, c.axis_angular), "yaw");
  c.scale_angular_turbo = readMap(pnh, "scale_angular_turbo", c.scale_angular_turbo, "yaw");
  c.turn_left_button = readParam(pnh, "turn_left_button", c.turn_left_button);
  c.turn_right_button = readParam(pnh, "turn_right_button", c.turn_right_button);
  c.turn_speed = readParam(pnh, "turn_speed", c.turn_speed);
  c.joy_timeout = readParam(pnh, "joy_timeout", c.joy_timeout);
  if (const std::string e = validateTeleopConfig(c); !e.empty())
    throw ParameterError(pnh.getNamespace() + ": " + e);
  return c;
}

TeleopRos::TeleopRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : teleop_(readTeleopConfig(pnh)), diagnostics_(nh, pnh, name) {
  diagnostics_.setHardwareID("joystick teleop");
  diagnostics_.add("teleop", this, &TeleopRos::diagnose);
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("teleop/cmd_vel", 10);
  joy_sub_ = nh.subscribe("joy", 10, &TeleopRos::onJoy, this, ros::TransportHints().tcpNoDelay());
  // Ten checks per timeout, at least 20 Hz: a silent joystick stops within joy_timeout + 50 ms.
  const double check_period = std::min(0.05, teleop_.config().joy_timeout / 10.0);
  timer_ = nh.createTimer(ros::Duration(check_period), &TeleopRos::onTimer, this);
  ROS_INFO("teleop: %s -> %s, enable button %d (%s), turbo button %d, turn buttons %d/%d",
           joy_sub_.getTopic().c_str(), cmd_pub_.getTopic().c_str(), teleop_.config().enable_button,
           teleop_.config().require_enable_button ? "required" : "not required",
           teleop_.config().enable_turbo_button, teleop_.config().turn_left_button,
           teleop_.config().turn_right_button);
}

void TeleopRos::onJoy(const sensor_msgs::Joy::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const TeleopOutput out = teleop_.onJoy(msg->axes, msg->buttons, ros::Time::now().toSec());
  if (!out.refused.empty()) {
    ROS_WARN_THROTTLE(2.0, "teleop: refused a Joy message (%s); treated as released", out.refused.c_str());
    const bool first = last_refusal_.empty();
    last_refusal_ = out.refused;
    if (first) diagnostics_.force_update();
  }
  handle(out);
}

void TeleopRos::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const TeleopOutput out = teleop_.onTimer(ros::Time::now().toSec());
  if (out.publish)
    ROS_WARN_THROTTLE(2.0, "teleop: no Joy message for %.2f s; robot stopped until the enable button is held again",
                      teleop_.config().joy_timeout);
  handle(out);
  diagnostics_.update();
}

void TeleopRos::handle(const TeleopOutput& out) {
  if (out.publish) {
    geometry_msgs::Twist twist;
    twist.linear.x = out.twist.linear_x;
    twist.linear.y = out.twist.linear_y;
    twist.linear.z = out.twist.linear_z;
    twist.angular.x = out.twist.angular_x;
    twist.angular.y = out.twist.angular_y;
    twist.angular.z = out.twist.angular_z;
    cmd_pub_.publish(twist);
  }
  if (teleop_.state() != reported_state_) {
    // Release and timeout are pushed at once, not on the 1 Hz tick.
    reported_state_ = teleop_.state();
    diagnostics_.force_update();
  }
}

void TeleopRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  // Runs inside force_update()/update(), which are only called with mutex_ held.
  const TeleopState state = teleop_.state();
  if (!last_refusal_.empty()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "refused joy: " + last_refusal_);
    last_refusal_.clear();
  } else if (state == TeleopState::TimedOut) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "timed out: joystick silent, robot stopped");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK,
                 state == TeleopState::Active && teleop_.turbo() ? "active (turbo)" : toString(state));
  }
  stat.add("state", toString(state));
  stat.add("turbo", teleop_.turbo());
  stat.add("joy_timeout (s)", teleop_.config().joy_timeout);
  stat.add("refused joy messages", teleop_.refusedCount());
}

}  // namespace omni_control
